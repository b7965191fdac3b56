// FluidParticleCoupling: mapping the bodies onto the lattice nodes and building their links
// (fluid_particle.hpp, steps 1 and 2).
#include <algorithm>
#include <array>
#include <cmath>

#include "solver/coupling/fluid_particle.hpp"
#include "solver/lbm/d3q19.hpp"

namespace rwmi::coupling {
namespace {

// v (an integer-valued double) as an int clamped to [lo, hi]; NaN gives lo. Beyond +-2n a node
// range is the whole axis or clamped anyway, so the clamp changes no result, it only keeps the
// conversion defined for any body position.
int bounded_index(double v, int lo, int hi) {
  if (!(v >= lo)) return lo;
  return v > hi ? hi : static_cast<int>(v);
}

// The index range [lo, hi] of the node centres origin + (i + 1/2) dx within [a, b] on one axis,
// widened by one node; clamped to the lattice on a non-periodic axis, the whole axis when a
// periodic range would wrap onto itself.
std::pair<int, int> node_range(double a, double b, double origin, double dx, int n, bool periodic) {
  int lo = bounded_index(std::floor((a - origin) / dx - 0.5), -2 * n, 2 * n) - 1;
  int hi = bounded_index(std::ceil((b - origin) / dx - 0.5), -2 * n, 2 * n) + 1;
  if (!periodic || hi - lo + 1 >= n) {
    if (periodic) return {0, n - 1};
    lo = std::max(lo, 0);
    hi = std::min(hi, n - 1);
  }
  return {lo, hi};
}

// How many nodes ahead a loop over scattered nodes requests their lines (the owner field and
// the change marks are out of cache after the lattice step).
constexpr std::size_t kPrefetchNodes = 16;

int wrap_index(int i, int n) {
  const int r = i % n;
  return r < 0 ? r + n : r;
}

}  // namespace

std::array<int, 3> FluidParticleCoupling::node_coordinates(index_t n) const {
  const index_t row = n / cells_[0];
  return {static_cast<int>(n - row * cells_[0]), static_cast<int>(row % cells_[1]),
          static_cast<int>(row / cells_[1])};
}

// The centre of the node at window coordinates c: its global index, on the whole lattice's
// torus (the same bits as the whole lattice's node).
Vec3 FluidParticleCoupling::node_position(const std::array<int, 3>& c) const {
  std::array<int, 3> g;
  for (int a = 0; a < 3; ++a) {
    g[a] = c[a] + params_.window.first[a];
    if (whole_periodic_[a]) g[a] = wrap_index(g[a], whole_cells_[a]);
  }
  return params_.origin + dx_ * Vec3(g[0] + 0.5, g[1] + 0.5, g[2] + 0.5);
}

int FluidParticleCoupling::window_index(int a, int g) const {
  int c = g - params_.window.first[a];
  if (whole_periodic_[a]) c = wrap_index(c, whole_cells_[a]);
  return c >= 0 && c < cells_[a] ? c : -1;
}

bool FluidParticleCoupling::owned(index_t n) const {
  if (!windowed_) return true;
  const std::array<int, 3> c = node_coordinates(n);
  const LatticeWindow& w = params_.window;
  for (int a = 0; a < 3; ++a)
    if (c[a] < w.halo_lo[a] || c[a] >= cells_[a] - w.halo_hi[a]) return false;
  return true;
}

Vec3 FluidParticleCoupling::node_position(index_t n) const {
  return node_position(node_coordinates(n));
}

Vec3 FluidParticleCoupling::nearest_image(const Vec3& x, const Vec3& to) const {
  Vec3 y = x;
  for (int a = 0; a < 3; ++a) {
    if (!whole_periodic_[a]) continue;
    const double length = whole_cells_[a] * dx_;
    y[a] -= length * std::round((y[a] - to[a]) / length);
  }
  return y;
}

Vec3 FluidParticleCoupling::bounding_centre(std::size_t b, const BodyKinematics& k) const {
  return k.pose[b].to_world(bounds_[k.shape[b]].centre);
}

index_t FluidParticleCoupling::step_node(index_t n, int dir, int sign) const {
  const index_t nx = cells_[0], ny = cells_[1];
  std::array<int, 3> c = node_coordinates(n);
  for (int a = 0; a < 3; ++a) {
    c[a] += sign * lbm::kE[dir][a];
    if (c[a] < 0 || c[a] >= cells_[a]) {
      if (!periodic_[a]) return -1;
      c[a] = wrap_index(c[a], cells_[a]);
    }
  }
  return c[0] + nx * (c[1] + ny * static_cast<index_t>(c[2]));
}

// f_b(x) >= c0, with the rigorous inner and outer radii deciding most nodes without f.
bool FluidParticleCoupling::covers(std::size_t b, const BodyKinematics& now, const Vec3& x,
                                   std::uint64_t* evaluations) const {
  const BodyBounds& bb = bounds_[now.shape[b]];
  const Vec3 xb = now.pose[b].to_body(x);
  const double r = (xb - bb.centre).norm();
  if (r > bb.outer) return false;
  if (r < bb.inner) return true;
  if (evaluations) ++*evaluations;
  return shapes_[now.shape[b]].value(xb) >= params_.surface_value;
}

// The nodes within body b's outer sphere now or at the last update (the only ones it can cover
// or have covered), row by row along x, with whether b covers each now. Nodes are visited at
// their unwrapped position, the periodic image next to the body.
std::uint64_t FluidParticleCoupling::classify_box(std::size_t b, const BodyKinematics& now,
                                                  std::vector<NodeTest>& out) const {
  const BodyBounds& bb = bounds_[now.shape[b]];
  Vec3 spheres[2] = {bounding_centre(b, now), Vec3::Zero()};
  int count = 1;
  if (!last_.empty()) spheres[count++] = nearest_image(bounding_centre(b, last_[0]), spheres[0]);
  Vec3 lo = spheres[0], hi = spheres[0];
  for (int c = 1; c < count; ++c) {
    lo = lo.cwiseMin(spheres[c]);
    hi = hi.cwiseMax(spheres[c]);
  }
  std::pair<int, int> range[3];
  for (int a = 0; a < 3; ++a)
    range[a] = node_range(lo[a] - bb.outer, hi[a] + bb.outer, params_.origin[a], dx_,
                          whole_cells_[a], whole_periodic_[a]);
  out.clear();
  // A window (a distributed run's block) holds part of the box, or none of it: the box's y and
  // z indices that are in the window, and none when an axis has none (a body elsewhere costs a
  // few index tests).
  std::array<std::vector<std::pair<int, int>>, 3> inside;  // (global, window) indices
  for (int a = 1; a < 3; ++a) {
    for (int g = range[a].first; g <= range[a].second; ++g)
      if (const int w = window_index(a, g); w >= 0) inside[a].emplace_back(g, w);
    if (inside[a].empty()) return 0;
  }
  std::uint64_t evaluations = 0;
  const index_t nx = cells_[0], ny = cells_[1];
  const double r2 = bb.outer * bb.outer;
  for (const auto& [k, kw] : inside[2])
    for (const auto& [j, jw] : inside[1]) {
      const double y = params_.origin.y() + dx_ * (j + 0.5),
                   z = params_.origin.z() + dx_ * (k + 0.5);
      // The hull of the spheres' chords along this row, in node indices.
      double x0 = 1e300, x1 = -1e300;
      for (int c = 0; c < count; ++c) {
        const double h2 = r2 - (y - spheres[c].y()) * (y - spheres[c].y()) -
                          (z - spheres[c].z()) * (z - spheres[c].z());
        if (h2 < 0.0) continue;
        x0 = std::min(x0, spheres[c].x() - std::sqrt(h2));
        x1 = std::max(x1, spheres[c].x() + std::sqrt(h2));
      }
      if (x0 > x1) continue;
      const int i0 = bounded_index(std::floor((x0 - params_.origin.x()) / dx_ - 0.5),
                                   range[0].first, range[0].second + 1);
      const int i1 = bounded_index(std::ceil((x1 - params_.origin.x()) / dx_ - 0.5),
                                   range[0].first - 1, range[0].second);
      const index_t row = nx * (jw + ny * static_cast<index_t>(kw));
      for (int i = i0; i <= i1; ++i) {
        const int iw = window_index(0, i);
        if (iw < 0) continue;
        const Vec3 x = params_.origin + dx_ * Vec3(i + 0.5, j + 0.5, k + 0.5);
        // The radii first in the world frame (no rotation); covers() decides the shell.
        const double r = (x - spheres[0]).norm();
        const bool inside = r < bb.inner || (r <= bb.outer && covers(b, now, x, &evaluations));
        out.push_back({iw + row, inside});
      }
    }
  return evaluations;
}

// The owner field follows the tests of body b (a node another body owns stays with it); every
// change is logged. Bodies whose tests share no node may be applied concurrently.
void FluidParticleCoupling::apply_classification(std::size_t b, const std::vector<NodeTest>& tests,
                                                 ClassificationLog& log) {
  const auto id = static_cast<std::int32_t>(b);
  std::vector<index_t>& solid = solid_of_[b];
  solid.clear();
  log.previous_owner.clear();
  log.covered.clear();
  log.uncovered.clear();
  const std::size_t count = tests.size();
  for (std::size_t i = 0; i < count; ++i) {
    const NodeTest& t = tests[i];
    // The owner field is out of cache after the lattice step: its lines are requested ahead.
    if (i + kPrefetchNodes < count) __builtin_prefetch(&owner_[tests[i + kPrefetchNodes].node], 1);
    std::int32_t& o = owner_[t.node];
    if (t.inside && o == -1) {
      log.previous_owner.emplace_back(t.node, -1);
      o = id;
      log.covered.push_back({t.node, id});
    } else if (!t.inside && o == id) {
      log.previous_owner.emplace_back(t.node, id);
      o = -1;
      log.uncovered.push_back({t.node, id});
    }
    if (o == id) solid.push_back(t.node);
  }
  // A periodic box wider than the lattice visits a node twice; rows that wrap are out of order.
  if (!std::is_sorted(solid.begin(), solid.end())) std::sort(solid.begin(), solid.end());
  solid.erase(std::unique(solid.begin(), solid.end()), solid.end());
}

// How far from moving body b's bounding centre classify_box tests nodes: its outer radius
// + 2 dx + its displacement since the last update (nearest image).
double FluidParticleCoupling::test_reach(std::size_t b, const BodyKinematics& now) const {
  const Vec3 centre = bounding_centre(b, now);
  const Vec3 before = nearest_image(bounding_centre(b, last_[0]), centre);
  return bounds_[now.shape[b]].outer + 2.0 * dx_ + (before - centre).norm();
}

// Per moving body m: whether no other moving body tests any node m tests. The nodes classify_box
// visits lie within outer + 2 dx of the body's bounding centre now or at the last update, so two
// bodies are apart when their centres are farther than the sum of those reaches plus their
// displacements (nearest image). Pairwise: up to kMaxPairwise moving bodies (beyond, all are
// applied in order), and not when a periodic axis is shorter than two reaches (a node set could
// meet itself around the torus).
std::vector<char> FluidParticleCoupling::tested_apart(const std::vector<std::size_t>& moving,
                                                      const BodyKinematics& now) const {
  constexpr std::size_t kMaxPairwise = 1024;
  std::vector<char> apart(moving.size(), 0);
  if (last_.empty() || moving.size() > kMaxPairwise) return apart;
  std::vector<Vec3> centre(moving.size());
  std::vector<double> reach(moving.size());
  double longest = 0.0;
  for (std::size_t m = 0; m < moving.size(); ++m) {
    centre[m] = bounding_centre(moving[m], now);
    reach[m] = test_reach(moving[m], now);
    longest = std::max(longest, reach[m]);
  }
  for (int a = 0; a < 3; ++a)
    if (whole_periodic_[a] && whole_cells_[a] * dx_ <= 4.0 * longest) return apart;
  std::fill(apart.begin(), apart.end(), 1);
  for (std::size_t m = 0; m < moving.size(); ++m)
    for (std::size_t k = m + 1; k < moving.size(); ++k)
      if ((nearest_image(centre[k], centre[m]) - centre[m]).norm() <= reach[m] + reach[k])
        apart[m] = apart[k] = 0;
  return apart;
}

// A resting body changes no node itself, but claim_orphans may give it a node a moving body
// uncovered (bodies in contact): a moving body apart from the moving ones is isolated when it
// is also farther from every resting body than its reach (tested_apart) plus the resting
// body's outer radius + 2 dx.
std::vector<char> FluidParticleCoupling::isolated(const std::vector<std::size_t>& moving,
                                                  const std::vector<char>& apart,
                                                  const BodyKinematics& now) const {
  std::vector<char> alone = apart;
  std::vector<std::size_t> resting;
  for (std::size_t b = 0; b < now.size(); ++b)
    if (!now.moves[b]) resting.push_back(b);
  for (std::size_t m = 0; m < moving.size(); ++m) {
    if (!alone[m]) continue;
    const Vec3 centre = bounding_centre(moving[m], now);
    const double reach = test_reach(moving[m], now);
    for (const std::size_t r : resting) {
      const Vec3 other = nearest_image(bounding_centre(r, now), centre);
      if ((other - centre).norm() <= reach + bounds_[now.shape[r]].outer + 2.0 * dx_) {
        alone[m] = 0;
        break;
      }
    }
  }
  return alone;
}

// A node uncovered by one body may lie inside another (bodies in contact overlap slightly):
// it goes to the first such body instead of the fluid.
void FluidParticleCoupling::claim_orphans(const BodyKinematics& now) {
  std::vector<Transition> still;
  for (const Transition& t : uncovered_) {
    if (owner_[t.node] != -1) continue;  // taken back by a later body's tests
    const Vec3 x = node_position(t.node);
    int claimed = -1;
    for (std::size_t c = 0; c < now.size() && claimed < 0; ++c) {
      const Vec3 centre = bounding_centre(c, now);
      if (covers(c, now, nearest_image(x, centre))) claimed = static_cast<int>(c);
    }
    if (claimed < 0) {
      still.push_back(t);
      continue;
    }
    owner_[t.node] = claimed;
    auto& solid = solid_of_[claimed];
    solid.insert(std::lower_bound(solid.begin(), solid.end(), t.node), t.node);
  }
  uncovered_ = std::move(still);
}

namespace {

// Newton on g(t) = f(a + t d) - c0 from t, with g' = grad f . d, kept inside the shrinking
// bracket (0, 1] (g(0) < 0 <= g(1) by the classification of the link's ends; a step that leaves
// the bracket bisects), until |g| < 1e-7 c0 or a step is below accept_step on a link within 75
// degrees of the surface normal: Newton converges quadratically, the error after a step s is
// ~ s^2 g''/(2 g'), about 1.5 s^2 / (a cos^2) for a body of radius a nodes and a link at an angle
// to the normal with cosine cos >= 1/4 (16 (grad f . d)^2 >= |grad f|^2 |d|^2); a link more
// nearly tangent (small g') iterates to the residual.
double newton_on_segment(const Metaball& shape, const Vec3& a, const Vec3& d, double c0, double t,
                         double accept_step, std::uint64_t& evaluations) {
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 50; ++it) {
    const ValueGradient vg = shape.value_gradient(a + t * d);
    ++evaluations;
    const double g = vg.value - c0;
    if (std::abs(g) < 1e-7 * c0) break;
    (g < 0.0 ? lo : hi) = t;
    const double slope = vg.gradient.dot(d);
    double next = t - g / slope;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool near_normal = 16.0 * slope * slope >= vg.gradient.squaredNorm() * d.squaredNorm();
    const bool converged = near_normal && std::abs(next - t) < accept_step;
    t = next;
    if (converged) break;
  }
  return std::clamp(t, 1e-6, 1.0);
}

}  // namespace

// The wall fraction q of the link x_f -> x_s: the root of g(t) = f(x_f + t (x_s - x_f)) - c0 on
// (0, 1], from g(0) = f_f - c0 < 0 <= g(1) = f_s - c0: Newton from the linear interpolation of
// the two ends, to a last step below 1e-5 (error ~1e-10: q far more accurate than the scheme;
// one or two steps on the typical link).
double FluidParticleCoupling::wall_fraction(const Metaball& shape, const Vec3& a, const Vec3& d,
                                            double fs, std::uint64_t& evaluations) const {
  const double c0 = params_.surface_value;
  const double g0 = shape.value(a) - c0, g1 = fs - c0;
  ++evaluations;
  if (g1 <= 0.0) return 1.0;   // the solid node on the surface itself
  if (g0 >= 0.0) return 1e-6;  // the fluid node on the surface itself
  return newton_on_segment(shape, a, d, c0, g0 / (g0 - g1), 1e-5, evaluations);
}

// The same started from the q the link had at the last update (bodies move a fraction of a node
// per step, so the start is ~1e-2 off), to a last step below 1e-2 (error ~1.5 s^2 / (a cos^2) <
// 1e-4 at a >= 2 nodes for a link within 60 degrees of the normal, < 4e-4 within 75: a wall
// position far more accurate than the scheme's): neither end value is needed; one step on the
// typical link.
double FluidParticleCoupling::wall_fraction_from(const Metaball& shape, const Vec3& a,
                                                 const Vec3& d, double start,
                                                 std::uint64_t& evaluations) const {
  return newton_on_segment(shape, a, d, params_.surface_value, std::clamp(start, 1e-6, 1.0), 1e-2,
                           evaluations);
}

// A link (x_s, d) depends on the owners of x_s, x_s - e_d and x_s - 2 e_d only (solid, fluid
// node, second fluid node): where none of the nodes within two of x_s on every axis changed
// owner since x_s's links were last built, x_s has the same links. Every change of owner in
// this update is in previous_owner_; a body whose links were not rebuilt at the last update
// had no change near it then (rebuild_links), so these are all the changes since.
void FluidParticleCoupling::mark_near_changes(char value) {
  if (near_change_.size() != owner_.size()) near_change_.assign(owner_.size(), 0);
  const index_t nx = cells_[0], ny = cells_[1];
  for (const auto& change : previous_owner_) {
    const std::array<int, 3> c = node_coordinates(change.first);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      // A periodic axis shorter than the cube is covered whole.
      const bool whole = periodic_[a] && cells_[a] <= 5;
      lo[a] = whole ? 0 : periodic_[a] ? c[a] - 2 : std::max(c[a] - 2, 0);
      hi[a] = whole ? cells_[a] - 1 : periodic_[a] ? c[a] + 2 : std::min(c[a] + 2, cells_[a] - 1);
    }
    for (int k = lo[2]; k <= hi[2]; ++k)
      for (int j = lo[1]; j <= hi[1]; ++j) {
        const index_t row = nx * (wrap_index(j, cells_[1]) + ny * wrap_index(k, cells_[2]));
        for (int i = lo[0]; i <= hi[0]; ++i) near_change_[row + wrap_index(i, cells_[0])] = value;
      }
  }
}

// The links of body b: from every fluid node next to one of its solid nodes, into the body.
// Solid nodes deeper than the inner radius minus one diagonal have no fluid neighbour; f at a
// solid node is evaluated once for all its links, and the links' ends are mapped to the shape
// frame once (the segment is straight in either frame). With `reuse`, a solid node with no
// change near it keeps its last links, each with its q moved on by Newton and its wall motion
// anew -- the same arithmetic as a link found again by the full visit.
void FluidParticleCoupling::build_links(std::size_t b, const BodyKinematics& now, LinkReuse reuse,
                                        const ClassificationLog* own) {
  const BodyBounds& bb = bounds_[now.shape[b]];
  const Metaball& shape = shapes_[now.shape[b]];
  const Pose& pose = now.pose[b];
  const Vec3 centre = pose.to_world(bb.centre);
  const double deep = bb.inner - 1.75 * dx_;
  const lbm::LinkRule rule = link_rule(params_.rule);
  std::vector<lbm::BoundaryLink>& links = fluid_.particle_link_groups()[b].links;
  // The last update's links, in the same (x_s, d) order (x_s is a link's partner), to start
  // each q from its old value; the two buffers swap: no allocation per update.
  std::vector<lbm::BoundaryLink>& old = spare_links_[b];
  old.swap(links);
  links.clear();
  std::size_t match = 0;
  std::uint64_t evaluations = 0, carried = 0;
  links_prepared_[b] = 1;
  const index_t nx = cells_[0], ny = cells_[1];
  index_t offset[lbm::kQ];  // n - e_d for a node two or more layers inside the lattice
  Vec3 step_body[lbm::kQ];  // dx e_d in the shape frame
  for (int d = 0; d < lbm::kQ; ++d) {
    offset[d] = -(lbm::kE[d][0] + nx * (lbm::kE[d][1] + ny * lbm::kE[d][2]));
    step_body[d] = pose.direction_to_body(dx_ * Vec3(lbm::kE[d][0], lbm::kE[d][1], lbm::kE[d][2]));
  }
  // kOwnChanges: the nodes this update changed, all the body's own (its log), as coordinates.
  std::vector<std::array<int, 3>> changed;
  if (reuse == LinkReuse::kOwnChanges)
    for (const auto& change : own->previous_owner)
      changed.push_back(node_coordinates(change.first));
  // Whether a node within two of x_s (each axis, on the torus) changed owner.
  auto near_own_change = [&](const std::array<int, 3>& c) {
    for (const auto& x : changed) {
      bool near = true;
      for (int a = 0; a < 3 && near; ++a) {
        const int d = std::abs(c[a] - x[a]);
        near = (periodic_[a] ? std::min(d, cells_[a] - d) : d) <= 2;
      }
      if (near) return true;
    }
    return false;
  };
  const std::vector<index_t>& solid = solid_of_[b];
  for (std::size_t k = 0; k < solid.size(); ++k) {
    const index_t s = solid[k];
    if (reuse == LinkReuse::kMarked && k + kPrefetchNodes < solid.size())
      __builtin_prefetch(&near_change_[solid[k + kPrefetchNodes]]);
    const std::array<int, 3> c = node_coordinates(s);  // once, for the position and offsets
    const Vec3 xs = nearest_image(node_position(c), centre);
    if ((xs - centre).norm() < deep) continue;
    const Vec3 xs_body = pose.to_body(xs);
    // q, the wall velocity and the torque arm of link l from x_s, from the q it had (`start`,
    // an existing link) or from f at x_s (fs, a new one). A carried link was checked and
    // completed by the lattice when it was built (or by a checked commit since), and only q and
    // the wall motion change (q stays in (0, 1]): it is not prepared again.
    auto place = [&](lbm::BoundaryLink& l, bool existed, double start, double fs, bool kept) {
      const int d = l.dir;
      const Vec3 from = xs_body - step_body[d];
      l.q = existed ? wall_fraction_from(shape, from, step_body[d], start, evaluations)
                    : wall_fraction(shape, from, step_body[d], fs, evaluations);
      const Vec3 xw = xs - (1.0 - l.q) * dx_ * Vec3(lbm::kE[d][0], lbm::kE[d][1], lbm::kE[d][2]);
      l.wall_velocity = to_lattice_velocity_ * now.point_velocity(b, xw);
      l.arm = (xw - now.centre[b]) / dx_;
      if (!kept) {
        l.counted = owned(l.node);  // a halo node's momentum is its owner's (a kept link's node
                                    // did not change)
        // Checked and completed by the lattice now, while the record is in cache.
        if (!fluid_.prepare_particle_link(l)) links_prepared_[b] = 0;
      }
      links.push_back(l);
    };
    const bool unchanged = reuse == LinkReuse::kMarked       ? !near_change_[s]
                           : reuse == LinkReuse::kOwnChanges ? !near_own_change(c)
                                                             : false;
    if (unchanged) {  // the links of the last build, moved on
      while (match < old.size() && old[match].partner < s) ++match;
      for (; match < old.size() && old[match].partner == s; ++match, ++carried)
        place(old[match], true, old[match].q, 0.0, true);
      continue;
    }
    bool interior = true;  // then x_s - e_d and x_s - 2 e_d are plain offsets
    for (int a = 0; a < 3; ++a) interior = interior && c[a] >= 2 && c[a] < cells_[a] - 2;
    double fs = -1.0;  // f at x_s, evaluated for the first new link
    for (int d = 1; d < lbm::kQ; ++d) {
      const index_t f = interior ? s + offset[d] : step_node(s, d, -1);
      if (f < 0 || owner_[f] != -1) continue;
      while (match < old.size() &&
             (old[match].partner < s || (old[match].partner == s && old[match].dir < d)))
        ++match;
      const bool existed = match < old.size() && old[match].partner == s && old[match].dir == d;
      if (!existed && fs < 0.0) {
        fs = shape.value(xs_body);
        ++evaluations;
      }
      lbm::BoundaryLink l;
      l.node = f;
      l.dir = d;
      l.rule = rule;
      const index_t second = interior ? f + offset[d] : step_node(f, d, -1);
      l.second_node = second >= 0 && owner_[second] == -1;
      l.partner = s;  // the lattice needs x_f + e_d and x_f - e_d: known here
      l.minus = second;
      place(l, existed, existed ? old[match].q : 0.0, fs, false);
    }
  }
  link_evaluations_[b] = evaluations;
  links_carried_[b] = carried;
}

}  // namespace rwmi::coupling
