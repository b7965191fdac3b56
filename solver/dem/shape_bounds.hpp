#pragma once
// A tight bounding radius for a sphero-metaball. finish_contact_shape's bound
// max_i |x_i| + sqrt(n k_i) + R_s is rigorous but loose for cores of many points (the n in it):
// for the 27-point bunny core (the former particle D) it is 16.8 mm where the particle reaches
// 14.5 mm. The broad phase, the clearance budget and the critical time step all scale with it,
// so a loose bound costs candidate pairs, pour space and DEM steps.
//
// The sampled bound: along `rays` directions (a Fibonacci sphere) the outermost crossing of
// the core surface f = 1 is found (samples from the rigorous bound inwards, then bisection),
// the largest is enlarged by `margin` (relative, covering features between rays: at 8192 rays
// the angular spacing is 0.04 rad) and R_s is added. The result never exceeds the rigorous one.
#include "solver/dem/contact_shape.hpp"

namespace rwmi::dem {

// Largest |x| of the core surface along `rays` directions (principal frame, about the origin).
double sampled_core_extent(const ContactShape& shape, int rays = 8192);

// bounding_radius = min(rigorous, (1 + margin) sampled_core_extent + R_s).
void tighten_bounding_radius(ContactShape& shape, double margin = 0.02, int rays = 8192);

}  // namespace rwmi::dem
