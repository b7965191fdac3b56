#include "solver/scene/fluid_parser.hpp"

#include "solver/common/error.hpp"
#include "solver/scene/json_reader.hpp"
#include "solver/scene/scene_keys.hpp"

namespace rwmi::scene {

using nlohmann::json;

namespace {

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

}  // namespace

// The lbm keys of `numerics` (collision, precision, ...); then LbmConfig::validate(). The
// collision operator, when not given, is chosen from tau: TRT (exact walls) for tau >= 0.55,
// the regularized operator (stable near tau = 1/2) below (docs/lbm.md, stability guidance).
void finish_lbm(const json& numerics, Scene& scene) {
  if (scene.fluid.model != FlowModel::kLbm) {
    for (const char* key : {"collision", "trt_magic", "smagorinsky", "precision", "streaming",
                            "mach_limit", "bounce_back", "hydro_force_average"})
      if (numerics.is_object() && numerics.contains(key))
        throw InputError(std::string("numerics.") + key, show(numerics.at(key)),
                         "no such key unless fluid.model = \"lbm\" (it sets the fluid solver)");
    return;
  }
  lbm::LbmConfig& c = scene.fluid.lbm;
  c.units.dt = scene.numerics.dt;
  JsonObject o(numerics, "numerics", kNumericsKeys);
  if (o.has("bounce_back")) {
    if (!scene.bodies.enabled)
      throw InputError("numerics.bounce_back", show(numerics.at("bounce_back")),
                       "no such key without a particles section (it sets the bodies' walls)");
    const std::string rule = o.choice("bounce_back", {"ibb", "linear", "halfway"});
    scene.bodies.bounce_back = rule == "ibb"       ? coupling::BounceBack::kVelocityInterpolated
                               : rule == "halfway" ? coupling::BounceBack::kHalfway
                                                   : coupling::BounceBack::kLinear;
  }
  if (o.has("hydro_force_average")) {
    if (!scene.bodies.enabled)
      throw InputError("numerics.hydro_force_average", show(numerics.at("hydro_force_average")),
                       "no such key without a particles section (it sets the bodies' forces)");
    scene.bodies.hydro_force_average = o.boolean_or("hydro_force_average", true);
  }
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

}  // namespace rwmi::scene
