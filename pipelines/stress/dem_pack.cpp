// Resting pack under gravity (dem_stress.hpp): poured and settled once at a safe step, then
// continued at each dt / dt_crit.
#include <algorithm>
#include <cmath>

#include "pipelines/stress/dem_stress.hpp"
#include "solver/common/error.hpp"
#include "solver/dem/dem_system.hpp"
#include "solver/dem/placement.hpp"
#include "solver/dem/rigid_body.hpp"

namespace rwmi::stress {
namespace {

constexpr double kGravity = 9.81;

struct PackBox {
  double side = 0.0, fill_height = 0.0;
};

// A square box about ceil(sqrt(N / 3)) bounding diameters wide (>= 3), filled to a height where
// the bounding spheres take 20 % of the volume (a loose random sequential fill).
PackBox pack_box(const dem::ContactShape& shape, int count) {
  const double d = 2.0 * shape.bounding_radius;
  PackBox b;
  b.side = d * std::max(3.0, std::ceil(std::sqrt(count / 3.0)));
  const double sphere = 4.0 / 3.0 * M_PI * std::pow(shape.bounding_radius, 3);
  b.fill_height = std::max(2.0 * d, count * sphere / (0.2 * b.side * b.side));
  return b;
}

dem::DemConfig pack_config(const dem::ContactShape& shape, const PackSettings& s,
                           const PackBox& box) {
  dem::DemConfig c;
  dem::Material m;
  m.normal_stiffness = s.stiffness;
  m.restitution = s.restitution;
  m.friction = s.friction;
  c.materials = {m};
  c.body_forces.gravity = Vec3(0, 0, -kGravity);
  c.domain.lo = Vec3::Zero();
  c.domain.hi = Vec3(box.side, box.side, box.fill_height + 2.0 * shape.bounding_radius);
  const std::pair<Vec3, Vec3> walls[] = {{Vec3::Zero(), Vec3::UnitZ()},
                                         {Vec3::Zero(), Vec3::UnitX()},
                                         {Vec3(box.side, 0, 0), -Vec3::UnitX()},
                                         {Vec3::Zero(), Vec3::UnitY()},
                                         {Vec3(0, box.side, 0), -Vec3::UnitY()}};
  for (const auto& [point, normal] : walls) {
    dem::PlaneWall w;
    w.point = point;
    w.normal = normal;
    c.walls.push_back(w);
  }
  c.dt = 1.0;  // set from the critical step once the bodies exist
  return c;
}

dem::DemSystem poured_pack(const dem::ContactShape& shape, const PackSettings& s) {
  const PackBox box = pack_box(shape, s.count);
  dem::DemSystem sys(pack_config(shape, s, box), {shape});
  const std::vector<double> radii(static_cast<std::size_t>(s.count), shape.bounding_radius);
  const std::vector<Vec3> centres = dem::random_sequential_fill(
      Vec3::Zero(), Vec3(box.side, box.side, box.fill_height), radii, s.seed);
  if (centres.size() != radii.size())
    throw InputError("stress pack", std::to_string(s.count) + " bodies",
                     "a count that fits the pack's fill region");
  for (std::size_t i = 0; i < centres.size(); ++i)
    sys.add_body(0, 0, centres[i], dem::random_orientation(s.seed, i));
  sys.config().dt = s.settle_ratio * sys.critical_time_step();
  sys.advance(static_cast<int>(std::ceil(s.settle_time / sys.config().dt)));
  return sys;
}

PackResult measure(const dem::DemSystem& settled, double ratio, const PackSettings& s,
                   double energy_unit) {
  dem::DemSystem sys = settled;
  PackResult r;
  r.ratio = ratio;
  r.critical_dt = sys.critical_time_step();
  r.dt = ratio * r.critical_dt;
  sys.config().dt = r.dt;
  const double e0 = sys.total_energy();
  const long steps = static_cast<long>(std::ceil(s.measure_time / r.dt));
  const double dilation = sys.shapes()[0].dilation;
  const double radius = sys.shapes()[0].equivalent_radius();
  const double t0 = sys.time();
  for (long n = 0; n < steps; ++n) {
    sys.step();
    const double e = sys.total_energy();
    const double kinetic = dem::total_kinetic_energy(sys.bodies()) / energy_unit;
    r.max_overlap_ratio = std::max(r.max_overlap_ratio, sys.stats().max_overlap_ratio);
    if (!std::isfinite(e) || sys.stats().failed > 0 || kinetic > 100.0) {
      r.blew_up = true;
      break;
    }
  }
  const double elapsed = std::max(sys.time() - t0, r.dt);
  r.energy_growth_rate = (sys.total_energy() - e0) / energy_unit / elapsed;
  r.kinetic_end = dem::total_kinetic_energy(sys.bodies()) / energy_unit;
  r.max_overlap_radius = r.max_overlap_ratio * dilation / radius;
  if (r.blew_up && !std::isfinite(r.energy_growth_rate)) r.energy_growth_rate = 1e30;
  return r;
}

}  // namespace

std::vector<PackResult> run_pack(const dem::ContactShape& shape, const PackSettings& s,
                                 const std::vector<double>& ratios) {
  const dem::DemSystem settled = poured_pack(shape, s);
  double weight_scale = 0.0;  // N m g R_eq
  for (std::size_t i = 0; i < settled.bodies().size(); ++i)
    weight_scale += settled.bodies().mass[i] * kGravity * shape.equivalent_radius();
  std::vector<PackResult> out;
  for (double ratio : ratios) out.push_back(measure(settled, ratio, s, weight_scale));
  return out;
}

}  // namespace rwmi::stress
