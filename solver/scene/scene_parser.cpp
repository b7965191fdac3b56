#include "solver/scene/scene_parser.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "solver/common/error.hpp"
#include "solver/common/json_text.hpp"
#include "solver/scene/fluid_parser.hpp"
#include "solver/scene/json_reader.hpp"
#include "solver/scene/particles_parser.hpp"
#include "solver/scene/scene_keys.hpp"
#include "solver/scene/solute_parser.hpp"

namespace rwmi::scene {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::vector<std::string> kBoundaryKinds = {"periodic", "reflecting", "open"};
const std::vector<std::string> kFaceKeys = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};

FaceBoundary boundary_kind(const std::string& name) {
  return name == "periodic"     ? FaceBoundary::kPeriodic
         : name == "reflecting" ? FaceBoundary::kReflecting
                                : FaceBoundary::kOpen;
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

// --- numerics and output --------------------------------------------------------------------

NumericsConfig read_numerics(const json& value) {
  JsonObject o(value, "numerics", kNumericsKeys);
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
  n.solute_every = o.integer_or("solute_every", 1, 1, 1000000);
  n.overlap_halo = o.boolean_or("overlap_halo", true);
  if (o.has("blocks")) {
    const json& b = value.at("blocks");
    if (!b.is_array() || b.size() != 3 || !b[0].is_number_integer() || !b[1].is_number_integer() ||
        !b[2].is_number_integer() || b[0] < 1 || b[1] < 1 || b[2] < 1 || b[0] > 65536 ||
        b[1] > 65536 || b[2] > 65536)
      throw InputError("numerics.blocks", show(b),
                       "three whole numbers of blocks per axis, each 1 to 65536, e.g. [1, 1, 2]");
    n.blocks = {b[0].get<int>(), b[1].get<int>(), b[2].get<int>()};
  }
  if (n.steps % n.solute_every != 0)
    throw InputError("numerics.solute_every", std::to_string(n.solute_every),
                     "a divisor of the step count " + std::to_string(n.steps) +
                         " (the last random-walk step must end with the run)");
  return n;
}

// output.fields: the names, each at most once, each valid for the scene.
void read_fields(const json& fields, const Scene& scene, OutputConfig& out) {
  const bool solute = scene.solute.enabled;
  const bool lbm = scene.fluid.model == FlowModel::kLbm;
  std::vector<std::string> names = {"concentration", "velocity"};
  if (lbm) names.push_back("density");
  names.push_back("solid");
  if (!fields.is_array())
    throw InputError("output.fields", show(fields), "an array of field names, " + one_of(names));
  out.write_concentration = out.write_velocity = out.write_density = out.write_solid = false;
  for (size_t i = 0; i < fields.size(); ++i) {
    const std::string path = "output.fields[" + std::to_string(i) + "]";
    const json& f = fields[i];
    if (!f.is_string() ||
        std::find(names.begin(), names.end(), f.get<std::string>()) == names.end())
      throw InputError(path, show(f),
                       one_of(names) + (lbm ? "" : " (density needs fluid.model = \"lbm\")"));
    bool& flag = f == "concentration" ? out.write_concentration
                 : f == "velocity"    ? out.write_velocity
                 : f == "solid"       ? out.write_solid
                                      : out.write_density;
    if (flag) throw InputError(path, show(f), "each field at most once");
    flag = true;
  }
  if (out.write_concentration && !solute)
    throw InputError("output.fields", show(fields),
                     "fields without \"concentration\": the scene has no solute section");
  if (out.write_solid && !(lbm && scene.bodies.enabled))
    throw InputError("output.fields", show(fields),
                     "fields without \"solid\": the solid map (body id per node) needs "
                     "fluid.model = \"lbm\" and a particles section");
}

// output.boundary_height: `true`, or {enabled, camera_axis ("x" | "y"), level (0, 1)}. Needs a
// solute; z is the vertical (gravity, when there are bodies, along -z).
BoundaryHeightConfig read_boundary_height(const json& value, const Scene& scene) {
  const std::string path = "output.boundary_height";
  BoundaryHeightConfig b;
  if (value.is_boolean()) {
    b.enabled = value.get<bool>();
  } else {
    JsonObject o(value, path, {"enabled", "camera_axis", "level"});
    b.enabled = o.boolean_or("enabled", true);
    b.camera_axis = o.choice_or("camera_axis", "y", {"x", "y"}) == "x" ? 0 : 1;
    Range level = Range::between(0, 1, "");
    level.min_inclusive = false;
    level.max_inclusive = false;
    b.level = o.number_or("level", 0.5, level);
  }
  if (!b.enabled) return b;
  if (!scene.solute.enabled)
    throw InputError(path, show(value),
                     "no such key without a solute section (it measures "
                     "the top of the solute layer)");
  const Vec3 g = scene.bodies.forces.gravity;
  if (scene.bodies.enabled && !(g.z() < 0 && std::abs(g.x()) + std::abs(g.y()) <= 1e-12 * -g.z()))
    throw InputError(path, show(value),
                     "a scene whose particles.gravity points along -z (z is the vertical of the "
                     "boundary height); gravity is " +
                         show_vec(g));
  return b;
}

// The `every_time` interval of object o [s]: positive and at least one step numerics.dt.
double step_interval(JsonObject& o, const Scene& scene) {
  const double t = o.number("every_time", Range::positive("s"));
  if (t < scene.numerics.dt * (1 - 1e-9))
    throw InputError(o.key_path("every_time"), format_number(t),
                     "an interval >= numerics.dt = " + format_number(scene.numerics.dt) + " s");
  return t;
}

// output.dispersion: `true`, or {enabled, every_steps | every_time, direction}. Needs a solute;
// the direction defaults to the oscillation's (particles.oscillation), else x.
DispersionConfig read_dispersion(const json& value, const Scene& scene, const OutputConfig& out) {
  const std::string path = "output.dispersion";
  DispersionConfig d;
  d.every_steps = out.every_steps;
  d.every_time = out.every_time;
  if (scene.bodies.enabled && scene.bodies.forces.oscillation.period > 0 &&
      scene.bodies.forces.oscillation.direction.norm() > 0)
    d.direction = scene.bodies.forces.oscillation.direction.normalized();
  if (value.is_boolean()) {
    d.enabled = value.get<bool>();
  } else {
    JsonObject o(value, path, {"enabled", "every_steps", "every_time", "direction"});
    d.enabled = o.boolean_or("enabled", true);
    if (o.has("every_steps") && o.has("every_time"))
      throw InputError(o.key_path("every_time"), show(value.at("every_time")),
                       "either every_steps or every_time, not both");
    if (o.has("every_steps")) {
      d.every_steps = o.integer("every_steps", 1, kMaxSteps);
      d.every_time = 0.0;
    }
    if (o.has("every_time")) {
      d.every_time = step_interval(o, scene);
      d.every_steps = 0;
    }
    if (o.has("direction")) {
      const Vec3 v = o.vec3("direction", Range::any(""));
      if (!(v.norm() > 0))
        throw InputError(o.key_path("direction"), show_vec(v), "a non-zero vector");
      d.direction = v.normalized();
    }
  }
  if (d.enabled && !scene.solute.enabled)
    throw InputError(path, show(value),
                     "no such key without a solute section (it measures the solute's z profile)");
  return d;
}

// output.checkpoint: {"every_steps": N} or {"every_time": T}, optional "keep" (default 2).
CheckpointConfig read_checkpoint(const json& value, const Scene& scene) {
  JsonObject o(value, "output.checkpoint", {"every_steps", "every_time", "keep"});
  CheckpointConfig c;
  if (o.has("every_steps") == o.has("every_time"))
    throw InputError("output.checkpoint", show(value),
                     "exactly one of output.checkpoint.every_steps or .every_time [s]");
  if (o.has("every_time")) {
    c.every_time = step_interval(o, scene);
  } else {
    c.every_steps = o.integer("every_steps", 1, kMaxSteps);
  }
  c.keep = static_cast<int>(o.integer_or("keep", 2, 1, 1000));
  c.enabled = true;
  return c;
}

OutputConfig read_output(const json& value, const Scene& scene) {
  JsonObject o(value, "output",
               {"dir", "every_steps", "every_time", "fields", "particles", "bodies", "render",
                "boundary_height", "dispersion", "checkpoint"});
  OutputConfig out;
  out.dir = o.string_or("dir", "out");
  if (out.dir.empty()) throw InputError("output.dir", "\"\"", "a folder name");
  if (o.has("every_steps") && o.has("every_time"))
    throw InputError("output.every_time", show(value.at("every_time")),
                     "either output.every_steps or output.every_time, not both");
  if (o.has("every_time")) {
    out.every_time = step_interval(o, scene);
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
  if (o.has("fields")) read_fields(value.at("fields"), scene, out);
  if (o.has("particles")) {
    JsonObject p(value.at("particles"), "output.particles", {"enabled", "subsample"});
    out.solute_cloud_enabled = p.boolean_or("enabled", true);
    out.solute_cloud_subsample = p.integer_or("subsample", 0, 0, kMaxParticles);
  }
  out.solute_cloud_enabled = out.solute_cloud_enabled && solute;
  out.bodies_enabled = scene.bodies.enabled;
  if (o.has("bodies")) {
    JsonObject b(value.at("bodies"), "output.bodies",
                 {"enabled", "surfaces", "surface_cells", "every_steps"});
    if (!scene.bodies.enabled)
      throw InputError("output.bodies", show(value.at("bodies")),
                       "no such key without a particles section");
    out.bodies_enabled = b.boolean_or("enabled", true);
    out.body_surfaces = b.boolean_or("surfaces", true);
    out.surface_cells = static_cast<int>(b.integer_or("surface_cells", 16, 8, 128));
    // bodies.csv rows every N steps (default: at the output steps of the VTK series).
    out.bodies_every_steps = b.integer_or("every_steps", 0, 1, kMaxSteps);
  }
  if (o.has("render")) {
    // `true` = all defaults, `false` = off, an object = parse_render_settings (docs/vis.md).
    const json& render = value.at("render");
    if (render.is_boolean()) {
      out.render = render.get<bool>();
    } else {
      out.render_settings = parse_render_settings(render, "output.render");
      out.render = out.render_settings.enabled;
    }
  }
  if (o.has("boundary_height"))
    out.boundary_height = read_boundary_height(value.at("boundary_height"), scene);
  if (o.has("dispersion")) out.dispersion = read_dispersion(value.at("dispersion"), scene, out);
  if (o.has("checkpoint")) out.checkpoint = read_checkpoint(value.at("checkpoint"), scene);
  return out;
}

// Metaball particles run dry, in a quiescent fluid (buoyancy) or in the lattice-Boltzmann
// fluid (the fluid-particle coupling, paper §2.4.3), with or without solute. A prescribed flow
// cannot see the bodies, so it is refused with particles rather than run through them.
void check_particle_combination(const Scene& scene) {
  if (!scene.bodies.enabled) return;
  if (scene.fluid.model != FlowModel::kZero && scene.fluid.model != FlowModel::kLbm)
    throw InputError("fluid.model", std::string("\"") + flow_model_name(scene.fluid.model) + "\"",
                     "\"zero\" or \"lbm\" with particles: a prescribed flow does not see the "
                     "bodies (fluid.density still gives buoyancy with \"zero\")");
}

}  // namespace

json parse_json_text(const std::string& text, const std::string& origin) {
  return parse_json_strict(text, origin);
}

void apply_override(json& scene, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set", "\"" + assignment + "\"", "key.path=value, e.g. solute.seed=7");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  json value;
  if (!try_parse_json_strict(text, "--set " + key, value)) value = text;  // a bare word
  json* node = &scene;
  std::string walked;
  size_t start = 0;
  for (int level = 0;; ++level) {
    if (level >= kMaxJsonDepth)
      throw InputError(
          "--set " + key, "a key path of more than " + std::to_string(kMaxJsonDepth) + " levels",
          "a dotted path into the scene (at most " + std::to_string(kMaxJsonDepth) + " levels)");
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
    scene.bodies =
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
  const std::string text = read_input_file(path, "SCENE");
  return load_scene_text(text, path.string(), overrides, path.parent_path());
}

}  // namespace rwmi::scene
