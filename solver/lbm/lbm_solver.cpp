#include "solver/lbm/lbm_solver.hpp"

#include <algorithm>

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

void LbmSolver::particle_momentum_from_exact() {
  group_momentum_.resize(particle_exact_.size());
  group_torque_.resize(particle_exact_.size());
  for (std::size_t g = 0; g < particle_exact_.size(); ++g)
    for (int a = 0; a < 3; ++a) {
      group_momentum_[g][a] = particle_exact_[g][a].value();
      group_torque_[g][a] = particle_exact_[g][3 + a].value();
    }
}

void LbmSolver::reduce_link_momentum(
    const std::function<void(std::int64_t*, int)>& sum_over_ranks) {
  constexpr std::size_t kWords = ExactSum::kWords;
  std::vector<std::int64_t> words(particle_exact_.size() * 6 * kWords);
  std::int64_t* w = words.data();
  for (const auto& group : particle_exact_)
    for (const ExactSum& s : group) s.write_words(w), w += kWords;
  sum_over_ranks(words.data(), static_cast<int>(words.size()));
  w = words.data();
  for (auto& group : particle_exact_)
    for (ExactSum& s : group) s.read_words(w), w += kWords;
  particle_momentum_from_exact();
}

Vec3 LbmSolver::link_torque_si(int group) const {
  // Torque = force x length: the lattice torque carries one more dx than the force.
  const Vec3& t = group_torque_.at(group);
  const double to_si = config_.units.force_to_si(1.0) * config_.units.dx;
  return to_si * t;
}

void LbmSolver::set_equilibrium(index_t n, double rho, const Vec3& u) {
  // Guo's scheme: the stored populations carry momentum rho u - F/2. (set_population marks
  // the state changed.)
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

void LbmSolver::state_changed() {
  macro_step_ = -1;
  if (field_step_ == steps_) field_step_ = -1;  // computed for the state now changed
}

std::array<float*, 3> LbmSolver::velocity_output() {
  if (lattice_velocity_[0].size() != static_cast<std::size_t>(nodes_)) {
    for (auto& c : lattice_velocity_) c.resize(nodes_);
    for_each_chunk(nodes_, [&](index_t begin, index_t end) {
      for (auto& c : lattice_velocity_) std::fill(c.begin() + begin, c.begin() + end, 0.0f);
    });
  }
  return {lattice_velocity_[0].data(), lattice_velocity_[1].data(), lattice_velocity_[2].data()};
}

LbmSolver::VelocityView LbmSolver::velocity_field() {
  if (field_step_ < 0 || field_step_ < steps_ - 1) {
    // Not written by the last step: one pass over the current state.
    std::vector<double> rho;
    std::array<std::vector<double>, 3> u;
    compute_moments(rho, u);
    const std::array<float*, 3> out = velocity_output();
    for_each_cell(nodes_, [&](index_t n) {
      for (int a = 0; a < 3; ++a) out[a][n] = static_cast<float>(u[a][n]);
    });
    field_step_ = steps_;
  }
  VelocityView v;
  for (int a = 0; a < 3; ++a) v.u[a] = lattice_velocity_[a].data();
  v.state_step = field_step_;
  v.to_si = config_.units.dx / config_.units.dt;
  return v;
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
