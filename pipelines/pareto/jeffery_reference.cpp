#include "pipelines/pareto/jeffery_reference.hpp"

#include <cmath>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipelines/pareto/ten_cate_reference.hpp"
#include "solver/scene/scene_parser.hpp"
#include "solver/scene/simulation.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/metaball_fit.hpp"
#include "solver/shape/shape_file.hpp"

namespace rwmi::pareto {

using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTargetAspect = 2.0;
constexpr double kDx = 1e-3, kNu = 1e-4, kNuLattice = 0.5;  // SI [m], [m^2/s]; lattice
// Wall speed U dt / dx: 0.05 at a = 5 dx, scaled by 5 / a so that Re_p = 0.125 on every lattice.
double wall_lattice(int a) {
  return 0.05 * 5.0 / a;
}

// Five control points on the x axis with weights fitted (non-negative least squares) to a
// spheroid of semi-axes (2, 1, 1).
Metaball prolate_metaball() {
  std::vector<Vec3> points;
  for (double x : {-1.2, -0.6, 0.0, 0.6, 1.2}) points.emplace_back(x, 0.0, 0.0);
  std::vector<Vec3> targets;
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 12; ++j) {
      const double t = kPi * (i + 0.5) / 24, p = 2 * kPi * j / 12;
      targets.emplace_back(kTargetAspect * std::cos(t), std::sin(t) * std::cos(p),
                           std::sin(t) * std::sin(p));
    }
  const Metaball guess(points, std::vector<double>(points.size(), 0.2));
  return fit_weights_nnls(guess, targets);
}

// Semi-axes of a shape along x and across it (y), from the surface crossings on the axes.
double extent_along(const Metaball& m, const Vec3& direction) {
  const SurfaceCrossing c =
      m.crossing_newton(m.bounding_radius() * 1.01 * direction, Vec3::Zero(), 1e-12);
  return c.point.norm();
}

struct ProlateShape {
  std::string file;
  double r_extent = 0.0, r_inertia = 0.0;
};

ProlateShape write_prolate_shape(const std::string& path) {
  ShapeFile f;
  f.name = "prolate";
  f.description = "5 control points on x, weights fitted to a spheroid of aspect ratio 2";
  f.source = "pipelines/pareto/jeffery_reference.cpp";
  f.shape = prolate_metaball();
  ProlateShape s;
  s.file = path;
  write_shape_file(s.file, f);
  s.r_extent = extent_along(f.shape, Vec3::UnitX()) / extent_along(f.shape, Vec3::UnitY());
  const MassProperties mp = compute_mass_properties(f.shape);
  // Spheroid: I_axis = m 2 b^2 / 5, I_across = m (a^2 + b^2) / 5.
  s.r_inertia = std::sqrt(2.0 * mp.principal_moments[2] / mp.principal_moments[0] - 1.0);
  return s;
}

json jeffery_scene(const ProlateShape& shape, int a, double quarter_turn_angle) {
  const double dt = kNuLattice * kDx * kDx / kNu, u_wall = wall_lattice(a) * kDx / dt;
  const Vec3 size(8 * a * kDx, 5 * a * kDx, 8 * a * kDx);
  json s = json::parse(R"({
    "domain": {"min": [0, 0, 0], "boundaries": {"x": "periodic", "y": "periodic",
               "z": "reflecting"}},
    "fluid": {"model": "lbm", "density": 1000, "viscosity": 1e-4},
    "particles": {
      "materials": [{"name": "neutral", "density": 1000, "normal_stiffness": 1000,
                     "restitution": 0.5, "friction": 0.3}],
      "gravity": [0, 0, 0]
    },
    "output": {"dir": "out/fluid_particle_jeffery", "every_steps": 1000000}
  })");
  s["domain"]["max"] = {size.x(), size.y(), size.z()};
  s["domain"]["dx"] = kDx;
  s["fluid"]["boundaries"] = {{"z_min", {{"kind", "moving_wall"}, {"velocity", {-u_wall, 0, 0}}}},
                              {"z_max", {{"kind", "moving_wall"}, {"velocity", {u_wall, 0, 0}}}}};
  const double volume_radius = a * kDx / std::cbrt(shape.r_extent);  // a b^2 = R^3
  s["particles"]["shapes"] = json::array(
      {{{"name", "prolate"}, {"file", shape.file}, {"equivalent_radius", volume_radius}}});
  // The axis (x of the shape file) tilted by `quarter_turn_angle` from x toward z.
  const double half = -0.5 * quarter_turn_angle;
  s["particles"]["bodies"] =
      json::array({{{"shape", "prolate"},
                    {"material", "neutral"},
                    {"position", {0.5 * size.x(), 0.5 * size.y(), 0.5 * size.z()}},
                    {"orientation", {std::cos(half), 0.0, std::sin(half), 0.0}}}});
  s["numerics"] = {{"dt", dt}, {"steps", 1}};
  return s;
}

// The long axis (smallest principal moment) in the x-z plane, as an angle doubled (so that
// the sign-less axis is continuous), unwrapped by the caller.
double doubled_axis_angle(const dem::RigidBodies& b) {
  int axis = 0;
  for (int k = 1; k < 3; ++k)
    if (b.inertia[0][k] < b.inertia[0][axis]) axis = k;
  const Vec3 e = b.rotation(0).col(axis);
  return std::atan2(2.0 * e.x() * e.z(), e.x() * e.x() - e.z() * e.z());
}

// Least-squares line w = A + B s (s = sin^2 theta) through the samples.
struct RateFit {
  double n = 0, s = 0, w = 0, ss = 0, sw = 0;
  void add(double x, double y) { n += 1, s += x, w += y, ss += x * x, sw += x * y; }
  double slope() const { return (n * sw - s * w) / (n * ss - s * s); }
  double intercept() const { return (w - slope() * s) / n; }
  double aspect_ratio() const { return std::sqrt((intercept() + slope()) / intercept()); }
  double shear() const { return 2 * intercept() + slope(); }
};

// The long axis's angle in the x-z plane, continuous (it decreases: the flow turns z into x),
// and the times at which it crosses a multiple of pi/2 (linear interpolation in the step).
struct AxisTracker {
  double last_doubled = 0.0, angle = 0.0;
  std::vector<double> crossings;
  explicit AxisTracker(double doubled) : last_doubled(doubled), angle(0.5 * doubled) {}
  void update(double doubled, double time, double dt, bool record) {
    double d = doubled - last_doubled;
    d -= 2 * kPi * std::round(d / (2 * kPi));
    last_doubled = doubled;
    const double before = angle;
    angle += 0.5 * d;
    const double level = 0.5 * kPi * std::floor(before / (0.5 * kPi));
    if (record && angle < level && before >= level)
      crossings.push_back(time - dt * (level - angle) / (before - angle));
  }
};

}  // namespace

JefferyResult run_jeffery_orbit(const JefferySpec& spec, std::ostream* trace_csv) {
  const int a = spec.half_length;
  const ProlateShape shape = write_prolate_shape(spec.shape_file);
  const scene::Scene scene = scene::build_scene(jeffery_scene(shape, a, 0.25 * kPi), ".");
  scene::Simulation sim(scene);
  const dem::RigidBodies& body = sim.dem()->bodies();
  const double dt = scene.numerics.dt, height = 8 * a * kDx;
  JefferyResult r;
  r.r_extent = shape.r_extent;
  r.r_inertia = shape.r_inertia;
  r.shear = 2.0 * wall_lattice(a) * kDx / dt / height;  // gamma [1/s]
  const double t_start = 0.25 * height * height / kNu;  // ~10 e-folds of the start-up mode
  r.period_from_r_extent = 2 * kPi / r.shear * (shape.r_extent + 1.0 / shape.r_extent);
  r.period_from_r_inertia = 2 * kPi / r.shear * (shape.r_inertia + 1.0 / shape.r_inertia);
  AxisTracker axis(doubled_axis_angle(body));
  RateFit fit;
  MapCheck map;
  const int q = spec.quarter_periods;
  const long max_steps = std::lround((t_start + (0.5 + 0.25 * q) * r.period_from_r_extent) / dt);
  for (long k = 1; k <= max_steps && static_cast<int>(axis.crossings.size()) <= q; ++k) {
    sim.advance();
    const bool timed = sim.time() >= t_start;
    if (timed && !axis.crossings.empty())
      fit.add(std::pow(std::sin(axis.angle), 2), body.angular_velocity_world(0).y());
    axis.update(doubled_axis_angle(body), sim.time(), dt, timed);
    if (trace_csv && k % 25 == 0)
      *trace_csv << sim.time() << ',' << axis.angle << ',' << body.angular_velocity_world(0).y()
                 << '\n';
    if (k % 500 == 0) map.check(sim);
  }
  r.mismatches = map.mismatches;
  r.checks = map.checks;
  r.reynolds = r.shear * std::pow(a * kDx, 2) / kNu;
  r.completed = static_cast<int>(axis.crossings.size()) > q;
  if (!r.completed) return r;
  r.period = 4.0 * (axis.crossings[q] - axis.crossings[0]) / q;
  r.r_orbit = fit.aspect_ratio();
  r.period_reference = 2 * kPi / r.shear * (r.r_orbit + 1.0 / r.r_orbit);
  r.shear_fit_ratio = fit.shear() / r.shear;
  return r;
}

}  // namespace rwmi::pareto
