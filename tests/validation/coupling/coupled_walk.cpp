#include "tests/validation/coupling/coupled_walk.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "solver/common/parallel.hpp"

namespace rwmi::validation {

void add_fixed_sphere(CoupledWalk& w, const Vec3& centre, double radius) {
  w.shapes.push_back(Metaball({Vec3::Zero()}, {radius * radius}));
  Pose pose;
  pose.position = centre;
  w.poses.pose.push_back(pose);
  w.poses.shape.push_back(static_cast<int>(w.shapes.size()) - 1);
}

void run_coupled(CoupledWalk& w, int steps) {
  coupling::SoluteBodyParams params;
  params.diffusion = w.walk.diffusion;
  params.dt = w.walk.dt;
  params.seed = w.walk.seed;
  const coupling::SoluteBodyInteraction interaction(w.shapes, w.domain, params);
  w.particles.track_previous(true);
  if (w.step == 0) interaction.remove_inside(w.particles, w.poses, w.ledger);
  for (int s = 0; s < steps; ++s, ++w.step) {
    const auto step = static_cast<std::uint64_t>(w.step);
    random_walk_step(w.particles, ZeroFlow{}, w.domain, w.walk, step, w.ledger);
    w.stats.add(interaction.apply(w.particles, w.poses, w.poses, step, w.ledger));
    ASSERT_TRUE(w.ledger.matches(w.particles.size()))
        << "step " << w.step << ": " << w.ledger.summary() << ", stored " << w.particles.size();
    const auto n = static_cast<index_t>(w.particles.size());
    const index_t inside = parallel_sum<index_t>(
        n, [&](index_t i) { return interaction.inside_any(w.particles.position(i), w.poses); });
    ASSERT_EQ(inside, 0) << "solute particles inside the body after step " << w.step;
  }
}

double normal_cdf(double z) {
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

}  // namespace rwmi::validation
