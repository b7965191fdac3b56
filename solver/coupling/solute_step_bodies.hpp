#pragma once
// Inside the solute-body interaction (solute_particle.cpp): the bodies of one step -- their
// frames at t and t + dt, the cell list of their covering spheres and the first pass's fine
// occupancy grid. Included by solute_particle.cpp and solute_step_bodies.cpp only.
#include <cstdint>
#include <vector>

#include "solver/coupling/solute_particle.hpp"
#include "solver/rwm/solute_domain.hpp"

namespace rwmi::coupling {

// One body at one instant: world -> body frame as x_b = R^T (x - position).
struct BodyFrame {
  Mat3 to_body;  // R^T
  Vec3 position;
  Mat3 to_world;  // R
  Vec3 body(const Vec3& x) const { return to_body * (x - position); }
  Vec3 world(const Vec3& b) const { return position + to_world * b; }
};

inline BodyFrame frame_of(const Pose& pose) {
  const Mat3 r = pose.rotation();
  return {r.transpose(), pose.position, r};
}
// The first pass's uniform grid over the bodies' covering spheres (finer than the cell list).
struct NearGrid {
  double origin[3] = {0.0, 0.0, 0.0};
  double last_cell[3] = {0.0, 0.0, 0.0};  // dims - 1
  int dims[3] = {1, 1, 1};
  double inv_cell = 1.0;
  const std::uint32_t* occupied = nullptr;  // bit c set where cell c meets a covering sphere
};

// The first pass's grid is this many times finer than the cell list; covering spheres grown by
// this relative margin there.
constexpr double kNearRefinement = 4.0;
constexpr double kNearMargin = 1e-3;

// ---------------------------------------------------------------------------------------------
// The bodies of one step: frames at t and t + dt and a uniform cell list of bounding spheres
// that cover both poses (centre halfway, radius R + half the displacement).

class SoluteBodyInteraction::StepBodies {
 public:
  // On periodic axes of `domain` the pose at t + dt is first unwrapped to the image nearest the
  // pose at t (the DEM wraps positions into the box), and a body whose covering sphere reaches
  // over a periodic face is entered once more for each periodic image that reaches into the box,
  // so the solute on the far side of the face meets it. Entries are ordered body by body, the
  // body itself first, so "the first body containing x" stays deterministic.
  StepBodies(const std::vector<Metaball>& shapes, const BodyPoses& before, const BodyPoses& after,
             const SoluteDomain& domain)
      : shapes_(shapes) {
    const std::size_t n = after.size();
    for (std::size_t b = 0; b < n; ++b) {
      const Metaball& m = shapes.at(static_cast<std::size_t>(after.shape[b]));
      Pose at_t = before.pose[b], at_next = after.pose[b];
      unwrap_to(at_next.position, at_t.position, domain);
      const bool moved = at_t.position != at_next.position ||
                         at_t.orientation.coeffs() != at_next.orientation.coeffs();
      for (const Vec3& shift : periodic_shifts(m, at_t, at_next, domain)) {
        Pose a = at_t, c = at_next;
        a.position += shift;
        c.position += shift;
        before_.push_back(frame_of(a));
        after_.push_back(frame_of(c));
        shape_.push_back(&m);
        moved_.push_back(moved);
      }
    }
    build_cells();
  }

  // x moved to its periodic image nearest `reference` on the periodic axes.
  static void unwrap_to(Vec3& x, const Vec3& reference, const SoluteDomain& domain);
  // Zero, then the shifts by +-L per periodic axis (and their combinations) that bring the
  // body's covering sphere of both poses back into the box.
  static std::vector<Vec3> periodic_shifts(const Metaball& m, const Pose& at_t, const Pose& at_next,
                                           const SoluteDomain& domain);

  std::size_t size() const { return shape_.size(); }
  const Metaball& shape(std::size_t b) const { return *shape_[b]; }
  const BodyFrame& before(std::size_t b) const { return before_[b]; }
  const BodyFrame& after(std::size_t b) const { return after_[b]; }
  bool moved(std::size_t b) const { return moved_[b] != 0; }
  // Whether world point x lies outside body b's covering sphere grown by kNearMargin: then
  // outside its bounding sphere at t and at t + dt, where f < 1.
  bool far_from(std::size_t b, const Vec3& x) const {
    return (x - cover_centre_[b]).squaredNorm() > cover_radius2_[b];
  }

  // The fine occupancy grid of the first pass (collect_near).
  NearGrid near_grid() const {
    NearGrid g = near_;
    g.occupied = near_occupied_.data();
    return g;
  }

  // Body indices (ascending, unique) whose covering sphere may meet the box [lo, hi]: a view
  // into the cell list when the box lies in one cell (the common case), else collected in `out`.
  BodySpan candidates(const Vec3& lo, const Vec3& hi, std::vector<std::uint32_t>& out) const {
    if (size() == 0) return {};
    int c0[3], c1[3];
    for (int a = 0; a < 3; ++a) {
      const double l = (lo[a] - origin_[a]) * inv_cell_, h = (hi[a] - origin_[a]) * inv_cell_;
      if (!(h >= 0.0) || !(l < dims_[a])) return {};  // outside the grid (or NaN)
      c0[a] = l > 0.0 ? static_cast<int>(l) : 0;      // l < dims_ here: no overflow
      c1[a] = h < dims_[a] - 1 ? static_cast<int>(h) : dims_[a] - 1;
    }
    auto cell = [&](int i, int j, int k) {
      return i + static_cast<std::size_t>(dims_[0]) * (j + static_cast<std::size_t>(dims_[1]) * k);
    };
    if (c0[0] == c1[0] && c0[1] == c1[1] && c0[2] == c1[2]) {
      const std::size_t c = cell(c0[0], c0[1], c0[2]);
      return {items_.data() + start_[c], items_.data() + start_[c + 1]};
    }
    out.clear();
    for (int k = c0[2]; k <= c1[2]; ++k)
      for (int j = c0[1]; j <= c1[1]; ++j)
        for (int i = c0[0]; i <= c1[0]; ++i) {
          const std::size_t c = cell(i, j, k);
          out.insert(out.end(), items_.begin() + start_[c], items_.begin() + start_[c + 1]);
        }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return {out.data(), out.data() + out.size()};
  }

 private:
  void build_cells();
  void build_near_grid(const std::vector<Vec3>& centre, const std::vector<double>& radius,
                       const Vec3& lo, const Vec3& hi, double cell);

  const std::vector<Metaball>& shapes_;
  std::vector<BodyFrame> before_, after_;
  std::vector<const Metaball*> shape_;
  std::vector<std::uint8_t> moved_;
  std::vector<Vec3> cover_centre_;     // covering sphere of both poses
  std::vector<double> cover_radius2_;  // its radius grown by kNearMargin, squared
  Vec3 origin_ = Vec3::Zero();
  double inv_cell_ = 1.0;
  int dims_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_, items_;  // CSR: cell c holds items_[start_[c], start_[c+1])
  NearGrid near_;                             // occupied: near_occupied_
  std::vector<std::uint32_t> near_occupied_;  // bit c: fine cell c meets a covering sphere
};

}  // namespace rwmi::coupling
