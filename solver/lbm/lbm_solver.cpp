#include "solver/lbm/lbm_solver.hpp"

#include "solver/common/log.hpp"
#include "solver/lbm/collision.hpp"
#include "solver/lbm/lattice_solver.hpp"

namespace rwmi::lbm {

std::unique_ptr<LbmSolver> LbmSolver::create(const LbmConfig& config) {
  config.validate();
  for (const std::string& w : config.warnings()) log_warning("lbm: " + w);
  if (config.precision == Precision::kFloat) return std::make_unique<LatticeSolver<float>>(config);
  return std::make_unique<LatticeSolver<double>>(config);
}

LbmSolver::LbmSolver(const LbmConfig& config) : config_(config) {
  nodes_ = static_cast<index_t>(config.cells[0]) * config.cells[1] * config.cells[2];
  for (int a = 0; a < 3; ++a)
    force_lb_[a] = config.units.acceleration_to_lattice(config.body_acceleration[a]);
  solid_.assign(nodes_, 0);
}

Vec3 LbmSolver::link_force_si(int group) const {
  const Vec3& p = group_momentum_.at(group);
  return Vec3(config_.units.force_to_si(p.x()), config_.units.force_to_si(p.y()),
              config_.units.force_to_si(p.z()));
}

void LbmSolver::set_equilibrium(index_t n, double rho, const Vec3& u) {
  // Guo's scheme: the stored populations carry momentum rho u - F/2.
  for (int i = 0; i < kQ; ++i)
    set_population(i, n, kW[i] + equilibrium_shifted<double>(i, rho, u.x(), u.y(), u.z()));
}

void LbmSolver::moments(index_t n, double& rho, Vec3& u) const {
  double r = 0, j[3] = {0, 0, 0};
  for (int i = 0; i < kQ; ++i) {
    const double f = population(i, n);
    r += f;
    for (int a = 0; a < 3; ++a) j[a] += kE[i][a] * f;
  }
  rho = r;
  u = Vec3(j[0] + 0.5 * force_lb_[0], j[1] + 0.5 * force_lb_[1], j[2] + 0.5 * force_lb_[2]) / r;
}

void LbmSolver::update_macroscopic() {
  if (macro_step_ == steps_) return;
  compute_moments(density_, velocity_);
  const double to_u = config_.units.dx / config_.units.dt, to_rho = config_.units.rho;
  for_each_cell(nodes_, [&](index_t n) {
    density_[n] *= to_rho;
    for (auto& c : velocity_) c[n] *= to_u;
  });
  macro_step_ = steps_;
}

const std::array<std::vector<double>, 3>& LbmSolver::velocity_si() {
  update_macroscopic();
  return velocity_;
}

const std::vector<double>& LbmSolver::density_si() {
  update_macroscopic();
  return density_;
}

std::string LbmSolver::describe() const {
  return config_.describe();
}

double LbmSolver::bytes_per_update() const {
  const double value = config_.precision == Precision::kFloat ? 4.0 : 8.0;
  // AA: 19 reads + 19 writes of one array. Reference: collide (19 r + 19 w) then stream
  // (19 r + 19 w); write-allocate traffic not counted.
  return (config_.streaming == Streaming::kFast ? 2 : 4) * kQ * value;
}

}  // namespace rwmi::lbm
