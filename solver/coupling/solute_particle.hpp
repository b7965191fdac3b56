#pragma once
// Solute-body interaction (paper §2.4.2, Fig. 2, Algorithms 1-2, Eqs. 17-22), applied in the
// solute stage right after the random-walk move. A solute particle moves from x_p (bodies at
// time t) to x_f (bodies at t + dt); with f > 1 meaning inside a body it is
//   I   outside -> outside: free;
//   II  inside  -> inside:  pushed out along grad f to the surface and placed at a random point
//                           within sqrt(2 D dt) of that surface point, outside every body
//                           (Dirichlet "refill"; counter RNG keyed by seed, id, step, stream);
//   III inside  -> outside: free;
//   IV  outside -> inside:  no flux: Algorithm 1 (bisection on the segment until |f - 1| < tol)
//                           finds the crossing, Algorithm 2 reflects the inside part about the
//                           unit normal n = grad f / |grad f|; if the reflected end is inside any
//                           body the particle returns to x_p.
// A moving body is tested in its own frame: x_p is mapped with the body's pose at t, x_f with
// its pose at t + dt, and the segment between the two body-frame points is classified against
// the shape (so a particle swept by a moving surface is classified consistently).
// At the first step, solute particles inside a body are removed and counted in the ledger.
// Candidates come from a uniform cell list of the bodies' bounding spheres (covering both poses),
// rebuilt every call; a particle only tests the bodies of the cells its segment touches.
// Random numbers of the refill: philox_words(seed, id, kRefillStream | step << 4 | attempt), a
// stream disjoint from the walk's normals (counter = step) and the sources (bit 63).
#include <cstdint>
#include <vector>

#include "solver/common/pose.hpp"
#include "solver/rwm/solute_domain.hpp"
#include "solver/rwm/solute_ledger.hpp"
#include "solver/rwm/solute_particles.hpp"
#include "solver/shape/metaball.hpp"

namespace rwmi::coupling {

// The bodies as the solute sees them at one instant.
struct BodyPoses {
  std::vector<Pose> pose;  // shape-file frame -> world, one per body
  std::vector<int> shape;  // index into the shape list, one per body
  std::size_t size() const { return pose.size(); }
};

struct SoluteBodyParams {
  double diffusion = 0.0;           // D [m^2/s]
  double dt = 0.0;                  // [s]
  std::uint64_t seed = 0;           // solute.seed
  double surface_tolerance = 1e-3;  // Algorithm 1: |f - 1| < tol
  int max_bisections = 200;         // Algorithm 1: at most this many midpoints
  int refill_attempts = 8;          // type II: random points tried before the fallback
};

// Counter bit that marks the refill draws (the walk uses counter = step, sources bit 63).
inline constexpr std::uint64_t kRefillStream = std::uint64_t{1} << 62;

// Counts of one step (or summed over a run).
struct SoluteBodyStats {
  std::uint64_t inside_inside = 0;         // type II, refilled
  std::uint64_t inside_outside = 0;        // type III
  std::uint64_t outside_inside = 0;        // type IV, reflected
  std::uint64_t returned_to_start = 0;     // type IV whose reflected end was inside a body
  std::uint64_t removed_at_start = 0;      // inside a body at the first step
  std::uint64_t refill_fallbacks = 0;      // type II placed on the surface (+ epsilon)
  std::uint64_t left = 0;                  // left through an open face after a reflection
  std::uint64_t bisection_iterations = 0;  // summed over type IV
  int bisection_max = 0;
  void add(const SoluteBodyStats& other);
  double mean_bisections() const;
};

class SoluteBodyInteraction {
 public:
  // `shapes` (shape-file frame, SI) must outlive this object; `domain` gives the faces that a
  // reflected or refilled particle must also respect.
  SoluteBodyInteraction(const std::vector<Metaball>& shapes, const SoluteDomain& domain,
                        const SoluteBodyParams& params);

  // Before the first step: removes every solute particle inside a body at `now`
  // (ledger.removed and ledger.present updated). Returns the number removed.
  std::uint64_t remove_inside(SoluteParticles& particles, const BodyPoses& now,
                              SoluteLedger& ledger) const;

  // After random_walk_step of step `step` (particles.tracks_previous(): x_prev holds x_p):
  // applies cases I-IV between `before` (poses at t) and `after` (poses at t + dt), then the
  // domain faces again for moved particles (an open face: the particle leaves, ledger.left and
  // ledger.present updated). Throws NumericalError naming the particle and step when
  // Algorithm 1 does not converge. Bit-identical for any thread count.
  SoluteBodyStats apply(SoluteParticles& particles, const BodyPoses& before, const BodyPoses& after,
                        std::uint64_t step, SoluteLedger& ledger) const;

  // Whether world point x is inside any body (f > 1) at `poses`.
  bool inside_any(const Vec3& x, const BodyPoses& poses) const;

 private:
  struct BodySpan {  // body indices, ascending
    const std::uint32_t* first = nullptr;
    const std::uint32_t* last = nullptr;
    const std::uint32_t* begin() const { return first; }
    const std::uint32_t* end() const { return last; }
  };
  class StepBodies;        // frames at t and t + dt, the cell list of bounding spheres
  struct ParticleScratch;  // one thread's counts and buffers
  int first_containing(const StepBodies& bodies, const Vec3& x, BodySpan candidates) const;
  int containing_body(const StepBodies& bodies, const Vec3& x,
                      std::vector<std::uint32_t>& scratch) const;
  bool reflect(const StepBodies& bodies, std::size_t b, const Vec3& pb, const Vec3& fb, Vec3& end,
               SoluteBodyStats& st) const;
  Vec3 refill(const StepBodies& bodies, std::size_t b, const Vec3& fb, std::uint64_t id,
              std::uint64_t step, ParticleScratch& work, SoluteBodyStats& st) const;
  static constexpr std::size_t kBlock = 256;  // particles per first-pass block
  std::size_t collect_near(const SoluteParticles& p, std::size_t from, std::size_t count,
                           const StepBodies& bodies, std::uint32_t* near) const;
  bool classify_and_treat(SoluteParticles& p, std::size_t i, const StepBodies& bodies,
                          std::uint64_t step, ParticleScratch& work) const;
  void settle_outside(const StepBodies& bodies, Vec3& end, ParticleScratch& work) const;
  void apply_faces(SoluteParticles& p, std::size_t i, ParticleScratch& work) const;

  const std::vector<Metaball>& shapes_;
  SoluteDomain domain_;
  SoluteBodyParams params_;
};

}  // namespace rwmi::coupling
