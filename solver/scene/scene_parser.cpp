#include "solver/scene/scene_parser.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "solver/common/error.hpp"
#include "solver/rwm/solute_sources.hpp"
#include "solver/scene/json_reader.hpp"
#include "solver/scene/particles_parser.hpp"

namespace rwmi::scene {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::vector<std::string> kAxes = {"x", "y", "z"};
const std::vector<std::string> kBoundaryKinds = {"periodic", "reflecting", "open"};
const std::vector<std::string> kFaceKeys = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};
constexpr long long kMaxParticles = 4000000000LL;  // ids fit, permutations are 32-bit
constexpr long long kMaxSteps = 1000000000000LL;

int axis_index(const std::string& name) {
  return name == "x" ? 0 : name == "y" ? 1 : 2;
}

FaceBoundary boundary_kind(const std::string& name) {
  return name == "periodic"     ? FaceBoundary::kPeriodic
         : name == "reflecting" ? FaceBoundary::kReflecting
                                : FaceBoundary::kOpen;
}

std::string domain_text(const DomainConfig& d) {
  return "the domain is " + show_vec(d.min) + " to " + show_vec(d.max) + " m";
}

// --- domain ---------------------------------------------------------------------------------

std::string boundary_choice(const json& value, const std::string& path) {
  if (value.is_string())
    for (const auto& k : kBoundaryKinds)
      if (value.get<std::string>() == k) return k;
  throw InputError(path, show(value), one_of(kBoundaryKinds));
}

void read_boundaries(const json& value, const std::string& path, DomainConfig& d) {
  if (value.is_string()) {
    d.faces.fill(boundary_kind(boundary_choice(value, path)));
    return;
  }
  std::vector<std::string> keys = kAxes;
  keys.insert(keys.end(), kFaceKeys.begin(), kFaceKeys.end());
  if (!value.is_object())
    throw InputError(path, show(value),
                     "a string (" + one_of(kBoundaryKinds) +
                         ") or an object with keys x, y, z or x_min ... z_max");
  JsonObject b(value, path, keys);
  d.faces.fill(FaceBoundary::kPeriodic);
  for (int a = 0; a < 3; ++a) {
    const bool by_axis = b.has(kAxes[a]);
    const bool by_face = b.has(kFaceKeys[2 * a]) || b.has(kFaceKeys[2 * a + 1]);
    if (by_axis && by_face)
      throw InputError(b.key_path(kAxes[a]), show(value.at(kAxes[a])),
                       "either " + kAxes[a] + " or " + kFaceKeys[2 * a] + "/" +
                           kFaceKeys[2 * a + 1] + ", not both");
    if (by_axis) {
      const auto kind = boundary_kind(boundary_choice(value.at(kAxes[a]), b.key_path(kAxes[a])));
      d.faces[2 * a] = d.faces[2 * a + 1] = kind;
    }
    for (int side = 0; side < 2; ++side) {
      const std::string& key = kFaceKeys[2 * a + side];
      if (b.has(key))
        d.faces[2 * a + side] = boundary_kind(boundary_choice(value.at(key), b.key_path(key)));
    }
    const bool low = d.faces[2 * a] == FaceBoundary::kPeriodic;
    const bool high = d.faces[2 * a + 1] == FaceBoundary::kPeriodic;
    if (low != high)
      throw InputError(path + "." + kFaceKeys[2 * a + (low ? 1 : 0)],
                       std::string("\"") + boundary_name(d.faces[2 * a + (low ? 1 : 0)]) + "\"",
                       "\"periodic\", because " + kFaceKeys[2 * a + (low ? 0 : 1)] +
                           " is periodic (periodic faces come in pairs)");
  }
}

DomainConfig read_domain(const json& value) {
  JsonObject o(value, "domain", {"min", "max", "dx", "boundaries"});
  DomainConfig d;
  d.min = o.vec3("min", Range::any("m"));
  d.max = o.vec3("max", Range::any("m"));
  for (int a = 0; a < 3; ++a)
    if (!(d.max[a] > d.min[a]))
      throw InputError(
          "domain.max[" + std::to_string(a) + "]", format_number(d.max[a]),
          "a number > domain.min[" + std::to_string(a) + "] = " + format_number(d.min[a]) + " [m]");
  d.dx = o.number("dx", Range::positive("m"));
  for (int a = 0; a < 3; ++a) {
    const double extent = d.max[a] - d.min[a];
    const double n = extent / d.dx;
    const double rounded = std::round(n);
    if (rounded < 1 || std::abs(n - rounded) > 1e-6 * std::max(1.0, rounded))
      throw InputError("domain.dx", format_number(d.dx),
                       "a spacing that divides the domain extent along " + kAxes[a] + " (" +
                           format_number(extent) + " m / dx = " + format_number(n) +
                           " cells, must be a whole number >= 1)");
    if (rounded > 1 << 20)
      throw InputError(
          "domain.dx", format_number(d.dx),
          "at most 1048576 cells per axis (" + kAxes[a] + " has " + format_number(rounded) + ")");
    d.cells[a] = static_cast<int>(rounded);
  }
  if (d.node_count() > (1LL << 34))
    throw InputError(
        "domain.dx", format_number(d.dx),
        "a lattice of at most 2^34 nodes (this one has " + std::to_string(d.node_count()) + ")");
  if (o.has("boundaries")) read_boundaries(value.at("boundaries"), "domain.boundaries", d);
  return d;
}

// --- lattice Boltzmann fluid ----------------------------------------------------------------

const std::vector<std::string> kLbmFaceKinds = {"periodic", "no_slip", "moving_wall",
                                                "velocity_inlet", "pressure_outlet"};

// fluid.boundaries.<face>: a kind string or {kind, velocity, pressure}. Default for a face that
// is not given: periodic where the solute face (domain.boundaries) is periodic, else no_slip.
// The fluid face is periodic exactly when the solute face is (both fields share one torus).
lbm::FaceCondition read_lbm_face(const json* value, int face, const DomainConfig& d) {
  const std::string path = std::string("fluid.boundaries.") + lbm::kFaceNames[face];
  const bool solute_periodic = d.faces[face] == FaceBoundary::kPeriodic;
  lbm::FaceCondition b;
  b.kind = solute_periodic ? lbm::BoundaryKind::kPeriodic : lbm::BoundaryKind::kNoSlip;
  if (value) {
    if (value->is_string()) {
      const json wrapped = {{"kind", *value}};
      b.kind = lbm::parse_boundary_kind(
          path, JsonObject(wrapped, path, {"kind"}).choice("kind", kLbmFaceKinds));
    } else {
      JsonObject o(*value, path, {"kind", "velocity", "pressure"});
      b.kind = lbm::parse_boundary_kind(path + ".kind", o.choice("kind", kLbmFaceKinds));
      b.velocity = o.vec3_or("velocity", Vec3::Zero(), Range::any("m/s"));
      b.pressure = o.number_or("pressure", 0.0, Range::any("Pa"));
    }
  }
  if ((b.kind == lbm::BoundaryKind::kPeriodic) != solute_periodic)
    throw InputError(path, "\"" + lbm::to_string(b.kind) + "\"",
                     solute_periodic ? "\"periodic\": domain.boundaries makes this face periodic"
                                     : "a wall, inlet or outlet (not \"periodic\"): "
                                       "domain.boundaries makes this face non-periodic");
  return b;
}

lbm::LbmConfig read_lbm_fluid(const json& value, const DomainConfig& d) {
  JsonObject o(value, "fluid",
               {"model", "viscosity", "density", "body_force", "initial_velocity",
                "expected_velocity", "boundaries"});
  lbm::LbmConfig c;
  c.cells = d.cells;
  c.units.dx = d.dx;
  c.viscosity = o.number_or("viscosity", 1e-6, Range::positive("m^2/s"));
  c.units.rho = o.number_or("density", 1000.0, Range::positive("kg/m^3"));
  c.body_acceleration = o.vec3_or("body_force", Vec3::Zero(), Range::any("m/s^2"));
  c.initial_velocity = o.vec3_or("initial_velocity", Vec3::Zero(), Range::any("m/s"));
  c.expected_velocity = o.number_or("expected_velocity", 0.0, Range::non_negative("m/s"));
  std::vector<std::string> face_keys(std::begin(lbm::kFaceNames), std::end(lbm::kFaceNames));
  const json empty = json::object();
  const json& faces = o.has("boundaries") ? value.at("boundaries") : empty;
  JsonObject fo(faces, "fluid.boundaries", face_keys);
  for (int f = 0; f < 6; ++f)
    c.faces[f] = read_lbm_face(fo.has(face_keys[f]) ? &faces.at(face_keys[f]) : nullptr, f, d);
  return c;
}

// The lbm keys of `numerics` (collision, precision, ...); then LbmConfig::validate(). The
// collision operator, when not given, is chosen from tau: TRT (exact walls) for tau >= 0.55,
// the regularized operator (stable near tau = 1/2) below (docs/lbm.md, stability guidance).
void finish_lbm(const json& numerics, Scene& scene) {
  if (scene.fluid.model != FlowModel::kLbm) {
    for (const char* key :
         {"collision", "trt_magic", "smagorinsky", "precision", "streaming", "mach_limit"})
      if (numerics.is_object() && numerics.contains(key))
        throw InputError(std::string("numerics.") + key, show(numerics.at(key)),
                         "no such key unless fluid.model = \"lbm\" (it sets the fluid solver)");
    return;
  }
  lbm::LbmConfig& c = scene.fluid.lbm;
  c.units.dt = scene.numerics.dt;
  JsonObject o(numerics, "numerics",
               {"dt", "end_time", "steps", "threads", "collision", "trt_magic", "smagorinsky",
                "precision", "streaming", "mach_limit", "dem_dt", "dem_safety"});
  if (o.has("collision"))
    c.collision = lbm::parse_collision(
        "numerics.collision", o.choice("collision", {"bgk", "trt", "regularized", "auto"}) == "auto"
                                  ? (c.tau() >= 0.55 ? "trt" : "regularized")
                                  : o.string("collision"));
  else
    c.collision = c.tau() >= 0.55 ? lbm::Collision::kTrt : lbm::Collision::kRegularized;
  c.trt_magic = o.number_or("trt_magic", 3.0 / 16.0, Range::between(0, 10, ""));
  c.smagorinsky = o.number_or("smagorinsky", 0.0, Range::between(0, 1, ""));
  c.precision = lbm::parse_precision("numerics.precision",
                                     o.choice_or("precision", "double", {"float", "double"}));
  c.streaming = o.choice_or("streaming", "fast", {"fast", "reference"}) == "fast"
                    ? lbm::Streaming::kFast
                    : lbm::Streaming::kReference;
  c.mach_limit = o.number_or("mach_limit", 0.5, Range::between(0, 2, ""));
  c.validate();
}

// --- fluid ----------------------------------------------------------------------------------

FluidConfig read_fluid(const json& value, const DomainConfig& domain) {
  FluidConfig f;
  const std::vector<std::string> models = {"zero", "constant", "poiseuille", "shear", "lbm"};
  std::string model = "zero";
  if (value.is_object() && value.contains("model")) {
    const json only_model = {{"model", value.at("model")}};
    model = JsonObject(only_model, "fluid", {"model"}).choice("model", models);
  }
  std::vector<std::string> keys = {"model", "density"};
  if (model == "constant") keys.push_back("velocity");
  if (model == "poiseuille") keys.insert(keys.end(), {"flow_axis", "wall_axis", "max_velocity"});
  if (model == "shear") keys.insert(keys.end(), {"flow_axis", "wall_axis", "shear_rate"});
  if (model == "lbm") {
    f.model = FlowModel::kLbm;
    f.lbm = read_lbm_fluid(value, domain);
    f.density = f.lbm.units.rho;
    return f;
  }
  JsonObject o(value, "fluid", keys);
  f.density = o.number_or("density", 0.0, Range::non_negative("kg/m^3"));
  if (model == "zero") f.model = FlowModel::kZero;
  if (model == "constant") {
    f.model = FlowModel::kConstant;
    f.velocity = o.vec3("velocity", Range::any("m/s"));
  }
  if (model == "poiseuille" || model == "shear") {
    f.model = model == "poiseuille" ? FlowModel::kPoiseuille : FlowModel::kShear;
    f.flow_axis = axis_index(o.choice_or("flow_axis", "x", kAxes));
    f.wall_axis = axis_index(o.choice_or("wall_axis", "z", kAxes));
    if (f.wall_axis == f.flow_axis)
      throw InputError("fluid.wall_axis", std::string("\"") + kAxes[f.wall_axis] + "\"",
                       "an axis other than fluid.flow_axis (\"" + kAxes[f.flow_axis] + "\")");
    if (domain.faces[2 * f.wall_axis] == FaceBoundary::kPeriodic)
      throw InputError("fluid.wall_axis", std::string("\"") + kAxes[f.wall_axis] + "\"",
                       "an axis whose domain faces are walls (reflecting or open): the " + model +
                           " profile is not periodic across " + kAxes[f.wall_axis] +
                           ", set domain.boundaries." + kAxes[f.wall_axis] + " accordingly");
    if (f.model == FlowModel::kPoiseuille)
      f.max_velocity = o.number("max_velocity", Range::any("m/s"));
    else
      f.shear_rate = o.number("shear_rate", Range::any("1/s"));
  }
  return f;
}

// --- solute ---------------------------------------------------------------------------------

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

SoluteConfig read_solute(const json& value, const DomainConfig& d, const fs::path& base_dir) {
  JsonObject o(value, "solute",
               {"diffusion", "total_mass", "mass_per_particle", "sources", "seed", "binning"});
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
  return s;
}

// --- numerics and output --------------------------------------------------------------------

NumericsConfig read_numerics(const json& value) {
  JsonObject o(value, "numerics",
               {"dt", "end_time", "steps", "threads", "collision", "trt_magic", "smagorinsky",
                "precision", "streaming", "mach_limit", "dem_dt", "dem_safety"});
  NumericsConfig n;
  n.dt = o.number("dt", Range::positive("s"));
  if (o.has("end_time") == o.has("steps"))
    throw InputError("numerics.end_time",
                     o.has("end_time") ? show(value.at("end_time")) : std::string("missing"),
                     "exactly one of numerics.end_time [s] or numerics.steps");
  if (o.has("steps")) {
    n.steps = o.integer("steps", 1, kMaxSteps);
  } else {
    const double end = o.number("end_time", Range::positive("s"));
    const double steps = end / n.dt;
    const double rounded = std::round(steps);
    if (rounded < 1 || std::abs(steps - rounded) > 1e-6 * std::max(1.0, rounded))
      throw InputError("numerics.end_time", format_number(end),
                       "a whole multiple (>= 1) of numerics.dt = " + format_number(n.dt) +
                           " s (end_time / dt = " + format_number(steps) + ")");
    if (rounded > static_cast<double>(kMaxSteps))
      throw InputError("numerics.end_time", format_number(end),
                       "at most " + std::to_string(kMaxSteps) + " steps of dt");
    n.steps = static_cast<long long>(rounded);
  }
  n.end_time = static_cast<double>(n.steps) * n.dt;
  n.threads = static_cast<int>(o.integer_or("threads", 0, 0, 1024));
  return n;
}

OutputConfig read_output(const json& value, const Scene& scene) {
  JsonObject o(value, "output",
               {"dir", "every_steps", "every_time", "fields", "particles", "bodies", "render"});
  OutputConfig out;
  out.dir = o.string_or("dir", "out");
  if (out.dir.empty()) throw InputError("output.dir", "\"\"", "a folder name");
  if (o.has("every_steps") && o.has("every_time"))
    throw InputError("output.every_time", show(value.at("every_time")),
                     "either output.every_steps or output.every_time, not both");
  if (o.has("every_time")) {
    out.every_time = o.number("every_time", Range::positive("s"));
    if (out.every_time < scene.numerics.dt * (1 - 1e-9))
      throw InputError("output.every_time", format_number(out.every_time),
                       "an interval >= numerics.dt = " + format_number(scene.numerics.dt) + " s");
  } else {
    out.every_steps =
        o.integer_or("every_steps", std::max(1LL, scene.numerics.steps / 10), 1, kMaxSteps);
  }
  const bool solute = scene.solute.enabled;
  const bool flow = scene.fluid.model != FlowModel::kZero;
  const bool lbm = scene.fluid.model == FlowModel::kLbm;
  out.write_concentration = solute;
  out.write_velocity = flow;
  out.write_density = lbm;
  if (o.has("fields")) {
    const json& fields = value.at("fields");
    std::vector<std::string> names = {"concentration", "velocity"};
    if (lbm) names.push_back("density");
    if (!fields.is_array())
      throw InputError("output.fields", show(fields), "an array of field names, " + one_of(names));
    out.write_concentration = out.write_velocity = out.write_density = false;
    for (size_t i = 0; i < fields.size(); ++i) {
      const std::string path = "output.fields[" + std::to_string(i) + "]";
      const json& f = fields[i];
      if (!f.is_string() ||
          std::find(names.begin(), names.end(), f.get<std::string>()) == names.end())
        throw InputError(path, show(f),
                         one_of(names) + (lbm ? "" : " (density needs fluid.model = \"lbm\")"));
      bool& flag = f == "concentration" ? out.write_concentration
                   : f == "velocity"    ? out.write_velocity
                                        : out.write_density;
      if (flag) throw InputError(path, show(f), "each field at most once");
      flag = true;
    }
    if (out.write_concentration && !solute)
      throw InputError("output.fields", show(fields),
                       "fields without \"concentration\": the scene has no solute section");
  }
  if (o.has("particles")) {
    JsonObject p(value.at("particles"), "output.particles", {"enabled", "subsample"});
    out.particles_enabled = p.boolean_or("enabled", true);
    out.particles_subsample = p.integer_or("subsample", 0, 0, kMaxParticles);
  }
  out.particles_enabled = out.particles_enabled && solute;
  out.bodies_enabled = scene.particles.enabled;
  if (o.has("bodies")) {
    JsonObject b(value.at("bodies"), "output.bodies", {"enabled", "surfaces", "surface_cells"});
    if (!scene.particles.enabled)
      throw InputError("output.bodies", show(value.at("bodies")),
                       "no such key without a particles section");
    out.bodies_enabled = b.boolean_or("enabled", true);
    out.body_surfaces = b.boolean_or("surfaces", true);
    out.surface_cells = static_cast<int>(b.integer_or("surface_cells", 16, 8, 128));
  }
  if (o.has("render")) {
    // `true` = all defaults, `false` = off, an object = vis::parse_render_settings (docs/vis.md).
    const json& render = value.at("render");
    if (render.is_boolean()) {
      out.render = render.get<bool>();
    } else {
      out.render_settings = vis::parse_render_settings(render, "output.render");
      out.render = out.render_settings.enabled;
    }
  }
  return out;
}

// Metaball particles run dry or in a quiescent fluid (buoyancy) in this version: the
// fluid-particle and solute-particle couplings (paper §2.4) are not built yet, so a scene that
// would need them is refused rather than run with particles the fluid and solute cannot see.
void check_particle_combination(const Scene& scene) {
  if (!scene.particles.enabled) return;
  if (scene.solute.enabled)
    throw InputError("particles", "a particles section together with a solute section",
                     "particles without solute: the solute-particle coupling (paper §2.4, cases "
                     "I-IV) is not part of this version of rwmi");
  if (scene.fluid.model != FlowModel::kZero)
    throw InputError("fluid.model", std::string("\"") + flow_model_name(scene.fluid.model) + "\"",
                     "\"zero\" with particles: the fluid-particle coupling (paper §2.4) is not "
                     "part of this version of rwmi (fluid.density still gives buoyancy)");
}

}  // namespace

json parse_json_text(const std::string& text, const std::string& origin) {
  try {
    return json::parse(text, nullptr, true, /*ignore_comments=*/true);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    const auto colon = what.find("parse error");
    throw InputError(origin,
                     "not valid JSON (" + what.substr(colon == std::string::npos ? 0 : colon) + ")",
                     "a JSON document (comments allowed)");
  }
}

void apply_override(json& scene, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set", "\"" + assignment + "\"", "key.path=value, e.g. solute.seed=7");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  json value;
  try {
    value = json::parse(text);
  } catch (const json::parse_error&) {
    value = text;  // a bare word: a string
  }
  json* node = &scene;
  std::string walked;
  size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? dot : dot - start);
    if (part.empty())
      throw InputError("--set " + key, "\"" + assignment + "\"", "a dotted path like a.b.c");
    const std::string here = walked.empty() ? part : walked + "." + part;
    if (node->is_array()) {
      char* end = nullptr;
      const long index = std::strtol(part.c_str(), &end, 10);
      if (*end != '\0' || index < 0 || index >= static_cast<long>(node->size()))
        throw InputError(here, "\"" + part + "\"",
                         "an index into " + (walked.empty() ? "the scene" : walked) + ": 0 to " +
                             std::to_string(static_cast<long>(node->size()) - 1));
      node = &(*node)[static_cast<size_t>(index)];
    } else if (node->is_object() || node->is_null()) {
      node = &(*node)[part];
    } else {
      throw InputError(walked, show(*node), "an object, to set " + key + " inside it");
    }
    walked = here;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  *node = value;
}

Scene build_scene(const json& value, const fs::path& base_dir) {
  JsonObject top(value, "",
                 {"description", "domain", "fluid", "particles", "solute", "output", "numerics"});
  if (top.has("description")) top.string("description");
  Scene scene;
  scene.source = value;
  scene.domain = read_domain(top.raw("domain"));
  scene.fluid = read_fluid(top.has("fluid") ? value.at("fluid") : json::object(), scene.domain);
  if (top.has("particles"))
    scene.particles =
        read_particles(value.at("particles"), scene.domain, scene.fluid.density, base_dir);
  if (top.has("solute")) scene.solute = read_solute(value.at("solute"), scene.domain, base_dir);
  check_particle_combination(scene);
  scene.numerics = read_numerics(top.raw("numerics"));
  finish_lbm(value.at("numerics"), scene);
  finish_dem(value.at("numerics"), scene);
  scene.output = read_output(top.has("output") ? value.at("output") : json::object(), scene);
  return scene;
}

Scene load_scene_text(const std::string& text, const std::string& origin,
                      const std::vector<std::string>& overrides, const fs::path& base_dir) {
  json value = parse_json_text(text, origin);
  for (const auto& assignment : overrides) apply_override(value, assignment);
  return build_scene(value, base_dir);
}

Scene load_scene_file(const fs::path& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in || fs::is_directory(path))
    throw InputError("SCENE", "\"" + path.string() + "\"", "a readable JSON scene file");
  std::stringstream text;
  text << in.rdbuf();
  return load_scene_text(text.str(), path.string(), overrides, path.parent_path());
}

}  // namespace rwmi::scene
