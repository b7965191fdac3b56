#pragma once
// Run-time configuration of the D3Q19 lattice Boltzmann solver, in SI units, with validation
// (clear InputError naming the scene key) and the derived lattice numbers printed at start.
#include <array>
#include <string>
#include <vector>

#include "solver/common/domain_faces.hpp"
#include "solver/common/units.hpp"
#include "solver/common/vec.hpp"

namespace rwmi::lbm {

// Collision operators. BGK (paper Eqs. 12-13) is the reference; TRT relaxes the symmetric and
// antisymmetric parts separately (magic parameter Lambda); "regularized" (Latt & Chopard 2006)
// projects the non-equilibrium part on its hydrodynamic (second-order Hermite) component before
// relaxing it, i.e. every ghost moment is reset to equilibrium each step: the most dissipative
// choice for the non-hydrodynamic modes, which is what keeps tau -> 1/2 runs stable.
enum class Collision { kBgk, kTrt, kRegularized };
enum class Precision { kFloat, kDouble };
enum class Streaming { kFast, kReference };  // AA in-place pattern | readable two-lattice
// What the fluid does at a domain face (solver/common/domain_faces.hpp numbers the faces).
// kBlock is not a scene value: the side of a rank's block that faces another block in a
// distributed run (solver/common/block_decomposition.hpp). It has no links; the kernels stream
// across it on the block's torus and the halo exchange (LbmSolver::set_population_exchange)
// makes the two halo layers there hold the neighbour's nodes.
enum class BoundaryKind {
  kPeriodic,
  kNoSlip,
  kMovingWall,
  kVelocityInlet,
  kPressureOutlet,
  kBlock
};

// The scene keys of the faces, x_min .. z_max (the one table of domain_faces.hpp).
inline constexpr const auto& kFaceNames = kFaceKeys;

struct FaceCondition {
  BoundaryKind kind = BoundaryKind::kPeriodic;
  Vec3 velocity = Vec3::Zero();  // m/s: wall velocity (moving_wall) or inflow (velocity_inlet)
  double pressure = 0.0;         // Pa, gauge pressure relative to rho*cs^2 (pressure_outlet)
};

struct LbmConfig {
  std::array<int, 3> cells = {16, 16, 16};  // lattice nodes per axis
  Units units;                              // dx [m], dt [s], rho = fluid density [kg/m^3]
  double viscosity = 1e-6;                  // kinematic viscosity [m^2/s]
  Collision collision = Collision::kBgk;
  double trt_magic = 3.0 / 16.0;  // TRT Lambda = (tau+ - 1/2)(tau- - 1/2)
  double smagorinsky = 0.0;       // Smagorinsky constant C_s (0 = off)
  Precision precision = Precision::kDouble;
  Streaming streaming = Streaming::kFast;
  Vec3 body_acceleration = Vec3::Zero();        // m/s^2, applied as force density rho*g (Guo)
  Vec3 initial_velocity = Vec3::Zero();         // m/s
  std::array<FaceCondition, kFaceCount> faces;  // by Face
  double mach_limit = 0.5;                      // run-time guard: stop when |u|/cs exceeds this
  double expected_velocity = 0.0;  // m/s, largest velocity expected; 0 = estimate from input

  // Throws rwmi::InputError naming the scene key, the value and the valid range.
  void validate() const;
  // Non-fatal advice (accuracy, marginal stability), each with its remedy.
  std::vector<std::string> warnings() const;

  double lattice_viscosity() const { return units.viscosity_to_lattice(viscosity); }
  double tau() const { return 3.0 * lattice_viscosity() + 0.5; }
  double expected_lattice_velocity() const;  // from expected_velocity or boundaries/force
  double mach() const;                       // expected_lattice_velocity / cs
  double grid_reynolds() const;              // u_max dx / nu
  bool periodic(int axis) const { return faces[2 * axis].kind == BoundaryKind::kPeriodic; }
  // Whether crossing face f needs a link (a wall, an inlet or an outlet).
  bool has_links(int face) const {
    return faces[face].kind != BoundaryKind::kPeriodic && faces[face].kind != BoundaryKind::kBlock;
  }
  // A rank's block of a larger lattice: the global index of node 0 (messages name global
  // cells); {0, 0, 0} for the whole lattice.
  std::array<int, 3> node_offset = {0, 0, 0};
  // Multi-line summary: tau, lattice viscosity, largest lattice velocity, Mach, grid Re.
  std::string describe() const;
};

// Largest lattice velocity that the operator keeps stable at relaxation time tau: the value
// measured on a 3D Taylor-Green vortex (docs/lbm.md) times a safety factor of 0.5; used for
// the pre-run stability check.
double stable_lattice_velocity(Collision collision, double tau);

// dt [s] that gives the target Mach number for the largest velocity u_max [m/s] on spacing dx.
double dt_for_mach(double dx, double u_max, double mach);

// Parsers for scene strings; throw InputError(key, value, valid values).
Collision parse_collision(const std::string& key, const std::string& value);
Precision parse_precision(const std::string& key, const std::string& value);
BoundaryKind parse_boundary_kind(const std::string& key, const std::string& value);
std::string to_string(Collision c);
std::string to_string(Precision p);
std::string to_string(BoundaryKind k);

}  // namespace rwmi::lbm
