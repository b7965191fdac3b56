#pragma once
// ContactShape from the shape module's metaball (solver/shape/metaball.hpp, sphero_metaball.hpp,
// mass_properties.hpp): the target shape is moved to its principal frame, its sphero-metaball
// core fitted for the dilation radius R_s, and its volume and inertia (per unit density)
// computed on the target {f >= 1}.
#include <string>

#include "solver/dem/contact_shape.hpp"
#include "solver/shape/metaball.hpp"

namespace rwmi::dem {

// dilation_radius = R_s [same length unit as the shape]. Throws InputError when the fitted core,
// dilated, deviates from the target by more than 0.1 R_eq (R_s too large for the shape).
ContactShape contact_shape_from_metaball(const Metaball& target, double dilation_radius);

// Reads a shape file (solver/shape/shape_file.hpp), scales it so that its volume-equivalent radius
// is `equivalent_radius` (<= 0 keeps the file's size) and uses R_s = dilation_fraction x the
// equivalent radius.
ContactShape contact_shape_from_file(const std::string& path, double equivalent_radius,
                                     double dilation_fraction);

}  // namespace rwmi::dem
