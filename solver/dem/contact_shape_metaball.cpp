#include "solver/dem/contact_shape_metaball.hpp"

#include <algorithm>

#include "solver/common/error.hpp"
#include "solver/shape/mass_properties.hpp"
#include "solver/shape/shape_file.hpp"
#include "solver/shape/sphero_metaball.hpp"

namespace rwmi::dem {
namespace {

// The contact shape is the dilated core; where the core fit fails (R_s too large for the
// shape's thin parts: its control points' balls are eroded away, and the fit grows voids or a
// detached blob) the DEM would collide a different body. Particle D at R_s = 0.2 R_eq: max
// deviation 1.2 R_eq (a blob 2.5 R_eq out); at 0.1 R_eq: 0.04 R_eq; A-C at 0.2 R_eq: <= 0.015 R_eq.
constexpr double kMaxCoreDeviation = 0.1;  // of the equivalent radius

void require_core_fit(const SpheroMetaball& sphero, double equivalent_radius) {
  if (sphero.max_deviation <= kMaxCoreDeviation * equivalent_radius) return;
  throw InputError("dilation radius R_s", format_number(sphero.dilation_radius),
                   "a radius whose sphero-metaball core reproduces the shape within " +
                       format_number(kMaxCoreDeviation) +
                       " R_eq = " + format_number(kMaxCoreDeviation * equivalent_radius) +
                       " (at this R_s it deviates by " + format_number(sphero.max_deviation) +
                       "); lower particles.dilation_fraction (particle D: 0.1)");
}

}  // namespace

ContactShape contact_shape_from_metaball(const Metaball& target, double dilation_radius) {
  const PrincipalShape principal = to_principal_frame(target, 1.0);
  const SpheroMetaball sphero = make_sphero_metaball(principal.shape, dilation_radius);
  require_core_fit(sphero, principal.properties.equivalent_radius());
  ContactShape s;
  s.points = sphero.core.centres();
  s.weights = sphero.core.weights();
  s.dilation = sphero.dilation_radius;
  s.volume = principal.properties.volume;
  s.inertia_per_density = principal.properties.principal_moments;  // density 1
  const Pose input_to_principal = principal.principal_to_input.inverse();
  s.shape_to_principal = input_to_principal.orientation;
  s.shape_origin_in_principal = input_to_principal.position;
  finish_contact_shape(s);
  // The shape module's bound of the core is tighter than sqrt(n k_i).
  const double core_bound =
      sphero.core.bounding_centre().norm() + sphero.core.bounding_radius() + s.dilation;
  s.bounding_radius = std::min(s.bounding_radius, core_bound);
  return s;
}

ContactShape contact_shape_from_file(const std::string& path, double equivalent_radius,
                                     double dilation_fraction) {
  Metaball shape = read_shape_file(path).shape;
  if (equivalent_radius > 0.0) shape = scaled_to_equivalent_radius(shape, equivalent_radius);
  const double r = compute_mass_properties(shape).equivalent_radius();
  return contact_shape_from_metaball(shape, dilation_fraction * r);
}

}  // namespace rwmi::dem
