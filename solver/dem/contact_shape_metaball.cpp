#include "solver/dem/contact_shape_metaball.hpp"

#include <algorithm>

#include "solver/shape/mass_properties.hpp"
#include "solver/shape/shape_file.hpp"
#include "solver/shape/sphero_metaball.hpp"

namespace rwmi::dem {

ContactShape contact_shape_from_metaball(const Metaball& target, double dilation_radius) {
  const PrincipalShape principal = to_principal_frame(target, 1.0);
  const SpheroMetaball sphero = make_sphero_metaball(principal.shape, dilation_radius);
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
