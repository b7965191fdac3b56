#include "solver/shape/sphero_metaball.hpp"

#include <algorithm>
#include <cmath>

#include "solver/common/error.hpp"
#include "solver/shape/metaball_fit.hpp"

namespace rwmi {

SpheroDeviation sphero_deviation(const Metaball& target, const Metaball& core,
                                 double dilation_radius, int surface_samples) {
  double sum2 = 0.0, max = 0.0;
  std::size_t count = 0;
  auto add = [&](double e) {
    sum2 += e * e;
    max = std::max(max, std::abs(e));
    ++count;
  };
  for (const SurfaceSample& s : sample_surface(target, surface_samples))
    add(signed_distance(core, s.point) - dilation_radius);
  for (const SurfaceSample& c : sample_surface(core, surface_samples))
    add(signed_distance(target, c.point + dilation_radius * c.normal));
  return {max, std::sqrt(sum2 / std::max<std::size_t>(count, 1))};
}

SpheroMetaball make_sphero_metaball(const Metaball& target, double dilation_radius,
                                    int surface_samples) {
  // Each control point alone carves a ball of radius √k_i; the offset must leave something.
  double inscribed = 0.0;
  for (std::size_t i = 0; i < target.size(); ++i)
    inscribed = std::max(inscribed, -signed_distance(target, target.centre(i) + Vec3(1e-9, 0, 0)));
  if (!(dilation_radius > 0.0 && dilation_radius < 0.9 * inscribed))
    throw InputError("dilation_radius", format_number(dilation_radius),
                     "(0, " + format_number(0.9 * inscribed) + ") for this shape");
  std::vector<Vec3> offset;
  for (const SurfaceSample& s : sample_surface(target, surface_samples))
    offset.push_back(s.point - dilation_radius * s.normal);
  // Start: the target's skeleton with weights shrunk like a sphere's, (√k − R_s)².
  std::vector<double> k0 = target.weights();
  for (double& k : k0)
    k = std::pow(std::max(std::sqrt(k) - dilation_radius, 0.1 * std::sqrt(k)), 2);
  Metaball core(target.centres(), k0);
  core = fit_weights_nnls(core, offset);
  FitOptions opt;
  opt.max_iterations = 40;
  fit_metaball(core, offset, opt);
  SpheroMetaball out;
  out.core = core;
  out.dilation_radius = dilation_radius;
  const SpheroDeviation dev = sphero_deviation(target, core, dilation_radius, surface_samples);
  out.max_deviation = dev.max;
  out.rms_deviation = dev.rms;
  return out;
}

}  // namespace rwmi
