#include "solver/dem/shape_bounds.hpp"

#include <algorithm>
#include <cmath>

#include "solver/common/parallel.hpp"
#include "solver/shape/metaball.hpp"

namespace rwmi::dem {

namespace {

// Outermost r in (0, r_max] with f(r d) >= 1, or 0 when the ray misses the core.
double outermost_crossing(const Metaball& core, const Vec3& d, double r_max) {
  constexpr int kSamples = 256;
  const double h = r_max / kSamples;
  for (int s = kSamples - 1; s >= 1; --s) {
    double inside = s * h;
    if (core.value(inside * d) < 1.0) continue;
    double outside = inside + h;  // f < 1 there (checked on the previous sample or beyond r_max)
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (inside + outside);
      (core.value(mid * d) >= 1.0 ? inside : outside) = mid;
    }
    return outside;
  }
  return 0.0;
}

}  // namespace

double sampled_core_extent(const ContactShape& shape, int rays) {
  const Metaball core(shape.points, shape.weights, "particles.shapes");
  const double r_max = shape.bounding_radius - shape.dilation;  // rigorous core bound
  std::vector<double> extent(static_cast<std::size_t>(rays), 0.0);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for_each_index(rays, [&](index_t k) {
    const double z = 1.0 - 2.0 * (static_cast<double>(k) + 0.5) / rays;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * static_cast<double>(k);
    extent[k] = outermost_crossing(core, Vec3(rho * std::cos(phi), rho * std::sin(phi), z), r_max);
  });
  return *std::max_element(extent.begin(), extent.end());
}

void tighten_bounding_radius(ContactShape& shape, double margin, int rays) {
  const double sampled = (1.0 + margin) * sampled_core_extent(shape, rays) + shape.dilation;
  shape.bounding_radius = std::min(shape.bounding_radius, sampled);
}

}  // namespace rwmi::dem
