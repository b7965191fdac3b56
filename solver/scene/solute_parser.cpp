#include "solver/scene/solute_parser.hpp"

#include "solver/common/error.hpp"
#include "solver/rwm/solute_sources.hpp"
#include "solver/scene/json_reader.hpp"
#include "solver/scene/scene_keys.hpp"

namespace rwmi::scene {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

bool inside(const DomainConfig& d, const Vec3& p) {
  for (int a = 0; a < 3; ++a)
    if (p[a] < d.min[a] || p[a] > d.max[a]) return false;
  return true;
}

// Reads the file with rwm's reader (the same one the run would use) and checks every position
// against the domain.
std::vector<Vec3> read_position_file(const fs::path& file, const std::string& path,
                                     const DomainConfig& d) {
  SoluteParticles loaded;
  add_points_from_file(loaded, file.string(), 0, path);
  if (loaded.empty())
    throw InputError(path, "\"" + file.string() + "\"", "a file with at least one position");
  const SoluteDomain domain = d.solute_domain();
  std::vector<Vec3> positions(loaded.size());
  for (size_t i = 0; i < loaded.size(); ++i) {
    positions[i] = loaded.position(i);
    if (!positions[i].allFinite() || !domain.contains(positions[i]))
      throw InputError(path,
                       "\"" + file.string() + "\" position " + std::to_string(i + 1) + " " +
                           show_vec(positions[i]),
                       "positions inside the domain (" + domain_text(d) +
                           "; periodic axes exclude the upper face)");
  }
  return positions;
}

SourceConfig read_source(const json& value, const std::string& path, const DomainConfig& d,
                         const fs::path& base_dir) {
  const std::vector<std::string> kinds = {"point", "box", "band", "sphere", "file"};
  if (!value.is_object() || !value.contains("type"))
    throw InputError(path + ".type", value.is_object() ? "missing" : show(value),
                     "each source is an object with a \"type\": " + one_of(kinds));
  const json only_type = {{"type", value.at("type")}};
  const std::string type = JsonObject(only_type, path, {"type"}).choice("type", kinds);
  std::vector<std::string> keys = {"type", "count"};
  if (type == "point") keys.push_back("position");
  if (type == "box") keys.insert(keys.end(), {"min", "max"});
  if (type == "band") keys.insert(keys.end(), {"axis", "center", "thickness"});
  if (type == "sphere") keys.insert(keys.end(), {"center", "radius"});
  if (type == "file") keys.push_back("path");
  JsonObject o(value, path, keys);
  SourceConfig s;
  const auto count = o.optional_integer("count", 1, kMaxParticles);
  if (type != "file" && !count)
    throw InputError(o.key_path("count"), "missing",
                     "required: an integer in [1, " + std::to_string(kMaxParticles) + "]");
  const std::string where = " (" + domain_text(d) + ")";
  if (type == "point") {
    s.kind = SourceKind::kPoint;
    s.position = o.vec3("position", Range::any("m"));
    if (!d.solute_domain().contains(s.position))
      throw InputError(
          o.key_path("position"), show_vec(s.position),
          "a point inside the domain" + where + " (periodic axes exclude the upper face)");
  } else if (type == "box") {
    s.kind = SourceKind::kBox;
    s.min = o.vec3("min", Range::any("m"));
    s.max = o.vec3("max", Range::any("m"));
    if (!inside(d, s.min))
      throw InputError(o.key_path("min"), show_vec(s.min), "a corner inside the domain" + where);
    if (!inside(d, s.max))
      throw InputError(o.key_path("max"), show_vec(s.max), "a corner inside the domain" + where);
    for (int a = 0; a < 3; ++a)
      if (!(s.max[a] > s.min[a]))
        throw InputError(o.key_path("max"), show_vec(s.max),
                         "a corner above min = " + show_vec(s.min) + " on every axis");
  } else if (type == "band") {
    s.kind = SourceKind::kBand;
    s.axis = axis_index(o.choice("axis", kAxes));
    s.center = o.number("center", Range::any("m"));
    s.thickness = o.number("thickness", Range::positive("m"));
    const int a = s.axis;
    if (s.center - 0.5 * s.thickness < d.min[a] || s.center + 0.5 * s.thickness > d.max[a])
      throw InputError(o.key_path("center"), format_number(s.center),
                       "a band centre with center +- thickness/2 inside [" +
                           format_number(d.min[a]) + ", " + format_number(d.max[a]) + "] m along " +
                           kAxes[a] + " (thickness " + format_number(s.thickness) + " m)");
    s.min = d.min;
    s.max = d.max;
    s.min[a] = s.center - 0.5 * s.thickness;
    s.max[a] = s.center + 0.5 * s.thickness;
  } else if (type == "sphere") {
    s.kind = SourceKind::kSphere;
    s.position = o.vec3("center", Range::any("m"));
    s.radius = o.number("radius", Range::positive("m"));
    const Vec3 r = Vec3::Constant(s.radius);
    if (!inside(d, s.position - r) || !inside(d, s.position + r))
      throw InputError(o.key_path("radius"), format_number(s.radius),
                       "a radius that keeps the sphere around center = " + show_vec(s.position) +
                           " inside the domain" + where);
  } else {
    s.kind = SourceKind::kFile;
    const fs::path file = o.string("path");
    s.file = file.is_absolute() ? file : base_dir / file;
    s.positions = read_position_file(s.file, o.key_path("path"), d);
    if (count && *count != static_cast<long long>(s.positions.size()))
      throw InputError(o.key_path("count"), std::to_string(*count),
                       "the number of positions in " + s.file.string() + " (" +
                           std::to_string(s.positions.size()) + "), or leave count out");
  }
  s.count = count ? *count : static_cast<long long>(s.positions.size());
  return s;
}

}  // namespace

SoluteConfig read_solute(const json& value, const DomainConfig& d, const fs::path& base_dir) {
  JsonObject o(value, "solute",
               {"diffusion", "total_mass", "mass_per_particle", "sources", "seed", "binning",
                "concentration_volume"});
  SoluteConfig s;
  s.enabled = true;
  s.diffusion = o.number("diffusion", Range::non_negative("m^2/s"));
  const json& sources = o.raw("sources");
  if (!sources.is_array() || sources.empty())
    throw InputError("solute.sources", show(sources),
                     "a non-empty array of sources (point, box, band, sphere, file)");
  for (size_t i = 0; i < sources.size(); ++i)
    s.sources.push_back(
        read_source(sources[i], "solute.sources[" + std::to_string(i) + "]", d, base_dir));
  const long long total = s.particle_count();
  if (total > kMaxParticles)
    throw InputError("solute.sources", std::to_string(total) + " particles in total",
                     "at most " + std::to_string(kMaxParticles) + " particles");
  if (o.has("total_mass") && o.has("mass_per_particle"))
    throw InputError("solute.mass_per_particle", show(value.at("mass_per_particle")),
                     "either solute.total_mass or solute.mass_per_particle, not both");
  if (o.has("mass_per_particle")) {
    s.mass_per_particle = o.number("mass_per_particle", Range::positive("kg"));
    s.total_mass = s.mass_per_particle * static_cast<double>(total);
  } else {
    s.total_mass = o.number_or("total_mass", 1.0, Range::positive("kg"));
    s.mass_per_particle = s.total_mass / static_cast<double>(total);
  }
  s.seed = static_cast<std::uint64_t>(o.integer_or("seed", 1, 0, 9007199254740991LL));
  s.binning = o.choice_or("binning", "nearest", {"nearest", "cic"}) == "nearest"
                  ? Binning::kNearestNode
                  : Binning::kCloudInCell;
  // Eq. 16 divides by the cell volume; "fluid" by its fluid part (1 - eps_n) dx^3.
  s.concentration_volume = o.choice_or("concentration_volume", "cell", {"cell", "fluid"}) == "cell"
                               ? ConcentrationVolume::kCell
                               : ConcentrationVolume::kFluid;
  return s;
}

}  // namespace rwmi::scene
