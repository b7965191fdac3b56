#pragma once
// Contact force law (paper §2.2): linear spring-dashpot normal force
//   F_n = k_n delta - eta_n (v_rel . n)                           (text above Eq. 5)
// and a tangential spring xi with per-pair history, capped by Coulomb friction (Eq. 5):
//   F_t0 = -k_t xi - eta_t v_t,  |F_t| = min(mu_s F_n, |F_t0|),
// plus an optional constant rolling-resistance torque -mu_r R_eff F_n omega_rel/|omega_rel|.
// Here v_rel is the velocity of body 1 relative to body 0 at the contact point and n points
// from body 0 to body 1; the returned force acts on body 1 (body 0 gets the opposite).
//
// Damping from the coefficient of restitution e: for the linear spring-dashpot with effective
// mass m, eta = 2 zeta sqrt(m k), zeta = -ln e / sqrt(pi^2 + ln^2 e), which gives exactly
// e = exp(-zeta pi / sqrt(1 - zeta^2)) for a contact that ends when delta returns to zero (the
// force is not clipped to be repulsive, as in the paper's formula, so the relation is exact).
#include <string>
#include <vector>

#include "solver/common/vec.hpp"

namespace rwmi::dem {

struct Material {
  double density = 2650.0;                        // [kg/m^3]
  double normal_stiffness = 1e4;                  // k_n [N/m]
  double tangential_stiffness_ratio = 2.0 / 7.0;  // k_t / k_n
  double restitution = 0.5;                       // e in (0, 1]
  double friction = 0.5;                          // mu_s >= 0
  double rolling_friction = 0.0;                  // mu_r >= 0 (dimensionless)
};

// Throws rwmi::InputError naming key_prefix + ".<field>" for out-of-range values.
void validate_material(const Material& m, const std::string& key_prefix);

struct PairLaw {
  double kn = 0.0, kt = 0.0;
  double zeta = 0.0;  // damping ratio, from the restitution
  double friction = 0.0, rolling_friction = 0.0;
};

double damping_ratio_from_restitution(double e);
double restitution_from_damping_ratio(double zeta);

// Pair parameters: arithmetic means of the two materials' k_n, k_t/k_n, e, mu, mu_r.
PairLaw combine(const Material& a, const Material& b);

struct ContactKinematics {
  Vec3 normal = Vec3::UnitZ();                    // from body 0 to body 1
  double overlap = 0.0;                           // delta > 0
  Vec3 relative_velocity = Vec3::Zero();          // of body 1 w.r.t. body 0 at the contact point
  Vec3 relative_angular_velocity = Vec3::Zero();  // omega_1 - omega_0 (world)
  double effective_mass = 1.0;                    // m0 m1 / (m0 + m1)
  double effective_radius = 1.0;                  // for rolling resistance
  double dt = 0.0;                                // time step (tangential spring increment)
};

struct ContactResult {
  Vec3 force = Vec3::Zero();           // on body 1, at the contact point
  Vec3 rolling_torque = Vec3::Zero();  // on body 1 (body 0: the opposite)
  double normal_force = 0.0;           // F_n (signed)
  bool sliding = false;
};

// Updates the tangential spring `spring` (world vector, kept in the tangent plane).
ContactResult contact_force(const PairLaw& law, const ContactKinematics& k, Vec3& spring);

}  // namespace rwmi::dem
