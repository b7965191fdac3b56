#include "solver/rwm/solute_particles.hpp"

#include <cstring>
#include <limits>
#include <utility>

#include "solver/common/parallel.hpp"

namespace rwmi {

void SoluteParticles::reserve(std::size_t n) {
  x.reserve(n);
  y.reserve(n);
  z.reserve(n);
  id.reserve(n);
  if (track_previous_) {
    x_prev.reserve(n);
    y_prev.reserve(n);
    z_prev.reserve(n);
  }
}

void SoluteParticles::clear() {
  x.clear();
  y.clear();
  z.clear();
  id.clear();
  x_prev.clear();
  y_prev.clear();
  z_prev.clear();
}

void SoluteParticles::push_back(const Vec3& position, std::uint64_t particle_id) {
  x.push_back(position.x());
  y.push_back(position.y());
  z.push_back(position.z());
  id.push_back(particle_id);
  if (track_previous_) {
    x_prev.push_back(position.x());
    y_prev.push_back(position.y());
    z_prev.push_back(position.z());
  }
}

void SoluteParticles::track_previous(bool on) {
  track_previous_ = on;
  if (on) {
    x_prev = x;
    y_prev = y;
    z_prev = z;
  } else {
    x_prev.clear();
    y_prev.clear();
    z_prev.clear();
  }
}

void SoluteParticles::mark_for_removal(std::size_t i) {
  std::memcpy(&x[i], &kRemovalMark, sizeof(double));
}

namespace {
// Stable in-place compaction of every array by keep(i).
template <class Keep>
std::size_t compact(SoluteParticles& p, Keep&& keep) {
  const std::size_t n = p.size();
  const bool prev = p.tracks_previous() && p.x_prev.size() == n;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!keep(i)) continue;
    if (k != i) {
      p.x[k] = p.x[i];
      p.y[k] = p.y[i];
      p.z[k] = p.z[i];
      p.id[k] = p.id[i];
      if (prev) {
        p.x_prev[k] = p.x_prev[i];
        p.y_prev[k] = p.y_prev[i];
        p.z_prev[k] = p.z_prev[i];
      }
    }
    ++k;
  }
  p.x.resize(k);
  p.y.resize(k);
  p.z.resize(k);
  p.id.resize(k);
  if (prev) {
    p.x_prev.resize(k);
    p.y_prev.resize(k);
    p.z_prev.resize(k);
  }
  return n - k;
}
}  // namespace

std::size_t SoluteParticles::remove_marked() {
  // Record the marks first: compaction overwrites x[] in place.
  const double* xs = x.data();
  std::size_t first = 0;
  while (first < size() && !is_marked(xs[first])) ++first;
  if (first == size()) return 0;
  return compact(*this, [this](std::size_t i) { return !is_marked(x[i]); });
}

std::size_t SoluteParticles::remove_if_not(const std::vector<bool>& keep) {
  return compact(*this, [&keep](std::size_t i) { return static_cast<bool>(keep[i]); });
}

namespace {
void gather_into(std::vector<double>& a, std::vector<double>& tmp,
                 const std::vector<std::uint32_t>& order) {
  const index_t n = static_cast<index_t>(order.size());
  tmp.resize(order.size());
  double* t = tmp.data();
  const double* s = a.data();
  const std::uint32_t* o = order.data();
  for_each_index(n, [=](index_t k) { t[k] = s[o[k]]; });
  a.swap(tmp);
}
}  // namespace

void SoluteParticles::permute(const std::vector<std::uint32_t>& order) {
  gather_into(x, scratch.real, order);
  gather_into(y, scratch.real, order);
  gather_into(z, scratch.real, order);
  if (track_previous_ && x_prev.size() == order.size()) {
    gather_into(x_prev, scratch.real, order);
    gather_into(y_prev, scratch.real, order);
    gather_into(z_prev, scratch.real, order);
  }
  const index_t n = static_cast<index_t>(order.size());
  scratch.ids.resize(order.size());
  std::uint64_t* t = scratch.ids.data();
  const std::uint64_t* s = id.data();
  const std::uint32_t* o = order.data();
  for_each_index(n, [=](index_t k) { t[k] = s[o[k]]; });
  id.swap(scratch.ids);
}

}  // namespace rwmi
