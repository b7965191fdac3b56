#include "solver/coupling/solute_particle.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "solver/common/error.hpp"
#include "solver/common/parallel.hpp"
#include "solver/common/rng.hpp"
#include "solver/coupling/solute_step_bodies.hpp"
#include "solver/rwm/random_walk.hpp"

namespace rwmi::coupling {

void SoluteBodyStats::add(const SoluteBodyStats& o) {
  inside_inside += o.inside_inside;
  inside_outside += o.inside_outside;
  outside_inside += o.outside_inside;
  returned_to_start += o.returned_to_start;
  removed_at_start += o.removed_at_start;
  refill_fallbacks += o.refill_fallbacks;
  left += o.left;
  bisection_iterations += o.bisection_iterations;
  bisection_max = std::max(bisection_max, o.bisection_max);
}

double SoluteBodyStats::mean_bisections() const {
  return outside_inside ? static_cast<double>(bisection_iterations) / outside_inside : 0.0;
}
namespace {

// Distance from point c to the segment a -> b.
double segment_distance(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((c - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + t * d - c).norm();
}

// f > 1 at body-frame point x, after the bounding-sphere reject.
bool inside_shape(const Metaball& m, const Vec3& x) {
  if ((x - m.bounding_centre()).squaredNorm() > m.bounding_radius() * m.bounding_radius())
    return false;
  return m.value(x) > 1.0;
}

// The surface point reached from body-frame point x (inside) by pushing out along grad f
// (project_to_surface). Should that not converge (a start very near a control point), the
// crossing on the ray from the bounding centre through x to the bounding sphere (outside for
// certain) instead.
SurfaceProjection surface_point(const Metaball& m, const Vec3& x) {
  SurfaceProjection s = m.project_to_surface(x, 1e-10, 200);
  if (s.converged && s.gradient.squaredNorm() > 0.0) return s;
  const Vec3 c = m.bounding_centre();
  const Vec3 dir = (x - c).squaredNorm() > 0.0 ? (x - c).normalized() : Vec3::UnitX();
  const SurfaceCrossing cross = m.crossing_bisection(c + 1.01 * m.bounding_radius() * dir, x, 1e-9);
  s.point = cross.point;
  const ValueGradient vg = m.value_gradient(s.point);
  s.value = vg.value;
  s.gradient = vg.gradient;
  s.converged = cross.found;
  return s;
}
// Periodic images as StepBodies::unwrap_to makes them, one axis branch-free (half = +inf on a
// non-periodic axis: no change).
inline double unwrap_axis(double p, double f, double length, double half) {
  f = f - p > half ? f - length : f;
  return p - f > half ? f + length : f;
}

// Lower cell index of a coordinate l already known to lie in [0, dims): NaN-safe clamp.
inline int clamped_to_last(double l, double last) {
  const double c = l > 0.0 ? l : 0.0;
  return static_cast<int>(c < last ? c : last);
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Per-particle work.

struct SoluteBodyInteraction::ParticleScratch {
  SoluteBodyStats stats;
  std::vector<std::uint32_t> candidates, inside;
  std::uint64_t left[6] = {0, 0, 0, 0, 0, 0};
  std::int64_t failed = -1;      // first particle index whose bisection failed
  std::int64_t non_finite = -1;  // first particle index the treatment left at a non-finite point
};

SoluteBodyInteraction::SoluteBodyInteraction(const std::vector<Metaball>& shapes,
                                             const SoluteDomain& domain,
                                             const SoluteBodyParams& params)
    : shapes_(shapes), domain_(domain), params_(params) {}

// First body (ascending index) among `candidates` containing world point x at the after poses;
// -1 if none.
int SoluteBodyInteraction::first_containing(const StepBodies& bodies, const Vec3& x,
                                            BodySpan candidates) const {
  for (const std::uint32_t b : candidates)
    if (inside_shape(bodies.shape(b), bodies.after(b).body(x))) return static_cast<int>(b);
  return -1;
}

int SoluteBodyInteraction::containing_body(const StepBodies& bodies, const Vec3& x,
                                           std::vector<std::uint32_t>& scratch) const {
  return first_containing(bodies, x, bodies.candidates(x, x, scratch));
}

// Type IV: Algorithm 1 in body b's frame (x_p mapped with the pose at t, x_f with the pose at
// t + dt), Algorithm 2 with the unit normal (Eqs. 18-22). Returns false if the bisection failed.
bool SoluteBodyInteraction::reflect(const StepBodies& bodies, std::size_t b, const Vec3& pb,
                                    const Vec3& fb, Vec3& end, SoluteBodyStats& st) const {
  const Metaball& m = bodies.shape(b);
  const SurfaceCrossing c =
      m.crossing_bisection(pb, fb, params_.surface_tolerance, params_.max_bisections);
  st.bisection_iterations += static_cast<std::uint64_t>(c.iterations);
  st.bisection_max = std::max(st.bisection_max, c.iterations);
  if (!c.found) return false;
  const Vec3 n = m.gradient(c.point).normalized();  // Eq. 21, normalised
  const Vec3 ti = fb - c.point;                     // Eq. 20
  const Vec3 tr = ti - 2.0 * ti.dot(n) * n;         // Eq. 22
  end = bodies.after(b).world(c.point + tr);
  return true;
}

// Type II: push x_f out along grad f to the surface of body b, then a uniform random point of the
// ball of radius sqrt(2 D dt) around the surface point, on its outer side (an offset pointing
// into the body is mirrored about the tangent plane), outside every body. Up to refill_attempts
// draws (counter kRefillStream | step << 4 | attempt); if all fail (D = 0, or a point surrounded
// by other bodies), the surface point pushed out by epsilon = 1e-6 bounding radii along the
// outward normal.
Vec3 SoluteBodyInteraction::refill(const StepBodies& bodies, std::size_t b, const Vec3& fb,
                                   std::uint64_t id, std::uint64_t step, ParticleScratch& work,
                                   SoluteBodyStats& st) const {
  const Metaball& m = bodies.shape(b);
  const SurfaceProjection s = surface_point(m, fb);
  const Vec3 outward = bodies.after(b).to_world * (-s.gradient.normalized());
  const Vec3 surface = bodies.after(b).world(s.point);
  const double radius = std::sqrt(2.0 * params_.diffusion * params_.dt);
  constexpr double kTwoPi = 6.283185307179586;
  if (radius > 0.0) {
    for (int attempt = 0; attempt < params_.refill_attempts; ++attempt) {
      const auto w = philox_words(
          params_.seed, id, kRefillStream | (step << 4) | static_cast<std::uint64_t>(attempt));
      const double r = radius * std::cbrt(unit_open_closed(w[0]));
      const double cos_theta = 2.0 * unit_closed_open(w[1]) - 1.0;
      const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
      const double phi = kTwoPi * unit_closed_open(w[2]);
      Vec3 offset(r * sin_theta * std::cos(phi), r * sin_theta * std::sin(phi), r * cos_theta);
      const double normal_part = offset.dot(outward);
      if (normal_part < 0.0) offset -= 2.0 * normal_part * outward;
      const Vec3 q = surface + offset;
      if (containing_body(bodies, q, work.inside) < 0) return q;
    }
  }
  ++st.refill_fallbacks;
  return surface + 1e-6 * m.bounding_radius() * outward;
}

// Cases I-IV for particle i; returns true when the particle moved (so the faces apply again).
bool SoluteBodyInteraction::classify_and_treat(SoluteParticles& p, std::size_t i,
                                               const StepBodies& bodies, std::uint64_t step,
                                               ParticleScratch& work) const {
  const Vec3 xp(p.x_prev[i], p.y_prev[i], p.z_prev[i]);
  const Vec3 xf_stored = p.position(i);
  // The smallest-distance periodic image of x_f relative to x_p (the walk wraps x_f into the
  // box; the segment must be the step actually taken).
  Vec3 xf = xf_stored;
  StepBodies::unwrap_to(xf, xp, domain_);
  const BodySpan candidates = bodies.candidates(xp.cwiseMin(xf), xp.cwiseMax(xf), work.candidates);
  int hit = -1;
  bool hit_start_inside = false, any_start_inside = false;
  Vec3 hit_pb, hit_fb;
  for (const std::uint32_t b : candidates) {
    // Both ends outside the covering sphere: neither inside at t or t + dt (nothing to count).
    if (bodies.far_from(b, xp) && bodies.far_from(b, xf)) continue;
    const Metaball& m = bodies.shape(b);
    const Vec3 pb = bodies.before(b).body(xp), fb = bodies.after(b).body(xf);
    if (segment_distance(pb, fb, m.bounding_centre()) > m.bounding_radius()) continue;
    // Inside at the present step: x_p in the body at t, or swept over by the body (x_p in the
    // body at t + dt); the latter makes a moving body's swept particles type II or III.
    const bool start_inside =
        m.value(pb) > 1.0 || (bodies.moved(b) && inside_shape(m, bodies.after(b).body(xp)));
    any_start_inside |= start_inside;
    if (hit < 0 && m.value(fb) > 1.0) {
      hit = static_cast<int>(b);
      hit_start_inside = start_inside;
      hit_pb = pb;
      hit_fb = fb;
    }
  }
  SoluteBodyStats& st = work.stats;
  if (hit < 0) {
    if (any_start_inside) ++st.inside_outside;  // type III (type I otherwise): free
    return false;
  }
  Vec3 end;
  if (hit_start_inside) {  // type II
    ++st.inside_inside;
    end = refill(bodies, hit, hit_fb, p.id[i], step, work, st);
  } else {  // type IV
    ++st.outside_inside;
    if (!reflect(bodies, hit, hit_pb, hit_fb, end, st)) {
      if (work.failed < 0) work.failed = static_cast<std::int64_t>(i);
      return false;
    }
    if (containing_body(bodies, end, work.inside) >= 0) {
      ++st.returned_to_start;
      end = xp;
      // A moving body may have swept over x_p meanwhile: push out of it like type II.
      const int sweeper = containing_body(bodies, end, work.inside);
      if (sweeper >= 0)
        end = refill(bodies, sweeper, bodies.after(sweeper).body(end), p.id[i], step, work, st);
    }
  }
  // The domain faces, applied to the end here (apply_faces then finds it inside the box): a
  // reflecting face may mirror a reflected end into a body near the wall (issue 15, found by
  // `rwmi study stress`); then, as Algorithm 2 does for an end inside a body, return to x_p.
  Vec3 at_faces = end;
  bool leaves = false;
  for (int axis = 0; axis < 3; ++axis)
    leaves = leaves || apply_axis_boundary(at_faces[axis], axis, domain_) >= 0;
  if (!leaves && at_faces != end) {
    end = at_faces;
    if (containing_body(bodies, end, work.inside) >= 0) {
      ++st.returned_to_start;
      end = xp;
    }
  }
  settle_outside(bodies, end, work);
  if (!end.allFinite()) {  // reported at this step, not by the next step's walk
    if (work.non_finite < 0) work.non_finite = static_cast<std::int64_t>(i);
    return false;
  }
  p.x[i] = end.x();
  p.y[i] = end.y();
  p.z[i] = end.z();
  return true;
}

// Guard: a refilled or returned point that still lies in some body (narrow gaps, a fallback
// pushed into a neighbour) is pushed out of that body to its surface + epsilon, a bounded
// number of times.
void SoluteBodyInteraction::settle_outside(const StepBodies& bodies, Vec3& end,
                                           ParticleScratch& work) const {
  for (int round = 0; round < 8; ++round) {
    const int b = containing_body(bodies, end, work.inside);
    if (b < 0) return;
    const Metaball& m = bodies.shape(b);
    const SurfaceProjection s = surface_point(m, bodies.after(b).body(end));
    const Vec3 outward = -s.gradient.normalized();
    end = bodies.after(b).world(s.point + 1e-6 * m.bounding_radius() * outward);
    ++work.stats.refill_fallbacks;
  }
}

// Domain faces for a moved particle (rwm's apply_axis_boundary); an open face removes it.
void SoluteBodyInteraction::apply_faces(SoluteParticles& p, std::size_t i,
                                        ParticleScratch& work) const {
  double* coord[3] = {&p.x[i], &p.y[i], &p.z[i]};
  for (int axis = 0; axis < 3; ++axis) {
    const int face = apply_axis_boundary(*coord[axis], axis, domain_);
    if (face >= 0) {
      p.mark_for_removal(i);
      ++work.left[face];
      ++work.stats.left;
      return;
    }
  }
}

namespace {

// Occupancy of point (x, y, z) in the fine grid: 0 outside the grid or in an empty cell.
std::int32_t near_occupied(const NearGrid& g, double x, double y, double z) {
  const double lx = (x - g.origin[0]) * g.inv_cell, ly = (y - g.origin[1]) * g.inv_cell,
               lz = (z - g.origin[2]) * g.inv_cell;
  const std::int32_t in_grid = (lx >= 0.0) & (lx < g.dims[0]) & (ly >= 0.0) & (ly < g.dims[1]) &
                               (lz >= 0.0) & (lz < g.dims[2]);
  const std::int32_t cell = clamped_to_last(lx, g.last_cell[0]) +
                            g.dims[0] * (clamped_to_last(ly, g.last_cell[1]) +
                                         g.dims[1] * clamped_to_last(lz, g.last_cell[2]));
  return in_grid & static_cast<std::int32_t>(g.occupied[cell >> 5] >> (cell & 31));
}

}  // namespace

// First pass over particles [from, from + count): the offsets (ascending) of those with x_p or
// x_f (its periodic image nearest x_p) in an occupied cell of the fine grid. The others
// lie outside every body's bounding sphere at t and t + dt: type I, which classify_and_treat
// would leave alone without counting anything. Branch-free, so that it vectorises.
std::size_t SoluteBodyInteraction::collect_near(const SoluteParticles& p, std::size_t from,
                                                std::size_t count, const StepBodies& bodies,
                                                std::uint32_t* near) const {
  const NearGrid g = bodies.near_grid();
  double length[3], half[3];
  for (int a = 0; a < 3; ++a) {
    length[a] = domain_.hi[a] - domain_.lo[a];
    half[a] = domain_.periodic(a) ? 0.5 * length[a] : std::numeric_limits<double>::infinity();
  }
  const double *px = p.x_prev.data() + from, *py = p.y_prev.data() + from,
               *pz = p.z_prev.data() + from;
  const double *fx = p.x.data() + from, *fy = p.y.data() + from, *fz = p.z.data() + from;
  std::int32_t flag[kBlock];
  for (std::size_t j = 0; j < count; ++j) {
    const double ux = unwrap_axis(px[j], fx[j], length[0], half[0]);
    const double uy = unwrap_axis(py[j], fy[j], length[1], half[1]);
    const double uz = unwrap_axis(pz[j], fz[j], length[2], half[2]);
    flag[j] = near_occupied(g, px[j], py[j], pz[j]) | near_occupied(g, ux, uy, uz);
  }
  std::size_t n_near = 0;
  for (std::size_t j = 0; j < count; ++j) {
    near[n_near] = static_cast<std::uint32_t>(j);
    n_near += static_cast<std::size_t>(flag[j]);
  }
  return n_near;
}

SoluteBodyStats SoluteBodyInteraction::apply(SoluteParticles& particles, const BodyPoses& before,
                                             const BodyPoses& after, std::uint64_t step,
                                             SoluteLedger& ledger) const {
  SoluteBodyStats total;
  if (after.size() == 0 || particles.empty()) return total;
  if (!particles.tracks_previous() || particles.x_prev.size() != particles.size())
    throw std::logic_error("SoluteBodyInteraction::apply needs particles.track_previous(true)");
  const StepBodies bodies(shapes_, before, after, domain_);
  std::mutex merge;
  std::int64_t failed = -1, non_finite = -1;
  std::uint64_t left[6] = {0, 0, 0, 0, 0, 0};
  for_each_chunk(static_cast<index_t>(particles.size()), [&](index_t begin, index_t end) {
    ParticleScratch work;
    std::uint32_t near[kBlock];
    for (index_t first = begin; first < end; first += kBlock) {
      const auto from = static_cast<std::size_t>(first);
      const std::size_t count = std::min<std::size_t>(kBlock, static_cast<std::size_t>(end) - from);
      const std::size_t n_near = collect_near(particles, from, count, bodies, near);
      for (std::size_t j = 0; j < n_near; ++j) {
        const std::size_t k = from + near[j];
        if (classify_and_treat(particles, k, bodies, step, work)) apply_faces(particles, k, work);
      }
    }
    // Integer sums and maxima: the merge order does not change the result.
    const std::lock_guard<std::mutex> lock(merge);
    total.add(work.stats);
    for (int f = 0; f < 6; ++f) left[f] += work.left[f];
    if (work.failed >= 0 && (failed < 0 || work.failed < failed)) failed = work.failed;
    if (work.non_finite >= 0 && (non_finite < 0 || work.non_finite < non_finite))
      non_finite = work.non_finite;
  });
  if (non_finite >= 0)
    throw NumericalError(static_cast<long>(step),
                         "solute particle id " + std::to_string(particles.id[non_finite]),
                         "non-finite position after the solute-body interaction (a body's pose or "
                         "the flow is not finite)",
                         "lower numerics.dt, or check the particles' and the fluid's state");
  if (failed >= 0)
    throw NumericalError(static_cast<long>(step),
                         "solute particle id " + std::to_string(particles.id[failed]),
                         "Algorithm 1 (bisection) did not reach |f - 1| < " +
                             format_number(params_.surface_tolerance) + " within " +
                             std::to_string(params_.max_bisections) + " iterations",
                         "lower numerics.dt, or check the particle shapes");
  if (total.left > 0) {
    particles.remove_marked();
    for (int f = 0; f < 6; ++f) ledger.record_left(f, left[f]);
  }
  return total;
}

std::uint64_t SoluteBodyInteraction::remove_inside(SoluteParticles& particles, const BodyPoses& now,
                                                   SoluteLedger& ledger) const {
  if (now.size() == 0 || particles.empty()) return 0;
  const StepBodies bodies(shapes_, now, now, domain_);
  const auto n = static_cast<index_t>(particles.size());
  std::vector<std::uint8_t> inside(particles.size(), 0);
  for_each_chunk(n, [&](index_t begin, index_t end) {
    std::vector<std::uint32_t> scratch;
    for (index_t i = begin; i < end; ++i)
      inside[i] = containing_body(bodies, particles.position(i), scratch) >= 0;
  });
  std::vector<bool> keep(particles.size());
  for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = !inside[i];
  const std::uint64_t removed = particles.remove_if_not(keep);
  ledger.record_removed(removed);
  return removed;
}

bool SoluteBodyInteraction::inside_any(const Vec3& x, const BodyPoses& poses) const {
  for (std::size_t b = 0; b < poses.size(); ++b) {
    const Metaball& m = shapes_.at(static_cast<std::size_t>(poses.shape[b]));
    for (const Vec3& shift : StepBodies::periodic_shifts(m, poses.pose[b], poses.pose[b], domain_))
      if (m.value(poses.pose[b].to_body(x - shift)) > 1.0) return true;
  }
  return false;
}

}  // namespace rwmi::coupling
