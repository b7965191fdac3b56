#include "solver/lbm/lbm_config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "solver/common/error.hpp"
#include "solver/lbm/d3q19.hpp"

namespace rwmi::lbm {
namespace {

std::string face_key(int face) {
  return std::string("fluid.boundaries.") + kFaceNames[face];
}

std::string vec_string(const Vec3& v) {
  return "[" + format_number(v.x()) + ", " + format_number(v.y()) + ", " + format_number(v.z()) +
         "]";
}

bool finite(const Vec3& v) {
  return v.allFinite();
}

// Stable-velocity table: tau and the largest stable lattice velocity for each operator,
// measured with the full-tier stability map (3D Taylor-Green vortex, float storage, 32^3,
// 1000 steps; docs/lbm.md). 0.5 is the largest velocity the map tries.
struct StabilityRow {
  double tau, bgk, trt, regularized;
};
constexpr StabilityRow kStability[] = {{0.5001, 0.0285, 0.0235, 0.083},
                                       {0.5005, 0.0346, 0.0259, 0.106},
                                       {0.501, 0.042, 0.0285, 0.180},
                                       {0.505, 0.156, 0.0717, 0.339},
                                       {0.51, 0.279, 0.135, 0.476},
                                       {0.55, 0.5, 0.476, 0.5},
                                       {0.6, 0.5, 0.5, 0.5},
                                       {2.0, 0.5, 0.5, 0.5}};
// The map is measured on small, smooth flows; production flows (walls, particles, larger
// grid Reynolds numbers) are less forgiving, so validation keeps this safety factor.
constexpr double kStabilitySafety = 0.5;

double column(const StabilityRow& r, Collision c) {
  switch (c) {
    case Collision::kBgk:
      return r.bgk;
    case Collision::kTrt:
      return r.trt;
    default:
      return r.regularized;
  }
}

}  // namespace

double stable_lattice_velocity(Collision collision, double tau) {
  constexpr int n = sizeof(kStability) / sizeof(kStability[0]);
  if (tau <= kStability[0].tau) return kStabilitySafety * column(kStability[0], collision);
  for (int r = 1; r < n; ++r) {
    if (tau <= kStability[r].tau) {  // log-linear in (tau - 1/2)
      const double a = std::log(kStability[r - 1].tau - 0.5), b = std::log(kStability[r].tau - 0.5);
      const double s = (std::log(tau - 0.5) - a) / (b - a);
      return kStabilitySafety * (column(kStability[r - 1], collision) * (1 - s) +
                                 column(kStability[r], collision) * s);
    }
  }
  return kStabilitySafety * column(kStability[n - 1], collision);
}

double dt_for_mach(double dx, double u_max, double mach) {
  return mach * std::sqrt(kCs2) * dx / u_max;
}

double LbmConfig::expected_lattice_velocity() const {
  if (expected_velocity > 0) return units.velocity_to_lattice(expected_velocity);
  double u = initial_velocity.norm();
  for (const auto& f : faces)
    if (f.kind == BoundaryKind::kMovingWall || f.kind == BoundaryKind::kVelocityInlet)
      u = std::max(u, f.velocity.norm());
  double u_lb = units.velocity_to_lattice(u);
  // Body-force driven channel: Poiseuille centre-line velocity g H^2 / (8 nu) over the
  // narrowest wall-bounded width H.
  const double g = units.acceleration_to_lattice(body_acceleration.norm());
  if (g > 0) {
    double h = 0;
    for (int a = 0; a < 3; ++a)
      if (!periodic(a)) h = (h == 0) ? cells[a] : std::min<double>(h, cells[a]);
    if (h > 0) u_lb = std::max(u_lb, g * h * h / (8 * lattice_viscosity()));
  }
  return u_lb;
}

double LbmConfig::mach() const {
  return expected_lattice_velocity() / std::sqrt(kCs2);
}
double LbmConfig::grid_reynolds() const {
  return expected_lattice_velocity() / lattice_viscosity();
}

namespace {

// The changes that the stability table says would work: other operators stable at this tau
// for u, and the largest dt / 2^k at which this operator is (u and tau - 1/2 both scale with
// dt: u = U dt/dx, tau - 1/2 = 3 nu dt/dx^2).
std::string stability_remedies(Collision collision, double dt, double u, double t) {
  std::vector<std::string> remedies;
  for (Collision c : {Collision::kBgk, Collision::kTrt, Collision::kRegularized})
    if (c != collision && u <= stable_lattice_velocity(c, t))
      remedies.push_back("numerics.collision = \"" + to_string(c) + "\"");
  for (int k = 1; k <= 20; ++k) {
    const double s = std::ldexp(1.0, -k);
    if (u * s <= stable_lattice_velocity(collision, 0.5 + (t - 0.5) * s)) {
      remedies.push_back("numerics.dt <= " + format_number(dt * s) + " s");
      break;
    }
  }
  if (remedies.empty())
    return "no operator of the stability table is stable here: lower the velocity or raise "
           "fluid.viscosity";
  std::string text = "remedy: ";
  for (std::size_t i = 0; i < remedies.size(); ++i)
    text += (i == 0 ? "" : i + 1 == remedies.size() ? " or " : ", ") + remedies[i];
  return text;
}

}  // namespace

void LbmConfig::validate() const {
  for (int a = 0; a < 3; ++a)
    if (cells[a] < 1 || cells[a] > 1 << 14)
      throw InputError("domain.cells", std::to_string(cells[a]), "1 to 16384 nodes per axis");
  if (!(units.dx > 0) || !std::isfinite(units.dx))
    throw InputError("numerics.dx", format_number(units.dx), "> 0 m");
  if (!(units.dt > 0) || !std::isfinite(units.dt))
    throw InputError("numerics.dt", format_number(units.dt), "> 0 s");
  if (!(units.rho > 0) || !std::isfinite(units.rho))
    throw InputError("fluid.density", format_number(units.rho), "> 0 kg/m^3");
  if (!(viscosity > 0) || !std::isfinite(viscosity))
    throw InputError("fluid.viscosity", format_number(viscosity), "> 0 m^2/s");
  const double t = tau();
  if (t > 10)
    throw InputError("fluid.viscosity", format_number(viscosity),
                     "tau = 3 nu dt/dx^2 + 1/2 <= 10 (now " + format_number(t) +
                         "); reduce numerics.dt or refine numerics.dx");
  if (!(trt_magic > 0) || trt_magic > 10)
    throw InputError("numerics.trt_magic", format_number(trt_magic), "0 < Lambda <= 10 (3/16)");
  if (!(smagorinsky >= 0) || smagorinsky > 1)
    throw InputError("numerics.smagorinsky", format_number(smagorinsky), "0 (off) to 1");
  if (!(mach_limit > 0) || mach_limit > 2)
    throw InputError("numerics.mach_limit", format_number(mach_limit), "0 < limit <= 2");
  if (!(expected_velocity >= 0))
    throw InputError("fluid.expected_velocity", format_number(expected_velocity), ">= 0 m/s");
  if (!finite(body_acceleration))
    throw InputError("fluid.body_force", vec_string(body_acceleration), "finite m/s^2");
  if (!finite(initial_velocity))
    throw InputError("fluid.initial_velocity", vec_string(initial_velocity), "finite m/s");
  for (int a = 0; a < 3; ++a) {
    const bool lo = faces[2 * a].kind == BoundaryKind::kPeriodic;
    const bool hi = faces[2 * a + 1].kind == BoundaryKind::kPeriodic;
    const bool block =
        faces[2 * a].kind == BoundaryKind::kBlock || faces[2 * a + 1].kind == BoundaryKind::kBlock;
    if (lo != hi && !block)
      throw InputError(face_key(2 * a + (lo ? 1 : 0)) + ".kind",
                       to_string(faces[2 * a + (lo ? 1 : 0)].kind),
                       "periodic, because the opposite face is periodic");
  }
  for (int f = 0; f < 6; ++f) {
    const FaceCondition& b = faces[f];
    if (!finite(b.velocity))
      throw InputError(face_key(f) + ".velocity", vec_string(b.velocity), "finite m/s");
    if (b.kind == BoundaryKind::kMovingWall && b.velocity[f / 2] != 0)
      throw InputError(face_key(f) + ".velocity", vec_string(b.velocity),
                       "tangential to the wall (component " + std::to_string(f / 2) + " = 0)");
    if (!std::isfinite(b.pressure))
      throw InputError(face_key(f) + ".pressure", format_number(b.pressure), "finite Pa");
    const double p_lb = b.pressure / units.pressure_to_si(1.0);
    if (b.kind == BoundaryKind::kPressureOutlet && std::abs(p_lb) > 0.1 * kCs2)
      throw InputError(
          face_key(f) + ".pressure", format_number(b.pressure),
          "|p| < 0.1 rho cs^2 = " + format_number(0.1 * kCs2 * units.pressure_to_si(1)) +
              " Pa (density change under 10%)");
  }
  const double ma = mach();
  if (ma > mach_limit)
    throw InputError("numerics.dt", format_number(units.dt),
                     "a dt for which the expected Mach number " + format_number(ma) +
                         " is below numerics.mach_limit = " + format_number(mach_limit) +
                         " (Mach scales with dt/dx); e.g. numerics.dt = " +
                         format_number(units.dt * 0.1 / ma) + " s gives Mach 0.1");
  const double u = expected_lattice_velocity(), u_stable = stable_lattice_velocity(collision, t);
  if (u > u_stable)
    throw InputError(
        "numerics.collision", to_string(collision),
        "an operator stable at tau = " + format_number(t) + " for the expected lattice velocity " +
            format_number(u) + " (" + to_string(collision) + " is stable only up to about " +
            format_number(u_stable) + "); " + stability_remedies(collision, units.dt, u, t));
}

std::vector<std::string> LbmConfig::warnings() const {
  std::vector<std::string> out;
  const double ma = mach(), t = tau(), u = expected_lattice_velocity();
  if (ma > 0.1 && ma <= mach_limit)
    out.push_back("Mach " + format_number(ma) +
                  " > 0.1: compressibility errors of order Mach^2; reduce numerics.dt");
  if (u > 0.7 * stable_lattice_velocity(collision, t))
    out.push_back("expected lattice velocity " + format_number(u) +
                  " is within 30% of the stability limit of " + to_string(collision) +
                  " at tau = " + format_number(t) +
                  "; consider numerics.collision = \"regularized\" or a smaller numerics.dt");
  if (collision == Collision::kBgk && t < 0.55)
    out.push_back("BGK at tau = " + format_number(t) +
                  " < 0.55 is marginally stable; \"trt\" or \"regularized\" are safer");
  return out;
}

std::string LbmConfig::describe() const {
  std::ostringstream s;
  const double nu = lattice_viscosity(), u = expected_lattice_velocity();
  s << "lbm: D3Q19 " << cells[0] << " x " << cells[1] << " x " << cells[2] << ", "
    << to_string(collision) << ", " << to_string(precision) << ", "
    << (streaming == Streaming::kFast ? "AA in-place streaming" : "two-lattice reference") << "\n  "
    << units.describe() << "\n  tau = " << format_number(tau())
    << ", lattice viscosity = " << format_number(nu)
    << ", largest lattice velocity expected = " << format_number(u)
    << ", Mach = " << format_number(mach())
    << ", grid Reynolds number = " << format_number(grid_reynolds());
  if (collision == Collision::kTrt) s << ", TRT Lambda = " << format_number(trt_magic);
  if (smagorinsky > 0) s << ", Smagorinsky C = " << format_number(smagorinsky);
  s << "\n  stable lattice velocity of " << to_string(collision) << " at this tau: about "
    << format_number(stable_lattice_velocity(collision, tau()));
  return s.str();
}

Collision parse_collision(const std::string& key, const std::string& value) {
  if (value == "bgk") return Collision::kBgk;
  if (value == "trt") return Collision::kTrt;
  if (value == "regularized") return Collision::kRegularized;
  throw InputError(key, "\"" + value + "\"", "\"bgk\", \"trt\" or \"regularized\"");
}

Precision parse_precision(const std::string& key, const std::string& value) {
  if (value == "float") return Precision::kFloat;
  if (value == "double") return Precision::kDouble;
  throw InputError(key, "\"" + value + "\"", "\"float\" or \"double\"");
}

BoundaryKind parse_boundary_kind(const std::string& key, const std::string& value) {
  for (BoundaryKind k : {BoundaryKind::kPeriodic, BoundaryKind::kNoSlip, BoundaryKind::kMovingWall,
                         BoundaryKind::kVelocityInlet, BoundaryKind::kPressureOutlet})
    if (value == to_string(k)) return k;
  throw InputError(key, "\"" + value + "\"",
                   "\"periodic\", \"no_slip\", \"moving_wall\", \"velocity_inlet\" or "
                   "\"pressure_outlet\"");
}

std::string to_string(Collision c) {
  switch (c) {
    case Collision::kBgk:
      return "bgk";
    case Collision::kTrt:
      return "trt";
    default:
      return "regularized";
  }
}

std::string to_string(Precision p) {
  return p == Precision::kFloat ? "float" : "double";
}

std::string to_string(BoundaryKind k) {
  switch (k) {
    case BoundaryKind::kPeriodic:
      return "periodic";
    case BoundaryKind::kNoSlip:
      return "no_slip";
    case BoundaryKind::kMovingWall:
      return "moving_wall";
    case BoundaryKind::kVelocityInlet:
      return "velocity_inlet";
    case BoundaryKind::kBlock:
      return "block";
    default:
      return "pressure_outlet";
  }
}

}  // namespace rwmi::lbm
