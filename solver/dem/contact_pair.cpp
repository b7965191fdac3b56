// The metaball-metaball contact (contact_geometry.hpp): warm polish, global or control-point
// cold starts and the fallback chain, then Eq. 9.
#include <cmath>

#include "solver/dem/contact_solver_detail.hpp"

namespace rwmi::dem {

using detail::ControlPair;
using detail::finish_pair;

bool cores_may_touch(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                     double margin) {
  return detail::closest_control_pair(c0, c1).outer_gap <= rs0 + rs1 + margin;
}

PairContact metaball_pair_estimate(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                                   double scale, const ContactSolverOptions& o) {
  return detail::estimate_from_seed(c0, rs0, c1, rs1, scale, o,
                                    detail::closest_control_pair(c0, c1));
}

namespace {

// Cold start from up to options.seeds control-point pairs (stages 1-2, then the polish): the
// smallest polished gap wins; else the best stage 1-2 estimate (kApproximate) or kFailed.
PairContact control_point_cold_start(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                                     double scale, const ContactSolverOptions& o, bool have_warm,
                                     int& iterations) {
  PairContact best;
  bool have_best = false;
  PairContact best_estimate;
  for (const ControlPair& seed : detail::control_pairs(c0, c1, o.seeds, scale)) {
    PairContact estimate = detail::estimate_from_seed(c0, rs0, c1, rs1, scale, o, seed);
    iterations += estimate.iterations;
    if (estimate.status == ContactStatus::kFailed) continue;
    if (best_estimate.status == ContactStatus::kFailed ||
        estimate.core_gap < best_estimate.core_gap)
      best_estimate = estimate;
    if (!o.polish) continue;
    PairContact c = estimate;
    c.iterations = 0;
    const bool ok = detail::polish_safeguarded(c0, c1, scale, o, c);
    iterations += c.iterations;
    if (ok &&
        (c.core_gap <= estimate.core_gap + 1e-9 * scale ||
         (estimate.core_gap < 0.0 && std::abs(c.core_gap - estimate.core_gap) <= 0.25 * scale))) {
      if (!have_best || c.core_gap < best.core_gap) {
        best = c;
        have_best = true;
      }
    }
    // Two convex cores that are apart have a single closest-point pair: the first converged
    // one (from the closest seed) is the global one, the other seeds cannot improve on it.
    if (have_best && best.core_gap > 0.0 && c0.convex_core && c1.convex_core) break;
  }
  if (have_best) {
    finish_pair(best, rs0, rs1);
    best.status = have_warm ? ContactStatus::kFallback : ContactStatus::kConverged;
    best.iterations = iterations;
    return best;
  }
  best_estimate.iterations = iterations;
  return best_estimate;  // kApproximate (the paper's Eq. 8 estimate) or kFailed
}

// Polish from the previous step's solution. True (with `out` finished) when it converged to a
// pair not farther than a quarter core scale from the previous gap. Non-convex cores: the
// tracked pair may have become a local one (a deeper region came into reach); then the global
// search, and the smaller gap wins. `iterations` gets the polish's count either way.
bool warm_polish(const CoreView& c0, double rs0, const CoreView& c1, double rs1, double scale,
                 const PairGuess& warm, bool global, const ContactSolverOptions& o,
                 PairContact& out, int& iterations) {
  PairContact c;
  c.a = warm.a;
  c.b = warm.b;
  c.lambda = warm.lambda;
  c.mu = warm.mu;
  const double previous_gap = (warm.b - warm.a).norm();
  const bool ok =
      detail::polish(c0, c1, scale, o, c) && std::abs(c.core_gap) <= previous_gap + 0.25 * scale;
  iterations = c.iterations;
  if (!ok) return false;
  PairContact g;
  double bound = 0.0;
  if (global && warm.global_check && detail::closer_pair_possible(c0, c1, c, scale) &&
      detail::global_pair_search(c0, c1, scale, o, g, bound, iterations, &c) &&
      g.core_gap < c.core_gap - 1e-9 * scale)
    c = g;
  finish_pair(c, rs0, rs1);
  c.status = ContactStatus::kConverged;
  c.iterations = iterations;
  out = c;
  return true;
}

// Global cold start from the closest surface-sample pairs (non-convex cores have several local
// closest-point pairs; control-point seeds can miss the global one). Intersecting cores (or no
// converged seed): also the control-point seeds; the deepest wins.
PairContact global_cold_start(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                              double scale, const ContactSolverOptions& o, bool have_warm,
                              int& iterations) {
  const ContactStatus solved = have_warm ? ContactStatus::kFallback : ContactStatus::kConverged;
  PairContact g;
  double bound = 0.0;
  const bool found = detail::global_pair_search(c0, c1, scale, o, g, bound, iterations);
  if (found && g.core_gap >= 0.0) {
    finish_pair(g, rs0, rs1);
    g.status = solved;
    g.iterations = iterations;
    return g;
  }
  PairContact c = control_point_cold_start(c0, rs0, c1, rs1, scale, o, have_warm, iterations);
  if (found && (c.status == ContactStatus::kFailed || c.status == ContactStatus::kApproximate ||
                g.core_gap < c.core_gap)) {
    finish_pair(g, rs0, rs1);
    g.status = solved;
    c = g;
  }
  c.iterations = iterations;
  return c;
}

}  // namespace

PairContact metaball_pair_contact(const CoreView& c0, double rs0, const CoreView& c1, double rs1,
                                  double scale, const PairGuess* warm,
                                  const ContactSolverOptions& o) {
  int iterations = 0;
  const bool have_warm = warm && warm->valid;
  const bool global = o.polish && detail::use_global_search(c0, c1, o);
  if (have_warm && o.polish) {
    PairContact c;
    if (warm_polish(c0, rs0, c1, rs1, scale, *warm, global, o, c, iterations)) return c;
  }
  if (global) return global_cold_start(c0, rs0, c1, rs1, scale, o, have_warm, iterations);
  return control_point_cold_start(c0, rs0, c1, rs1, scale, o, have_warm, iterations);
}

}  // namespace rwmi::dem
