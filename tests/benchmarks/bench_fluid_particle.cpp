// Fluid-particle coupling cost (issue 11) at the paper's §4 size: 120 x 120 x 180 nodes,
// no-slip walls on all six faces, tau = 0.5006, regularized collision, double, with 50 bodies
// of shape A (volume-equivalent radius R = 5 dx) at random non-overlapping places and
// orientations, every body moving (an oscillating translation of peak lattice speed 0.01 along
// a random direction and a rotation of 2e-3 rad/step about a random axis, the size of the §4
// case's motion). Rows (fluid_particle/<kind>/threads:N), per step:
//   plain           the lattice step without bodies;
//   coupled_<rule>  the coupled fluid step with numerics.bounce_back = rule (ibb, linear,
//                   halfway): lattice step with the bodies' links, forces, and the
//                   moving-boundary update (re-classification, links, refill, reset);
// with MLUPS (all nodes), the ratio to a plain step timed in the same loop (interleaved), the
// coupling's cost split by part (ms per step: link rule in the lattice step = coupled lattice
// step minus plain; classify, links, refill, reset, handoff from MappingStats), and the
// roofline share of the plain step (bench_roofline.hpp).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "solver/common/parallel.hpp"
#include "solver/common/rng.hpp"
#include "solver/common/timer.hpp"
#include "solver/coupling/fluid_particle.hpp"
#include "solver/lbm/lbm_solver.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/shape_file.hpp"
#include "tests/benchmarks/bench_roofline.hpp"

namespace {

using namespace rwmi;

constexpr int kBodies = 50;
constexpr double kRadius = 5.0;  // volume-equivalent radius [dx]

lbm::LbmConfig paper4_lattice() {
  lbm::LbmConfig c;
  c.cells = {120, 120, 180};
  c.units = Units{1.0, 1.0, 1.0};
  c.viscosity = (0.5006 - 0.5) / 3.0;
  c.collision = lbm::Collision::kRegularized;
  c.precision = lbm::Precision::kDouble;
  c.expected_velocity = 0.02;
  for (auto& f : c.faces) f.kind = lbm::BoundaryKind::kNoSlip;
  return c;
}

// 50 bodies of shape A, bounding spheres apart, inside the walls; each with its motion.
struct MovingBodies {
  std::vector<Metaball> shapes;
  coupling::BodyKinematics kin;
  std::vector<Vec3> direction, axis;
  MovingBodies() {
    const Metaball a =
        read_shape_file(std::string(RWMI_SOURCE_DIR) + "/data/particles/A.json").shape;
    shapes.push_back(scaled_to_equivalent_radius(a, kRadius));
    const double r = shapes[0].bounding_radius() + 1.0;
    const Vec3 box(120.0, 120.0, 180.0);
    for (std::uint64_t k = 0; kin.size() < kBodies; ++k) {
      const auto w = philox_words(2024, k, 0);
      const Vec3 u(unit_closed_open(w[0]), unit_closed_open(w[1]), unit_closed_open(w[2]));
      const Vec3 c = Vec3::Constant(r + 2) + u.cwiseProduct(box - Vec3::Constant(2 * r + 4));
      bool free = true;
      for (const Vec3& o : kin.centre) free = free && (o - c).norm() > 2 * r + 2;
      if (!free) continue;
      const auto v = philox_words(2024, k, 1);
      const Vec3 d = Vec3(unit_closed_open(v[0]), unit_closed_open(v[1]), unit_closed_open(v[2])) -
                     Vec3::Constant(0.5);
      Pose p;
      p.position = c - shapes[0].bounding_centre();
      p.orientation =
          Eigen::Quaterniond(Eigen::AngleAxisd(6.0 * unit_closed_open(v[3]), d.normalized()));
      kin.pose.push_back(p);
      kin.shape.push_back(0);
      kin.centre.push_back(c);
      kin.velocity.push_back(Vec3::Zero());
      kin.angular_velocity.push_back(2e-3 * d.normalized());
      kin.moves.push_back(1);
      direction.push_back(d.normalized());
      axis.push_back(d.normalized());
    }
  }
  // The prescribed motion from step s to s + 1 (lattice units: dt = dx = 1).
  void advance(long s) {
    for (std::size_t i = 0; i < kin.size(); ++i) {
      const Vec3 v = 0.01 * std::sin(2.0 * M_PI * s / 500.0) * direction[i];
      kin.velocity[i] = v;
      const Eigen::Quaterniond turn(Eigen::AngleAxisd(kin.angular_velocity[i].norm(), axis[i]));
      const Vec3 centre = kin.centre[i] + v;
      // Rotate the shape frame about the centre, then translate.
      kin.pose[i].orientation = (turn * kin.pose[i].orientation).normalized();
      kin.pose[i].position = centre + turn * (kin.pose[i].position - kin.centre[i]);
      kin.centre[i] = centre;
    }
  }
};

double roofline(const lbm::LbmConfig& c, int threads) {
  const index_t cells = static_cast<index_t>(c.cells[0]) * c.cells[1] * c.cells[2];
  return bench::roofline_cells_per_second(8, threads, cells);
}

void fluid_particle_plain(benchmark::State& state, int threads) {
  const lbm::LbmConfig c = paper4_lattice();
  const double probe = roofline(c, threads);
  set_thread_count(threads);
  auto fluid = lbm::LbmSolver::create(c);
  fluid->run(2);
  Stopwatch clock;
  for (auto _ : state) fluid->run(2);
  const double per_step = clock.seconds() / (2.0 * state.iterations());
  state.counters["ms_per_step [ms]"] = per_step * 1e3;
  state.counters["MLUPS [MLUPS]"] = fluid->node_count() / per_step * 1e-6;
  state.counters["roofline_share [1]"] = fluid->node_count() / per_step / probe;
  set_thread_count(0);
}

// The median over consecutive step pairs (one even and one odd AA step each) of coupled time /
// plain time: robust to the load spikes of a shared machine, which hit single steps, where the
// ratio of the sums is not.
double median_pair_ratio(const std::vector<double>& plain, const std::vector<double>& coupled) {
  std::vector<double> ratios;
  for (std::size_t i = 0; i + 1 < plain.size(); i += 2)
    ratios.push_back((coupled[i] + coupled[i + 1]) / (plain[i] + plain[i + 1]));
  if (ratios.empty()) return 0.0;
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  return ratios[ratios.size() / 2];
}

// Each iteration times one step of a plain lattice of the same size, then one coupled step
// (interleaved, so that the ratio holds while the machine's load drifts).
void fluid_particle_coupled(benchmark::State& state, coupling::BounceBack rule, int threads) {
  const lbm::LbmConfig c = paper4_lattice();
  set_thread_count(threads);
  auto plain_fluid = lbm::LbmSolver::create(c);
  MovingBodies bodies;
  auto fluid = lbm::LbmSolver::create(c);
  coupling::FluidParticleParams params;
  params.rule = rule;
  coupling::FluidParticleCoupling coupling(bodies.shapes, *fluid, params);
  coupling.update(bodies.kin);
  std::vector<Vec3> force, torque;
  long s = 0;
  for (; s < 4; ++s) {  // warm-up: both AA phases, the first moves
    plain_fluid->step();
    fluid->step();
    coupling.forces(force, torque);
    bodies.advance(s);
    coupling.update(bodies.kin);
  }
  double plain = 0, coupled = 0, lattice = 0;
  coupling::MappingStats total;  // of the updates, summed
  long steps = 0;
  std::vector<double> plain_times, coupled_times;  // per step, for the median ratio
  for (auto _ : state) {
    Stopwatch clock;
    plain_fluid->step();
    const double p = clock.seconds();
    clock.restart();
    fluid->step();
    coupling.forces(force, torque);
    lattice += clock.seconds();
    bodies.advance(s++);
    coupling.update(bodies.kin);
    const double c = clock.seconds();
    plain += p;
    coupled += c;
    plain_times.push_back(p);
    coupled_times.push_back(c);
    total.add(coupling.stats());
    ++steps;
  }
  const double per_step = coupled / steps, plain_step = plain / steps;
  state.counters["ratio_median [1]"] = median_pair_ratio(plain_times, coupled_times);
  state.counters["ms_per_step [ms]"] = per_step * 1e3;
  state.counters["MLUPS [MLUPS]"] = fluid->node_count() / per_step * 1e-6;
  state.counters["ratio_to_plain [1]"] = per_step / plain_step;
  state.counters["plain_ms [ms]"] = plain_step * 1e3;
  state.counters["link_rule_ms [ms]"] = (lattice / steps - plain_step) * 1e3;
  state.counters["classify_ms [ms]"] = total.classify_s / steps * 1e3;
  state.counters["links_ms [ms]"] = total.links_s / steps * 1e3;
  state.counters["refill_ms [ms]"] = total.refill_s / steps * 1e3;
  state.counters["reset_ms [ms]"] = total.reset_s / steps * 1e3;
  state.counters["handoff_ms [ms]"] = total.handoff_s / steps * 1e3;
  state.counters["links [1]"] = static_cast<double>(total.links) / steps;
  state.counters["links_carried [1]"] = static_cast<double>(total.links_carried) / steps;
  state.counters["f_evaluations [1]"] = static_cast<double>(total.f_evaluations) / steps;
  state.counters["nodes_tested [1]"] = static_cast<double>(total.nodes_tested) / steps;
  set_thread_count(0);
}

}  // namespace

const bool registered = [] {
  for (int threads : {1, 2}) {
    const std::string t = "/threads:" + std::to_string(threads);
    benchmark::RegisterBenchmark(
        ("fluid_particle/plain" + t).c_str(),
        [threads](benchmark::State& st) { fluid_particle_plain(st, threads); })
        ->MinTime(2.0)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond);
    for (coupling::BounceBack rule :
         {coupling::BounceBack::kVelocityInterpolated, coupling::BounceBack::kLinear,
          coupling::BounceBack::kHalfway}) {
      if (threads == 1 && rule != coupling::BounceBack::kVelocityInterpolated) continue;
      const std::string name =
          std::string("fluid_particle/coupled_") + coupling::bounce_back_name(rule) + t;
      benchmark::RegisterBenchmark(
          name.c_str(),
          [rule, threads](benchmark::State& st) { fluid_particle_coupled(st, rule, threads); })
          ->MinTime(3.0)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
    }
  }
  return true;
}();
