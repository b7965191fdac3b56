#pragma once
// Mass properties of a metaball solid {f >= 1} for a uniform density: volume, centroid, inertia
// tensor about the centroid and its principal axes.
//
// Method: rays from the shape's bounding centre o over the unit sphere (Gauss–Legendre in
// cos θ × uniform in φ). Along each ray f is sampled on `radial_samples` points and every
// sign change of f − 1 is refined by safeguarded Newton to |f − 1| < 1e-12, which gives the
// inside intervals [r_a, r_b] exactly; the radial integrals are then analytic:
//   V   = ∫dΩ Σ (r_b³ − r_a³)/3,   ∫(x−o) dV = ∫dΩ u Σ (r_b⁴ − r_a⁴)/4,
//   ∫(x−o)(x−o)ᵀ dV = ∫dΩ u uᵀ Σ (r_b⁵ − r_a⁵)/5.
// For shapes star-shaped about o the angular integrands are smooth and the quadrature
// converges spectrally (1e-10 at the default resolution for the test shapes); rays tangent
// to a non-star-shaped surface give an integrable kink and ~1e-5 relative error.
#include "solver/common/pose.hpp"
#include "solver/common/vec.hpp"
#include "solver/shape/metaball.hpp"

namespace rwmi {

struct MassIntegrationOptions {
  int polar = 64;            // Gauss–Legendre nodes in cos θ
  int azimuth = 128;         // uniform nodes in φ
  int radial_samples = 192;  // samples per ray used to find sign changes of f − 1
};

struct MassProperties {
  double density = 1.0;
  double volume = 0.0;
  double mass = 0.0;
  Vec3 centroid = Vec3::Zero();            // body frame
  Mat3 inertia = Mat3::Zero();             // about the centroid, body axes, mass-weighted
  Vec3 principal_moments = Vec3::Zero();   // ascending
  Mat3 principal_axes = Mat3::Identity();  // columns, right-handed: inertia = A diag(I) Aᵀ
  double equivalent_radius() const;        // radius of the sphere with the same volume
};

MassProperties compute_mass_properties(const Metaball& shape, double density = 1.0,
                                       const MassIntegrationOptions& options = {});

// A shape re-expressed in its principal frame (origin at the centroid, axes = principal
// axes), as rigid bodies want it. `principal_to_input` maps principal-frame points back to the
// input frame: x_input = principal_to_input.to_world(x_principal).
struct PrincipalShape {
  Metaball shape;
  MassProperties properties;  // of `shape` (centroid 0, diagonal inertia)
  Pose principal_to_input;
};
PrincipalShape to_principal_frame(const Metaball& shape, double density = 1.0,
                                  const MassIntegrationOptions& options = {});

// A copy scaled so that its volume equals that of a sphere of radius `radius`.
Metaball scaled_to_equivalent_radius(const Metaball& shape, double radius,
                                     const MassIntegrationOptions& options = {});

}  // namespace rwmi
