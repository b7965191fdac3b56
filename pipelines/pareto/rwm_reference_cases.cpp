#include "pipelines/pareto/rwm_reference_cases.hpp"

#include <array>
#include <cmath>

#include "solver/rwm/concentration.hpp"
#include "solver/rwm/random_walk.hpp"
#include "solver/rwm/solute_sources.hpp"

namespace rwmi::pareto {
namespace {

constexpr double kL = kPointSourceBox, kD = kPointSourceDiffusion;
constexpr int kImages = 2;  // periodic images -2..2: sigma <= 0.015 m, the rest < 1e-40

double normal_cdf(double z) {
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

// The analytic solution per axis: a 1D Gaussian (centre c, std s) wrapped on [0, L).
struct WrappedGaussian {
  double c, s, dx;
  // Probability of cell i (its exact expected share of the particles).
  double cell_probability(int i) const {
    double p = 0.0;
    for (int m = -kImages; m <= kImages; ++m) {
      const double shift = c + m * kL;
      p += normal_cdf(((i + 1) * dx - shift) / s) - normal_cdf((i * dx - shift) / s);
    }
    return p;
  }
  // Point density at node i (Eq. 31 / 34 per axis).
  double point_density(int i) const {
    double g = 0.0;
    for (int m = -kImages; m <= kImages; ++m) {
      const double d = (i + 0.5) * dx - c - m * kL;
      g += std::exp(-d * d / (2 * s * s)) / (std::sqrt(2 * M_PI) * s);
    }
    return g;
  }
};

// The two node indices nearest to coordinate c (cell-centred nodes, periodic).
std::array<int, 2> nearest_two_nodes(double c, int n, double dx) {
  const int lo = static_cast<int>(std::floor(c / dx - 0.5));
  return {((lo % n) + n) % n, ((lo + 1) % n + n) % n};
}

struct ProfileInput {
  const std::vector<std::uint32_t>& counts;
  const NodeGrid& grid;
  double dx, time;
  std::uint64_t particles;
  std::array<WrappedGaussian, 3> exact;
  std::ostream* csv;
  const char* case_name;
};

// Profile along `axis` through the (wrapped) centre: fills e_cell, e_analytic, e_noise.
void profile(const ProfileInput& in, int axis, AxisCheck& out) {
  const double volume = in.dx * in.dx * in.dx, n_p = static_cast<double>(in.particles);
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  const auto nb = nearest_two_nodes(in.exact[b].c, in.grid.n[b], in.dx);
  const auto nc = nearest_two_nodes(in.exact[c].c, in.grid.n[c], in.dx);
  double sum_d2 = 0, sum_cell2 = 0, sum_eq_d2 = 0, sum_eq2 = 0, sum_var = 0;
  for (int i = 0; i < in.grid.n[axis]; ++i) {
    double sim = 0, cell = 0, eq = 0, var = 0;
    for (int jb : nb)
      for (int jc : nc) {
        std::array<int, 3> idx;
        idx[axis] = i, idx[b] = jb, idx[c] = jc;
        const double n = in.counts[in.grid.linear_index(idx[0], idx[1], idx[2])];
        double p = 1, d = 1;
        for (int a = 0; a < 3; ++a) {
          p *= in.exact[a].cell_probability(idx[a]);
          d *= in.exact[a].point_density(idx[a]);
        }
        sim += n / (4 * volume);
        cell += n_p * p / (4 * volume);
        eq += n_p * d / 4;  // Eq. 31 / 34 with M = N m_s, m_s = 1
        var += n_p * p / (16 * volume * volume);
      }
    sum_d2 += (sim - cell) * (sim - cell);
    sum_cell2 += cell * cell;
    sum_eq_d2 += (sim - eq) * (sim - eq);
    sum_eq2 += eq * eq;
    sum_var += var;
    if (in.csv)
      *in.csv << in.case_name << ',' << in.time << ',' << "xyz"[axis] << ',' << (i + 0.5) * in.dx
              << ',' << sim << ',' << cell << ',' << eq << '\n';
  }
  out.e_cell = std::sqrt(sum_d2 / sum_cell2);
  out.e_analytic = std::sqrt(sum_eq_d2 / sum_eq2);
  out.e_noise = std::sqrt(sum_var / sum_cell2);
}

// Plane-averaged profile along `axis`: fills e_plane and e_plane_noise.
void plane_profile(const ProfileInput& in, int axis, AxisCheck& out) {
  const int b = (axis + 1) % 3, c = (axis + 2) % 3;
  const double n_p = static_cast<double>(in.particles);
  const double plane_volume = in.grid.n[b] * in.grid.n[c] * in.dx * in.dx * in.dx;
  std::vector<double> plane(in.grid.n[axis], 0.0);
  for (int k = 0; k < in.grid.n[2]; ++k)
    for (int j = 0; j < in.grid.n[1]; ++j)
      for (int i = 0; i < in.grid.n[0]; ++i) {
        const int idx[3] = {i, j, k};
        plane[idx[axis]] += in.counts[in.grid.linear_index(i, j, k)];
      }
  double sum_d2 = 0, sum_eq2 = 0, sum_var = 0;
  for (int i = 0; i < in.grid.n[axis]; ++i) {
    const double sim = plane[i] / plane_volume;
    const double eq = n_p * in.exact[axis].point_density(i) / (kL * kL);  // Eq. 31 / 34
    const double expected = n_p * in.exact[axis].cell_probability(i);
    sum_d2 += (sim - eq) * (sim - eq);
    sum_eq2 += eq * eq;
    sum_var += expected / (plane_volume * plane_volume);
  }
  out.e_plane = std::sqrt(sum_d2 / sum_eq2);
  out.e_plane_noise = std::sqrt(sum_var / sum_eq2);
}

// The walk with each step's periodic wrap undone (counted per particle and axis), so that the
// moments compare with the free-space solution.
class UnwrappedWalk {
 public:
  UnwrappedWalk(const PointSourceSpec& spec, const Vec3& x0)
      : spec_(spec),
        domain_(make_box_domain(Vec3::Zero(), Vec3::Constant(kL), FaceBoundary::kPeriodic)),
        sampler_(spec.velocity.isZero() ? VelocitySampler(ZeroFlow{})
                                        : VelocitySampler(ConstantFlow{spec.velocity})) {
    ledger_.record_injected(add_point_source(p_, x0, spec.particles, 0));
    p_.track_previous(true);
    for (auto& w : wraps_) w.assign(spec.particles, 0);
  }
  void advance_to(long step) {
    const RandomWalkParams params{kD, spec_.dt, spec_.seed, 0};
    for (; step_ < step; ++step_) {
      random_walk_step(p_, sampler_, domain_, params, step_, ledger_);
      const std::vector<double>* now[3] = {&p_.x, &p_.y, &p_.z};
      const std::vector<double>* before[3] = {&p_.x_prev, &p_.y_prev, &p_.z_prev};
      for (int a = 0; a < 3; ++a)
        for (std::size_t i = 0; i < p_.size(); ++i) {
          const double d = (*now[a])[i] - (*before[a])[i];
          wraps_[a][i] += (d < -0.5 * kL) - (d > 0.5 * kL);
        }
    }
  }
  // Variance error and mean offset along axis a about the exact centre.
  void moments(int a, double centre, double s2, AxisCheck& out) const {
    const std::vector<double>* coord[3] = {&p_.x, &p_.y, &p_.z};
    double sum = 0, sum2 = 0;
    const double n = static_cast<double>(p_.size());
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const double d = (*coord[a])[i] + kL * wraps_[a][i] - centre;
      sum += d;
      sum2 += d * d;
    }
    out.variance_rel_error = (sum2 / n - s2) / s2;
    out.mean_offset = sum / n;
  }
  const SoluteParticles& particles() const { return p_; }
  const SoluteDomain& domain() const { return domain_; }
  const SoluteLedger& ledger() const { return ledger_; }

 private:
  const PointSourceSpec& spec_;
  SoluteDomain domain_;
  VelocitySampler sampler_;
  SoluteParticles p_;
  SoluteLedger ledger_;
  std::vector<std::int32_t> wraps_[3];
  long step_ = 0;
};

}  // namespace

double PointSourceResult::worst_profile_error() const {
  double worst = 0.0;
  for (const PointSourceCheckpoint& c : checkpoints)
    for (const AxisCheck& a : c.axes) worst = std::max(worst, a.e_analytic);
  return worst;
}

double PointSourceResult::worst_plane_error() const {
  double worst = 0.0;
  for (const PointSourceCheckpoint& c : checkpoints)
    for (const AxisCheck& a : c.axes) worst = std::max(worst, a.e_plane);
  return worst;
}

PointSourceResult run_point_source(const PointSourceSpec& spec, std::ostream* profile_csv,
                                   const char* case_name) {
  const Vec3 x0 = Vec3::Constant(0.5 * kL);
  UnwrappedWalk walk(spec, x0);
  const NodeGrid grid = node_grid_for(walk.domain(), spec.bin_width);
  PointSourceResult result;
  std::vector<std::uint32_t> counts;
  for (const double t_check : spec.times) {
    const long steps = std::lround(t_check / spec.dt);
    walk.advance_to(steps);
    const double t = steps * spec.dt, s2 = 2 * kD * t;
    const Vec3 centre_unwrapped = x0 + spec.velocity * t;
    PointSourceCheckpoint cp;
    cp.time = t;
    cp.axes.resize(3);
    for (int a = 0; a < 3; ++a) walk.moments(a, centre_unwrapped[a], s2, cp.axes[a]);
    count_per_node(walk.particles(), grid, counts);
    ProfileInput in{counts, grid,        spec.bin_width, t, walk.particles().size(),
                    {},     profile_csv, case_name};
    for (int a = 0; a < 3; ++a)
      in.exact[a] = {centre_unwrapped[a] - kL * std::floor(centre_unwrapped[a] / kL), std::sqrt(s2),
                     spec.bin_width};
    for (int a = 0; a < 3; ++a) {
      profile(in, a, cp.axes[a]);
      plane_profile(in, a, cp.axes[a]);
    }
    result.checkpoints.push_back(cp);
    result.ledger_balanced = result.ledger_balanced && walk.ledger().balanced();
  }
  result.particles_left = walk.particles().size();
  return result;
}

}  // namespace rwmi::pareto
