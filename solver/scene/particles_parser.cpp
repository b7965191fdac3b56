#include "solver/scene/particles_parser.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "solver/common/error.hpp"
#include "solver/common/memory.hpp"
#include "solver/dem/contact_shape_metaball.hpp"
#include "solver/dem/placement.hpp"
#include "solver/dem/shape_bounds.hpp"
#include "solver/dem/time_step.hpp"
#include "solver/imaging/release_orientation.hpp"
#include "solver/scene/json_reader.hpp"
#include "solver/scene/particle_system.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/metaball.hpp"
#include "solver/shape/shape_file.hpp"

namespace rwmi::scene {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const char* const kFaceKeys[6] = {"x_min", "x_max", "y_min", "y_max", "z_min", "z_max"};

const json& array_at(const json& value, const std::string& path) {
  if (!value.is_array() || value.empty()) throw InputError(path, show(value), "a non-empty array");
  return value;
}

std::string item(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// A relative shape file is looked up next to the scene file, then in the working directory.
fs::path resolve_file(const std::string& name, const fs::path& base_dir, const std::string& key) {
  const fs::path file(name);
  if (file.is_absolute()) {
    if (fs::is_regular_file(file)) return file;
  } else {
    for (const fs::path& dir : {base_dir, fs::current_path()})
      if (fs::is_regular_file(dir / file)) return dir / file;
  }
  throw InputError(key, "\"" + name + "\"",
                   "a readable shape file (relative paths are looked up in " + base_dir.string() +
                       " and in the working directory)");
}

BodyShapeConfig read_shape(const json& value, const std::string& path, double dilation,
                           const fs::path& base_dir) {
  JsonObject o(value, path, {"name", "file", "equivalent_radius"});
  BodyShapeConfig s;
  s.name = o.string("name");
  s.file = resolve_file(o.string("file"), base_dir, o.key_path("file"));
  s.equivalent_radius = o.number("equivalent_radius", Range::positive("m"));
  ShapeFile file;
  try {
    file = read_shape_file(s.file.string());
  } catch (const InputError& e) {
    throw InputError(o.key_path("file"), "\"" + s.file.string() + "\"",
                     std::string("a valid rwmi-metaball shape file (") + e.what() + ")");
  }
  s.shape = scaled_to_equivalent_radius(file.shape, s.equivalent_radius);
  s.contact = dem::contact_shape_from_metaball(s.shape, dilation * s.equivalent_radius);
  dem::tighten_bounding_radius(s.contact);
  return s;
}

dem::Material read_material(const json& value, const std::string& path, std::string& name) {
  JsonObject o(value, path,
               {"name", "density", "normal_stiffness", "tangential_stiffness_ratio", "restitution",
                "friction", "rolling_friction"});
  dem::Material m;
  name = o.string("name");
  m.density = o.number_or("density", m.density, Range::positive("kg/m^3"));
  m.normal_stiffness = o.number_or("normal_stiffness", m.normal_stiffness, Range::positive("N/m"));
  m.tangential_stiffness_ratio = o.number_or(
      "tangential_stiffness_ratio", m.tangential_stiffness_ratio, Range::between(0, 10, ""));
  Range restitution = Range::between(0, 1, "");
  restitution.min_inclusive = false;
  m.restitution = o.number_or("restitution", m.restitution, restitution);
  m.friction = o.number_or("friction", m.friction, Range::non_negative(""));
  m.rolling_friction = o.number_or("rolling_friction", m.rolling_friction, Range::non_negative(""));
  dem::validate_material(m, path);
  return m;
}

// Index of `name` in `names`, or an InputError listing them.
int lookup(const std::vector<std::string>& names, const std::string& name, const std::string& key,
           const char* what) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  throw InputError(key, "\"" + name + "\"",
                   std::string("the name of one of the ") + what + ": " + one_of(names));
}

std::vector<std::string> shape_names(const BodiesConfig& p) {
  std::vector<std::string> names;
  for (const auto& s : p.shapes) names.push_back(s.name);
  return names;
}

int material_of(JsonObject& o, const BodiesConfig& p) {
  if (!o.has("material")) return 0;
  return lookup(p.material_names, o.string("material"), o.key_path("material"), "materials");
}

// "max_projection_down": the paper's §3.2 release, the plane of the maximum projected area
// perpendicular to gravity (solver/imaging/release_orientation.hpp), as the file frame's pose.
Eigen::Quaterniond broadside_file_orientation(const BodyShapeConfig& s, const Vec3& gravity,
                                              const std::string& key) {
  if (!(gravity.norm() > 0))
    throw InputError(key, "\"max_projection_down\"", "a non-zero particles.gravity");
  // x_principal = R x_shape + t: the principal axes in the shape-file frame are R's rows.
  const Mat3 axes = s.contact.shape_to_principal.toRotationMatrix().transpose();
  return max_projection_release(s.shape, gravity, axes).shape_to_world;
}

// A unit quaternion [w, x, y, z] of the shape file's frame, or "max_projection_down", as the
// principal frame's orientation.
Eigen::Quaterniond read_orientation(JsonObject& o, const BodyShapeConfig& s, const Vec3& gravity) {
  const dem::ContactShape& shape = s.contact;
  if (!o.has("orientation")) return shape.shape_to_principal.conjugate();
  const json& q = o.raw("orientation");
  const std::string key = o.key_path("orientation");
  if (q.is_string() && q.get<std::string>() == "max_projection_down")
    return (broadside_file_orientation(s, gravity, key) * shape.shape_to_principal.conjugate())
        .normalized();
  if (!q.is_array() || q.size() != 4)
    throw InputError(key, show(q),
                     "a quaternion [w, x, y, z] (normalised on reading) or "
                     "\"max_projection_down\" (maximum projected area perpendicular to gravity)");
  Eigen::Quaterniond r(
      number_at(q[0], key + "[0]", Range::any("")), number_at(q[1], key + "[1]", Range::any("")),
      number_at(q[2], key + "[2]", Range::any("")), number_at(q[3], key + "[3]", Range::any("")));
  if (!(r.norm() > 1e-12)) throw InputError(key, show(q), "a non-zero quaternion");
  // x_world = q_file x_file and x_file = R^-1 (x_principal - t): the principal orientation is
  // q_file * shape_to_principal^-1.
  return (r.normalized() * shape.shape_to_principal.conjugate()).normalized();
}

// The bounding sphere of a body must lie inside the domain on every non-periodic axis.
void check_inside(const DomainConfig& d, const Vec3& x, double radius, const std::string& key) {
  for (int a = 0; a < 3; ++a) {
    if (d.faces[2 * a] == FaceBoundary::kPeriodic) {
      if (x[a] < d.min[a] || x[a] > d.max[a])
        throw InputError(key, show_vec(x), "a centre inside the domain along the periodic axis");
      continue;
    }
    if (x[a] - radius < d.min[a] || x[a] + radius > d.max[a])
      throw InputError(key, show_vec(x),
                       "a centre at least the bounding radius " + format_number(radius) +
                           " m away from the domain walls " + show_vec(d.min) + " to " +
                           show_vec(d.max) + " m");
  }
}

BodyConfig read_body(const json& value, const std::string& path, const BodiesConfig& p,
                     const DomainConfig& d) {
  JsonObject o(value, path,
               {"shape", "material", "position", "orientation", "velocity", "angular_velocity",
                "fixed", "driven"});
  BodyConfig b;
  b.shape = lookup(shape_names(p), o.string("shape"), o.key_path("shape"), "particles.shapes");
  b.material = material_of(o, p);
  const dem::ContactShape& shape = p.shapes[b.shape].contact;
  b.position = o.vec3("position", Range::any("m"));
  check_inside(d, b.position, shape.bounding_radius, o.key_path("position"));
  b.orientation = read_orientation(o, p.shapes[b.shape], p.forces.gravity);
  b.velocity = o.vec3_or("velocity", Vec3::Zero(), Range::any("m/s"));
  b.angular_velocity = o.vec3_or("angular_velocity", Vec3::Zero(), Range::any("rad/s"));
  b.fixed = o.boolean_or("fixed", false);
  b.driven = o.boolean_or("driven", false);
  if (b.fixed && b.driven)
    throw InputError(o.key_path("driven"), "true",
                     "not together with \"fixed\": true (a fixed body does not move, a driven "
                     "one moves with its velocity and angular_velocity)");
  return b;
}

// particles.fill[i]: `count` bodies cycling through `shapes`, placed by random sequential
// addition of their bounding spheres in [min, max] (default: the domain), random orientations,
// random velocities of standard deviation `speed` per component.
void read_fill(const json& value, const std::string& path, const DomainConfig& d, BodiesConfig& p) {
  JsonObject o(value, path, {"count", "shapes", "material", "min", "max", "seed", "speed"});
  const long long count = o.integer("count", 1, 10000000);
  // Placement and the DEM state take about kBodyBytes per body (the module plan's estimate):
  // a count that cannot fit is refused before placement allocates it.
  constexpr double kBodyBytes = 3000.0;
  if (static_cast<double>(count) * kBodyBytes > available_memory_bytes())
    throw InputError(o.key_path("count"), std::to_string(count),
                     "a count whose bodies fit in memory: " + std::to_string(count) + " x " +
                         format_number(kBodyBytes) + " bytes exceeds " +
                         describe_available_memory());
  const json& names = array_at(o.raw("shapes"), o.key_path("shapes"));
  std::vector<int> shapes;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const std::string key = item(o.key_path("shapes"), k);
    if (!names[k].is_string()) throw InputError(key, show(names[k]), "a shape name");
    shapes.push_back(lookup(shape_names(p), names[k].get<std::string>(), key, "particles.shapes"));
  }
  const int material = material_of(o, p);
  Vec3 lo = o.vec3_or("min", d.min, Range::any("m"));
  Vec3 hi = o.vec3_or("max", d.max, Range::any("m"));
  for (int a = 0; a < 3; ++a)
    if (!(lo[a] >= d.min[a] && hi[a] <= d.max[a] && hi[a] > lo[a]))
      throw InputError(o.key_path("max"), show_vec(hi),
                       "a region min < max inside the domain " + show_vec(d.min) + " to " +
                           show_vec(d.max) + " m (min = " + show_vec(lo) + ")");
  const auto seed = static_cast<std::uint64_t>(o.integer_or("seed", 1, 0, 9007199254740991LL));
  const double speed = o.number_or("speed", 0.0, Range::non_negative("m/s"));
  std::vector<double> radii;
  for (long long k = 0; k < count; ++k)
    radii.push_back(p.shapes[shapes[k % shapes.size()]].contact.bounding_radius);
  std::vector<dem::Sphere> occupied;
  for (const BodyConfig& b : p.initial)
    occupied.push_back({b.position, p.shapes[b.shape].contact.bounding_radius});
  const std::vector<Vec3> centres = dem::random_sequential_fill(lo, hi, radii, seed, occupied);
  if (static_cast<long long>(centres.size()) < count)
    throw InputError(o.key_path("count"), std::to_string(count),
                     "a count that fits: only " + std::to_string(centres.size()) +
                         " bodies found room in the region " + show_vec(lo) + " to " +
                         show_vec(hi) +
                         " m (random sequential addition of bounding spheres, largest first); "
                         "enlarge " +
                         o.key_path("min") + "/max or the domain, or lower the count");
  for (long long k = 0; k < count; ++k) {
    BodyConfig b;
    b.shape = shapes[k % shapes.size()];
    b.material = material;
    b.position = centres[k];
    b.orientation = dem::random_orientation(seed, static_cast<std::uint64_t>(k));
    b.velocity = dem::random_velocity(seed, static_cast<std::uint64_t>(k), speed);
    p.initial.push_back(b);
  }
}

dem::PlaneWall read_wall(const json& value, const std::string& path, const BodiesConfig& p) {
  JsonObject o(value, path, {"point", "normal", "velocity", "material"});
  dem::PlaneWall w;
  w.point = o.vec3("point", Range::any("m"));
  w.normal = o.vec3("normal", Range::any(""));
  w.velocity = o.vec3_or("velocity", Vec3::Zero(), Range::any("m/s"));
  w.material = material_of(o, p);
  dem::validate_wall(w, path);
  return w;
}

// Every non-periodic domain face is a wall for the particles (normal into the domain).
void add_domain_walls(const DomainConfig& d, BodiesConfig& p) {
  for (int f = 0; f < 6; ++f) {
    if (d.faces[f] == FaceBoundary::kPeriodic) continue;
    dem::PlaneWall w;
    const int a = f / 2;
    w.point = f % 2 == 0 ? d.min : d.max;
    w.normal = (f % 2 == 0 ? 1.0 : -1.0) * Vec3::Unit(a);
    p.walls.push_back(w);
  }
}

dem::PrescribedAcceleration read_oscillation(const json& value, const std::string& path) {
  JsonObject o(value, path, {"amplitude", "period", "direction", "phase"});
  dem::PrescribedAcceleration a;
  a.amplitude = o.number("amplitude", Range::any("m/s^2"));
  a.period = o.number("period", Range::positive("s"));
  a.direction = o.vec3("direction", Range::any(""));
  if (!(a.direction.norm() > 0))
    throw InputError(o.key_path("direction"), show_vec(a.direction), "a non-zero vector");
  a.direction.normalize();
  a.phase = o.number_or("phase", 0.0, Range::any("rad"));
  return a;
}

// Explicit bodies must not start inside each other: a body whose centre of mass lies inside
// another body's surface (Eq. 3, f >= 1) overlaps it beyond what any contact can resolve (two
// coincident bodies have no contact normal at all). Pairs whose bounding spheres are apart are
// skipped; random fills never overlap (placement by bounding spheres).
void check_explicit_overlaps(const dem::DemSystem& system, const BodiesConfig& p,
                             std::size_t explicit_count) {
  const dem::RigidBodies& b = system.bodies();
  for (std::size_t i = 0; i < explicit_count; ++i)
    for (std::size_t j = i + 1; j < explicit_count; ++j) {
      const double reach = p.shapes[b.shape[i]].contact.bounding_radius +
                           p.shapes[b.shape[j]].contact.bounding_radius;
      if ((b.position[i] - b.position[j]).squaredNorm() >= reach * reach) continue;
      const bool j_in_i =
          value_world(p.shapes[b.shape[i]].shape, system.shape_frame_pose(i), b.position[j]) >= 1.0;
      const bool i_in_j =
          value_world(p.shapes[b.shape[j]].shape, system.shape_frame_pose(j), b.position[i]) >= 1.0;
      if (j_in_i || i_in_j)
        throw InputError(item("particles.bodies", j) + ".position", show_vec(b.position[j]),
                         "a position where the body does not overlap particles.bodies[" +
                             std::to_string(i) + "] at " + show_vec(b.position[i]) +
                             " m (the centre of one lies inside the other)");
    }
}

// A body resting on a contact compresses it by m |a| / k_n (a = gravity plus the prescribed
// oscillation); beyond half the dilation radius R_s the spring cannot hold the body and it
// passes through walls and other bodies.
void check_weight_against_stiffness(const dem::DemSystem& system, const BodiesConfig& p) {
  const double accel = p.forces.gravity.stableNorm() + std::abs(p.forces.oscillation.amplitude);
  if (!(accel > 0.0)) return;
  const dem::RigidBodies& b = system.bodies();
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.fixed[i] || b.driven[i]) continue;
    const double k = system.config().materials[b.material[i]].normal_stiffness;
    const double rs = p.shapes[b.shape[i]].contact.dilation;
    const double limit = 0.5 * rs * k / b.mass[i];
    if (!(accel <= limit))
      throw InputError("particles.gravity", show_vec(p.forces.gravity),
                       "an acceleration (with particles.oscillation.amplitude) of at most " +
                           format_number(limit) + " m/s^2: body " + std::to_string(i) + " (mass " +
                           format_number(b.mass[i]) +
                           " kg) would compress its contacts by m|a|/k_n = " +
                           format_number(b.mass[i] * accel / k) +
                           " m, more than half its dilation radius " + format_number(rs) +
                           " m; raise the material's normal_stiffness or lower the acceleration");
  }
}

}  // namespace

BodiesConfig read_particles(const json& value, const DomainConfig& d, double fluid_density,
                            const fs::path& base_dir) {
  JsonObject o(value, "particles",
               {"shapes", "materials", "dilation_fraction", "gravity", "oscillation", "walls",
                "bodies", "fill"});
  BodiesConfig p;
  p.enabled = true;
  Range dilation = Range::between(0, 0.9, "");
  dilation.min_inclusive = false;
  p.dilation_fraction = o.number_or("dilation_fraction", 0.2, dilation);
  const json& shapes = array_at(o.raw("shapes"), "particles.shapes");
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    p.shapes.push_back(
        read_shape(shapes[i], item("particles.shapes", i), p.dilation_fraction, base_dir));
    for (std::size_t j = 0; j < i; ++j)
      if (p.shapes[j].name == p.shapes[i].name)
        throw InputError(item("particles.shapes", i) + ".name", "\"" + p.shapes[i].name + "\"",
                         "a name not used by another shape");
  }
  if (o.has("materials")) {
    const json& materials = array_at(o.raw("materials"), "particles.materials");
    for (std::size_t i = 0; i < materials.size(); ++i) {
      std::string name;
      p.materials.push_back(read_material(materials[i], item("particles.materials", i), name));
      p.material_names.push_back(name);
    }
  } else {
    p.materials.push_back(dem::Material{});
    p.material_names.push_back("default");
  }
  p.forces.gravity = o.vec3_or("gravity", Vec3(0, 0, -9.81), Range::any("m/s^2"));
  p.forces.fluid_density = fluid_density;
  if (o.has("oscillation"))
    p.forces.oscillation = read_oscillation(o.raw("oscillation"), "particles.oscillation");
  if (o.has("walls")) {
    const json& walls = array_at(o.raw("walls"), "particles.walls");
    for (std::size_t i = 0; i < walls.size(); ++i)
      p.walls.push_back(read_wall(walls[i], item("particles.walls", i), p));
  }
  add_domain_walls(d, p);
  if (!o.has("bodies") && !o.has("fill"))
    throw InputError("particles.bodies", "missing",
                     "particles.bodies (explicit) and/or particles.fill (random placement)");
  if (o.has("bodies")) {
    const json& bodies = array_at(o.raw("bodies"), "particles.bodies");
    for (std::size_t i = 0; i < bodies.size(); ++i)
      p.initial.push_back(read_body(bodies[i], item("particles.bodies", i), p, d));
  }
  p.explicit_count = p.initial.size();
  if (o.has("fill")) {
    const json& fills = array_at(o.raw("fill"), "particles.fill");
    for (std::size_t i = 0; i < fills.size(); ++i)
      read_fill(fills[i], item("particles.fill", i), d, p);
  }
  return p;
}

void finish_dem(const json& numerics, Scene& scene) {
  BodiesConfig& p = scene.bodies;
  if (!p.enabled) {
    for (const char* key : {"dem_dt", "dem_safety", "dem_max_failed_solves"})
      if (numerics.is_object() && numerics.contains(key))
        throw InputError(std::string("numerics.") + key, show(numerics.at(key)),
                         "no such key without a particles section (it sets the DEM)");
    return;
  }
  const double dt = scene.numerics.dt;
  Range safety = Range::between(0, 1, "");
  safety.min_inclusive = false;
  const json empty = json::object();
  const json& n = numerics.is_object() ? numerics : empty;
  p.safety = n.contains("dem_safety") ? number_at(n.at("dem_safety"), "numerics.dem_safety", safety)
                                      : dem::kDefaultDemSafety;
  if (n.contains("dem_max_failed_solves")) {
    const json& v = n.at("dem_max_failed_solves");
    const double count =
        number_at(v, "numerics.dem_max_failed_solves", Range::between(0, 1e15, ""));
    if (std::floor(count) != count)
      throw InputError("numerics.dem_max_failed_solves", show(v), "a whole number >= 0");
    p.max_failed_solves = static_cast<long long>(count);
  }
  const auto system = make_dem_system(scene);
  check_explicit_overlaps(*system, p, p.explicit_count);
  check_weight_against_stiffness(*system, p);
  p.critical_dt = system->critical_time_step();
  const double allowed = p.safety * p.critical_dt;
  if (n.contains("dem_dt")) {
    p.dem_dt = number_at(n.at("dem_dt"), "numerics.dem_dt", Range::positive("s"));
    if (p.dem_dt > allowed * (1 + 1e-12))
      throw InputError("numerics.dem_dt", format_number(p.dem_dt),
                       "(0, " + format_number(allowed) + "] s = numerics.dem_safety " +
                           format_number(p.safety) + " x the critical step " +
                           format_number(p.critical_dt) +
                           " s of these particles (stiffest material, lightest body); lower "
                           "numerics.dem_dt or the normal_stiffness");
    if (p.dem_dt > dt * (1 + 1e-12))
      throw InputError("numerics.dem_dt", format_number(p.dem_dt),
                       "at most numerics.dt = " + format_number(dt) + " s (DEM sub-steps)");
    p.sub_steps = dem::dem_sub_steps(dt, p.dem_dt);
  } else {
    // Only fixed or driven bodies: nothing responds to forces, the critical step is infinite; one
    // sub-step per step. The ratio is checked before it becomes an integer.
    const double needed = std::ceil(dt / allowed * (1 - 1e-12));
    if (!(needed <= dem::kMaxDemSubSteps))
      throw InputError("numerics.dt", format_number(dt),
                       "at most " + format_number(dem::kMaxDemSubSteps * allowed) +
                           " s: these particles need DEM sub-steps of at most " +
                           format_number(allowed) + " s (numerics.dem_safety " +
                           format_number(p.safety) + " x the critical step " +
                           format_number(p.critical_dt) + " s), and a step holds at most " +
                           format_number(dem::kMaxDemSubSteps) + " of them");
    p.sub_steps = std::max(1LL, static_cast<long long>(needed));
    p.dem_dt = dt / static_cast<double>(p.sub_steps);
  }
  // The DEM's own consistency checks (periodic lengths against the particle size, materials).
  system->config().dt = p.dem_dt;
  system->config().validate(system->bodies(), system->shapes());
  if (p.sub_steps > 1000000)
    throw InputError("numerics.dt", format_number(dt),
                     "at most 1e6 DEM sub-steps per step (now " + std::to_string(p.sub_steps) +
                         " of " + format_number(p.dem_dt) + " s)");
}

}  // namespace rwmi::scene
