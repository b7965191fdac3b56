// FluidParticleCoupling: the update's order, the refill of uncovered nodes (Eqs. 26-27), the
// solid boundary nodes' reset and the forces (fluid_particle.hpp).
#include "solver/coupling/fluid_particle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/common/parallel.hpp"
#include "solver/common/timer.hpp"
#include "solver/lbm/collision.hpp"
#include "solver/lbm/d3q19.hpp"

namespace rwmi::coupling {
namespace {

// The R > 0 where the decreasing function sum(R) crosses c0, by bisection on [lo, hi]
// (sum(lo) >= c0 >= sum(hi)).
template <class Sum>
double crossing_radius(Sum&& sum, double c0, double lo, double hi) {
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (sum(mid) >= c0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Whether a loop over `bodies` bodies is worth a parallel region: several bodies, and at the
// last update more than a few thousand nodes or links in all (the first update: always).
bool worth_parallel(std::size_t bodies, std::uint64_t last_work) {
  return bodies > 1 && (last_work == 0 || last_work > 4096);
}

}  // namespace

void MappingStats::add(const MappingStats& o) {
  nodes_tested += o.nodes_tested;
  f_evaluations += o.f_evaluations;
  covered += o.covered;
  uncovered += o.uncovered;
  refill_bounce += o.refill_bounce;
  refill_equilibrium += o.refill_equilibrium;
  links += o.links;
  links_carried += o.links_carried;
  solid_nodes += o.solid_nodes;
  mass_covered += o.mass_covered;
  mass_refilled += o.mass_refilled;
  classify_s += o.classify_s;
  links_s += o.links_s;
  refill_s += o.refill_s;
  reset_s += o.reset_s;
  handoff_s += o.handoff_s;
}

void average_with_previous(std::vector<Vec3>& now, std::vector<Vec3>& previous) {
  if (previous.size() != now.size()) previous = now;
  for (std::size_t i = 0; i < now.size(); ++i) {
    const Vec3 raw = now[i];
    now[i] = 0.5 * (raw + previous[i]);
    previous[i] = raw;
  }
}

const char* bounce_back_name(BounceBack rule) {
  switch (rule) {
    case BounceBack::kLinear:
      return "linear";
    case BounceBack::kHalfway:
      return "halfway";
    default:
      return "ibb";
  }
}

lbm::LinkRule link_rule(BounceBack rule) {
  switch (rule) {
    case BounceBack::kLinear:
      return lbm::LinkRule::kInterpolated;
    case BounceBack::kHalfway:
      return lbm::LinkRule::kBounceBack;
    default:
      return lbm::LinkRule::kVelocityInterpolated;
  }
}

FluidParticleCoupling::FluidParticleCoupling(const std::vector<Metaball>& shapes,
                                             lbm::LbmSolver& fluid,
                                             const FluidParticleParams& params)
    : shapes_(shapes), fluid_(fluid), params_(params), cells_(fluid.config().cells) {
  for (int a = 0; a < 3; ++a) periodic_[a] = fluid.config().periodic(a);
  windowed_ = params.window.whole_cells[0] > 0;
  whole_cells_ = windowed_ ? params.window.whole_cells : cells_;
  whole_periodic_ = windowed_ ? params.window.whole_periodic : periodic_;
  dx_ = fluid.config().units.dx;
  to_lattice_velocity_ = fluid.config().units.dt / dx_;
  owner_.assign(static_cast<std::size_t>(fluid.node_count()), -1);
  compute_bounds();
}

// Rigorous radii about the bounding centre c: with r_i = |x_i - c|, the triangle inequality gives
// sum k_i / (|x - c| + r_i)^2 <= f(x) <= sum k_i / (|x - c| - r_i)^2, so f >= c0 within the
// root R_in of the left bound and f < c0 beyond the root R_out of the right one (Eq. 3).
void FluidParticleCoupling::compute_bounds() {
  const double c0 = params_.surface_value;
  for (const Metaball& shape : shapes_) {
    BodyBounds b;
    b.centre = shape.bounding_centre();
    std::vector<double> r, k;
    double k_sum = 0.0, r_max = 0.0;
    for (std::size_t i = 0; i < shape.size(); ++i) {
      r.push_back((shape.centre(i) - b.centre).norm());
      k.push_back(shape.weight(i));
      k_sum += k.back();
      r_max = std::max(r_max, r.back());
    }
    auto lower = [&](double R) {
      double s = 0.0;
      for (std::size_t i = 0; i < r.size(); ++i) s += k[i] / ((R + r[i]) * (R + r[i]));
      return s;
    };
    auto upper = [&](double R) {
      double s = 0.0;
      for (std::size_t i = 0; i < r.size(); ++i) s += k[i] / ((R - r[i]) * (R - r[i]));
      return s;
    };
    const double reach = std::sqrt(k_sum / c0);
    b.inner = lower(0.0) < c0 ? 0.0 : (1.0 - 1e-9) * crossing_radius(lower, c0, 0.0, reach);
    b.outer =
        (1.0 + 1e-9) * crossing_radius(upper, c0, r_max * (1.0 + 1e-12) + 1e-300, r_max + reach);
    bounds_.push_back(b);
  }
}

void FluidParticleCoupling::update(const BodyKinematics& now) {
  const bool first = last_.empty();
  if (first) {
    solid_of_.assign(now.size(), {});
    fluid_.particle_link_groups().assign(now.size(), {});
    spare_links_.assign(now.size(), {});
    link_evaluations_.assign(now.size(), 0);
    links_prepared_.assign(now.size(), 0);
  }
  previous_stats_ = stats_;
  stats_ = MappingStats{};
  covered_.clear();
  uncovered_.clear();
  previous_owner_.clear();
  Stopwatch clock;
  auto lap = [&clock](double& part) {
    part = clock.seconds();
    clock.restart();
  };
  classify_moving(now, first);
  std::stable_sort(previous_owner_.begin(), previous_owner_.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  lap(stats_.classify_s);
  rebuild_links(now, first);
  lap(stats_.links_s);
  // The links built in the classification loop count as links.
  stats_.classify_s = std::max(0.0, stats_.classify_s - early_links_s_);
  stats_.links_s += early_links_s_;
  refill_uncovered(now);
  lap(stats_.refill_s);
  reset_solid_boundary(now, first);
  lap(stats_.reset_s);
  hand_over_links();
  lap(stats_.handoff_s);
  count_owned();
  last_.assign(1, now);
}

// The counts of the nodes and links this lattice owns (a window's halo belongs to its owner).
void FluidParticleCoupling::count_owned() {
  if (!windowed_) {
    stats_.covered = covered_.size();
    stats_.uncovered = uncovered_.size();
    for (std::size_t b = 0; b < solid_of_.size(); ++b) {
      stats_.links += links()[b].links.size();
      stats_.solid_nodes += solid_of_[b].size();
    }
    return;
  }
  auto owned_node = [this](const Transition& t) { return owned(t.node); };
  stats_.covered =
      static_cast<std::uint64_t>(std::count_if(covered_.begin(), covered_.end(), owned_node));
  stats_.uncovered =
      static_cast<std::uint64_t>(std::count_if(uncovered_.begin(), uncovered_.end(), owned_node));
  for (std::size_t b = 0; b < solid_of_.size(); ++b) {
    for (const lbm::BoundaryLink& l : links()[b].links) stats_.links += l.counted ? 1 : 0;
    for (const index_t n : solid_of_[b]) stats_.solid_nodes += owned(n) ? 1 : 0;
  }
}

// Step 1: the boxes of the bodies that move (all of them the first time) are classified in
// parallel, and applied to the owner field as if in body order: at once for the bodies whose
// tested nodes no other moving body tests, afterwards and serially in body order for the rest
// (bodies close together), and the changes are gathered in body order.
void FluidParticleCoupling::classify_moving(const BodyKinematics& now, bool first) {
  std::vector<std::size_t> moving;
  for (std::size_t b = 0; b < now.size(); ++b)
    if (first || now.moves[b]) moving.push_back(b);
  std::vector<std::vector<NodeTest>>& tests = tests_;  // kept: no allocation per update
  if (tests.size() < moving.size()) tests.resize(moving.size());
  if (logs_.size() < moving.size()) logs_.resize(moving.size());
  std::vector<std::uint64_t> evaluations(moving.size(), 0);
  const bool parallel = worth_parallel(moving.size(), previous_stats_.nodes_tested);
  const auto count = static_cast<index_t>(moving.size());
  const std::vector<char> apart = tested_apart(moving, now);
  // An isolated body's links are built right after its classification, while its part of the
  // owner field is in this thread's cache: no other body changes a node near it.
  const std::vector<char> alone = params_.incremental_links ? isolated(moving, apart, now)
                                                            : std::vector<char>(moving.size(), 0);
  built_early_.assign(now.size(), 0);
  links_carried_.assign(now.size(), 0);
  std::vector<double> link_seconds(moving.size(), 0.0);
  for_each_index_if(parallel, count, [&](index_t m) {
    evaluations[m] = classify_box(moving[m], now, tests[m]);
    if (apart[m]) apply_classification(moving[m], tests[m], logs_[m]);
    if (alone[m]) {
      const Stopwatch clock;
      build_links(moving[m], now, LinkReuse::kOwnChanges, &logs_[m]);
      built_early_[moving[m]] = 1;
      link_seconds[m] = clock.seconds();
    }
  });
  // Their share of the loop's wall time: their thread time over the threads that ran it.
  early_links_s_ = 0.0;
  for (const double t : link_seconds) early_links_s_ += t;
  early_links_s_ /= parallel ? std::max(1, thread_count()) : 1;
  for (std::size_t m = 0; m < moving.size(); ++m)
    if (!apart[m]) apply_classification(moving[m], tests[m], logs_[m]);
  for (std::size_t m = 0; m < moving.size(); ++m) {
    const ClassificationLog& log = logs_[m];
    previous_owner_.insert(previous_owner_.end(), log.previous_owner.begin(),
                           log.previous_owner.end());
    covered_.insert(covered_.end(), log.covered.begin(), log.covered.end());
    uncovered_.insert(uncovered_.end(), log.uncovered.begin(), log.uncovered.end());
    stats_.nodes_tested += tests[m].size();
    stats_.f_evaluations += evaluations[m];
  }
  claim_orphans(now);
}

// Step 2: new links for the bodies that moved, and for a resting body whose neighbourhood
// changed (another body uncovered or covered nodes next to it).
void FluidParticleCoupling::rebuild_links(const BodyKinematics& now, bool first) {
  std::vector<std::size_t> todo;
  for (std::size_t b = 0; b < now.size(); ++b)
    if (!built_early_[b] && (first || now.moves[b] || near_a_change(b, now))) todo.push_back(b);
  const bool incremental = params_.incremental_links && !first;
  if (incremental && !todo.empty()) mark_near_changes(1);
  for_each_index_if(worth_parallel(todo.size(), previous_stats_.links),
                    static_cast<index_t>(todo.size()), [&](index_t m) {
                      build_links(todo[m], now,
                                  incremental ? LinkReuse::kMarked : LinkReuse::kNone);
                    });
  if (incremental && !todo.empty()) mark_near_changes(0);
  for (std::size_t b = 0; b < now.size(); ++b) {
    stats_.f_evaluations += link_evaluations_[b];
    stats_.links_carried += links_carried_[b];
  }
}

// Every current link was checked while it was built (build_links; a resting body keeps the
// links and the flag of its last build), unless one was refused: then the checked commit,
// which names the bad link.
void FluidParticleCoupling::hand_over_links() {
  const bool all_prepared =
      std::all_of(links_prepared_.begin(), links_prepared_.end(), [](char p) { return p != 0; });
  if (all_prepared) {
    fluid_.commit_prepared_link_groups();
  } else {
    fluid_.commit_link_groups();  // prepares every link, or throws naming the bad one
    std::fill(links_prepared_.begin(), links_prepared_.end(), 1);
  }
}

bool FluidParticleCoupling::near_a_change(std::size_t b, const BodyKinematics& now) const {
  const Vec3 centre = bounding_centre(b, now);
  const double reach = bounds_[now.shape[b]].outer + 2.0 * dx_;
  auto near = [&](const Transition& t) {
    return (nearest_image(node_position(t.node), centre) - centre).norm() < reach;
  };
  return std::any_of(covered_.begin(), covered_.end(), near) ||
         std::any_of(uncovered_.begin(), uncovered_.end(), near);
}

// Whether node n was fluid during the last lattice step (before this update's changes).
bool FluidParticleCoupling::was_fluid(index_t n) const {
  const auto it = std::lower_bound(previous_owner_.begin(), previous_owner_.end(), n,
                                   [](const auto& p, index_t v) { return p.first < v; });
  if (it != previous_owner_.end() && it->first == n) return it->second == -1;
  return owner_[n] == -1;
}

// Step 3, Eqs. 26-27: population i of an uncovered node x_new is kept where it streamed in from
// a node that was fluid; else it is the opposite population bounced back off the body,
// G_i = G_i' + 6 w_i rho e_i.u_new (Eq. 26), where that one came from the fluid; else the
// equilibrium at u_new and the mean density of the fluid neighbours (Eq. 27). All values are
// computed before any is written.
void FluidParticleCoupling::refill_uncovered(const BodyKinematics& now) {
  std::vector<std::array<double, lbm::kQ>> filled(uncovered_.size());
  for (std::size_t u = 0; u < uncovered_.size(); ++u) {
    const index_t n = uncovered_[u].node;
    const std::size_t b = static_cast<std::size_t>(uncovered_[u].body);
    const bool mine = owned(n);  // counted (a halo node is refilled for the next step only)
    double rho_sum = 0.0;
    int count = 0;
    for (int i = 1; i < lbm::kQ; ++i) {
      const index_t m = step_node(n, i, 1);
      if (m < 0 || owner_[m] != -1 || !was_fluid(m)) continue;
      double rho = 1.0;
      Vec3 vel;
      fluid_.moments(m, rho, vel);
      rho_sum += rho;
      ++count;
    }
    const double rho = count > 0 ? rho_sum / count : 1.0;
    const Vec3 x = nearest_image(node_position(n), now.centre[b]);
    const Vec3 v = to_lattice_velocity_ * now.point_velocity(b, x);
    auto streamed_from_fluid = [&](int i) {
      const index_t source = step_node(n, i, -1);
      return i != 0 && (source < 0 || was_fluid(source));
    };
    for (int i = 0; i < lbm::kQ; ++i) {
      const int o = lbm::kOpp[i];
      const double ev = lbm::kE[i][0] * v.x() + lbm::kE[i][1] * v.y() + lbm::kE[i][2] * v.z();
      if (streamed_from_fluid(i)) {
        filled[u][i] = fluid_.population(i, n);
      } else if (streamed_from_fluid(o)) {
        filled[u][i] = fluid_.population(o, n) + 6.0 * lbm::kW[i] * rho * ev;
        stats_.refill_bounce += mine ? 1 : 0;
      } else {
        filled[u][i] = lbm::kW[i] + lbm::equilibrium_shifted<double>(i, rho, v.x(), v.y(), v.z());
        stats_.refill_equilibrium += mine ? 1 : 0;
      }
    }
  }
  for (std::size_t u = 0; u < uncovered_.size(); ++u) {
    const bool mine = owned(uncovered_[u].node);
    for (int i = 0; i < lbm::kQ; ++i) {
      fluid_.set_population(i, uncovered_[u].node, filled[u][i]);
      if (mine) stats_.mass_refilled += filled[u][i];
    }
  }
}

// Step 4: the newly covered nodes (all solid nodes the first time) take the equilibrium of their
// body's rigid motion; the fluid mass the covered nodes held leaves the fluid. (Afterwards the
// lattice keeps them there: along each link it replaces what the fluid streams into the body
// by the equilibrium at the wall velocity, lbm_solver.hpp.)
void FluidParticleCoupling::reset_solid_boundary(const BodyKinematics& now, bool all) {
  std::vector<index_t> nodes;
  if (all)
    for (std::size_t b = 0; b < now.size(); ++b)
      nodes.insert(nodes.end(), solid_of_[b].begin(), solid_of_[b].end());
  for (const Transition& t : covered_) {
    double rho = 1.0;
    Vec3 vel;
    fluid_.moments(t.node, rho, vel);
    if (owned(t.node)) stats_.mass_covered += rho;
    if (owner_[t.node] != -1) nodes.push_back(t.node);
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  std::vector<Vec3> u(nodes.size());
  for_each_index_if(nodes.size() > 4096, static_cast<index_t>(nodes.size()), [&](index_t k) {
    const std::size_t b = static_cast<std::size_t>(owner_[nodes[k]]);
    const Vec3 x = nearest_image(node_position(nodes[k]), now.centre[b]);
    u[k] = to_lattice_velocity_ * now.point_velocity(b, x);
  });
  fluid_.set_equilibria(nodes, u);
}

void FluidParticleCoupling::forces(std::vector<Vec3>& force, std::vector<Vec3>& torque) const {
  const std::size_t n = links().size();
  force.assign(n, Vec3::Zero());
  torque.assign(n, Vec3::Zero());
  if (fluid_.link_momentum().size() != n) return;  // before the first update
  for (std::size_t b = 0; b < n; ++b) {
    force[b] = fluid_.link_force_si(static_cast<int>(b));
    torque[b] = fluid_.link_torque_si(static_cast<int>(b));
  }
}

std::uint64_t FluidParticleCoupling::mismatches(const BodyKinematics& now) const {
  return parallel_sum<std::uint64_t>(fluid_.node_count(), [&](index_t n) -> std::uint64_t {
    const Vec3 x = node_position(n);
    bool inside = false;
    for (std::size_t b = 0; b < now.size() && !inside; ++b) {
      // f itself, not the radii that classify most nodes: this also checks those bounds.
      const Vec3 centre = bounding_centre(b, now);
      const Vec3 xb = now.pose[b].to_body(nearest_image(x, centre));
      inside = shapes_[now.shape[b]].value(xb) >= params_.surface_value;
    }
    return inside != (owner_[n] != -1) ? 1 : 0;
  });
}

double FluidParticleCoupling::fluid_mass() const {
  return fluid_mass_parts().value();
}

lbm::FluidMass FluidParticleCoupling::fluid_mass_parts() const {
  if (!windowed_) return fluid_.mass_where_unowned(owner_);
  // The halo marked as not this lattice's fluid (any id >= 0 is skipped): its owner counts it.
  std::vector<std::int32_t> counted = owner_;
  for (index_t n = 0; n < static_cast<index_t>(counted.size()); ++n)
    if (!owned(n)) counted[n] = std::numeric_limits<std::int32_t>::max();
  return fluid_.mass_where_unowned(counted);
}

}  // namespace rwmi::coupling
