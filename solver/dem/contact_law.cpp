#include "solver/dem/contact_law.hpp"

#include <cmath>

#include "solver/common/error.hpp"

namespace rwmi::dem {

void validate_material(const Material& m, const std::string& p) {
  auto require = [&](bool ok, const char* field, double value, const char* valid) {
    if (!ok) throw InputError(p + "." + field, format_number(value), valid);
  };
  require(m.density > 0.0 && std::isfinite(m.density), "density", m.density, "> 0 kg/m^3");
  require(m.normal_stiffness > 0.0 && std::isfinite(m.normal_stiffness), "normal_stiffness",
          m.normal_stiffness, "> 0 N/m");
  require(m.tangential_stiffness_ratio >= 0.0 && m.tangential_stiffness_ratio <= 10.0,
          "tangential_stiffness_ratio", m.tangential_stiffness_ratio, "[0, 10]");
  require(m.restitution > 0.0 && m.restitution <= 1.0, "restitution", m.restitution, "(0, 1]");
  require(m.friction >= 0.0 && std::isfinite(m.friction), "friction", m.friction, ">= 0");
  require(m.rolling_friction >= 0.0 && std::isfinite(m.rolling_friction), "rolling_friction",
          m.rolling_friction, ">= 0");
}

double damping_ratio_from_restitution(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(M_PI * M_PI + l * l);
}

double restitution_from_damping_ratio(double zeta) {
  return std::exp(-zeta * M_PI / std::sqrt(1.0 - zeta * zeta));
}

PairLaw combine(const Material& a, const Material& b) {
  PairLaw law;
  law.kn = 0.5 * (a.normal_stiffness + b.normal_stiffness);
  law.kt = law.kn * 0.5 * (a.tangential_stiffness_ratio + b.tangential_stiffness_ratio);
  law.zeta = damping_ratio_from_restitution(0.5 * (a.restitution + b.restitution));
  law.friction = 0.5 * (a.friction + b.friction);
  law.rolling_friction = 0.5 * (a.rolling_friction + b.rolling_friction);
  return law;
}

ContactResult contact_force(const PairLaw& law, const ContactKinematics& k, Vec3& spring) {
  ContactResult out;
  const Vec3& n = k.normal;
  const double vn = k.relative_velocity.dot(n);
  const Vec3 vt = k.relative_velocity - vn * n;
  const double eta_n = 2.0 * law.zeta * std::sqrt(k.effective_mass * law.kn);
  const double eta_t = 2.0 * law.zeta * std::sqrt(k.effective_mass * law.kt);
  out.normal_force = law.kn * k.overlap - eta_n * vn;
  // Keep the spring in the current tangent plane with its length (the pair may have rotated).
  const double length = spring.norm();
  spring -= spring.dot(n) * n;
  const double new_length = spring.norm();
  if (new_length > 0.0) spring *= length / new_length;
  spring += k.dt * vt;
  Vec3 ft = -law.kt * spring - eta_t * vt;
  const double cap = law.friction * std::max(out.normal_force, 0.0);  // Eq. 5
  const double ft_norm = ft.norm();
  if (ft_norm > cap) {
    ft *= (ft_norm > 0.0 ? cap / ft_norm : 0.0);
    out.sliding = true;
    // The spring stretched to what the capped force needs.
    spring = law.kt > 0.0 ? Vec3(-(ft + eta_t * vt) / law.kt) : Vec3::Zero();
  }
  out.force = out.normal_force * n + ft;
  if (law.rolling_friction > 0.0) {
    const double w = k.relative_angular_velocity.norm();
    if (w > 0.0)
      out.rolling_torque =
          -(law.rolling_friction * k.effective_radius * std::max(out.normal_force, 0.0) / w) *
          k.relative_angular_velocity;
  }
  return out;
}

}  // namespace rwmi::dem
