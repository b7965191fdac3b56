#pragma once
// Sphero-metaball form for contacts (refs 27, 29; paper §2.2 before Eq. 6): the particle
// {f = 1} is represented as a core metaball {f_c >= 1} dilated by a sphere of radius R_s,
// i.e. the set of points within R_s of the core. Contacts find the closest points of cores
// (Eqs. 6–9) and subtract R_s.
//
// How the core is derived (docs/shapes.md): the core surface must be the inward offset of the
// target surface by R_s, because dilating an inward offset by R_s gives the target back
// wherever every convex curvature radius of the target is >= R_s (morphological opening). So
// we sample the target surface s_j with outward normals n_j, form y_j = s_j − R_s n_j, and fit
// the core to pass through the y_j: first the weights of the target's own control points by
// non-negative least squares of f_c(y_j) = 1 (a "zoomed" internal metaball: same skeleton,
// smaller weights), then positions and weights together by Levenberg–Marquardt on the
// distance residual (f_c − 1)/|∇f_c|. The achieved deviation is measured both ways:
//   target → dilated:  | dist(s_j, core) − R_s |  over target samples,
//   dilated → target:  | dist(c_j + R_s m_j, target) |  over core samples c_j, normals m_j.
#include "solver/shape/metaball.hpp"

namespace rwmi {

struct SpheroMetaball {
  Metaball core;
  double dilation_radius = 0.0;  // R_s
  double max_deviation = 0.0;    // max distance between the dilated core and the target, both ways
  double rms_deviation = 0.0;
};

// Throws InputError when R_s is not in (0, 0.9 × the target's smallest inscribed radius
// around its control points) (the offset would be empty there).
SpheroMetaball make_sphero_metaball(const Metaball& target, double dilation_radius,
                                    int surface_samples = 1500);

// Deviation between the dilated core and the target surface (both ways), as defined above.
struct SpheroDeviation {
  double max = 0.0;
  double rms = 0.0;
};
SpheroDeviation sphero_deviation(const Metaball& target, const Metaball& core,
                                 double dilation_radius, int surface_samples = 1500);

}  // namespace rwmi
