#pragma once
// A validated scene: the plain, SI-unit description of one simulation, read from a JSON scene
// file (scene_parser.hpp; the file format is documented in docs/scene.md). Every value here has
// passed validation: ranges, types, and consistency between sections.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "solver/common/vec.hpp"
#include "solver/coupling/bounce_back.hpp"
#include "solver/dem/contact_law.hpp"
#include "solver/dem/contact_shape.hpp"
#include "solver/dem/forces.hpp"
#include "solver/dem/wall.hpp"
#include "solver/lbm/lbm_config.hpp"
#include "solver/rwm/concentration.hpp"
#include "solver/rwm/solute_domain.hpp"
#include "solver/scene/render_settings.hpp"
#include "solver/shape/metaball.hpp"

namespace rwmi::scene {

struct DomainConfig {
  Vec3 min = Vec3::Zero();  // [m]
  Vec3 max = Vec3::Ones();  // [m]
  double dx = 1.0;          // lattice spacing [m]
  std::array<int, 3> cells = {1, 1, 1};
  // Face order x-, x+, y-, y+, z-, z+ (solver/rwm/solute_domain.hpp).
  std::array<FaceBoundary, 6> faces = {FaceBoundary::kPeriodic, FaceBoundary::kPeriodic,
                                       FaceBoundary::kPeriodic, FaceBoundary::kPeriodic,
                                       FaceBoundary::kPeriodic, FaceBoundary::kPeriodic};
  long long node_count() const { return static_cast<long long>(cells[0]) * cells[1] * cells[2]; }
  SoluteDomain solute_domain() const;  // the box and faces in rwm's form
};

// Prescribed flow fields, or the D3Q19 lattice Boltzmann solver (kLbm, solver/lbm).
enum class FlowModel { kZero, kConstant, kPoiseuille, kShear, kLbm };

struct FluidConfig {
  FlowModel model = FlowModel::kZero;
  Vec3 velocity = Vec3::Zero();  // constant: the velocity [m/s]
  // poiseuille: u_flow(s) = max_velocity * 4 s (H - s) / H^2 between walls on the two faces
  // normal to wall_axis (s measured from the low face, H the domain width along wall_axis).
  // shear: u_flow(s) = shear_rate * (s - centre), s along wall_axis, centre = mid-domain.
  int flow_axis = 0;
  int wall_axis = 2;
  double max_velocity = 0.0;  // [m/s]
  double shear_rate = 0.0;    // [1/s]
  // lbm: the solver's configuration (SI), validated; faces mapped from fluid.boundaries.
  lbm::LbmConfig lbm;
  // Fluid density for the buoyancy of metaball particles [kg/m^3]: fluid.density, default 0
  // (dry) for prescribed flows; the lbm density for lbm.
  double density = 0.0;
  double max_speed(const struct DomainConfig& domain) const;  // largest |u| in the domain [m/s]
};

enum class SourceKind { kPoint, kBox, kBand, kSphere, kFile };

struct SourceConfig {
  SourceKind kind = SourceKind::kPoint;
  long long count = 0;
  Vec3 position = Vec3::Zero();  // point: the position; sphere: the centre [m]
  Vec3 min = Vec3::Zero();       // box, and band after expansion to the domain [m]
  Vec3 max = Vec3::Zero();
  double radius = 0.0;          // sphere [m]
  int axis = 2;                 // band: normal axis
  double center = 0.0;          // band: centre along the axis [m]
  double thickness = 0.0;       // band: thickness [m]
  std::filesystem::path file;   // file: resolved path of the position file
  std::vector<Vec3> positions;  // file: the positions read from it (validated in the domain)
};

// The volume that divides m_s n_s in the concentration (solute.concentration_volume): the whole
// node cell, δx³ (paper Eq. 16), or its fluid part, (1 − ε_n) δx³ with ε_n the solid occupation
// fraction of the cell (solver/coupling/solid_fraction.hpp).
enum class ConcentrationVolume { kCell, kFluid };

struct SoluteConfig {
  bool enabled = false;            // false when the scene has no solute section / no sources
  double diffusion = 0.0;          // [m^2/s]
  double mass_per_particle = 0.0;  // [kg]
  double total_mass = 0.0;         // [kg]
  std::vector<SourceConfig> sources;
  std::uint64_t seed = 1;
  Binning binning = Binning::kNearestNode;
  ConcentrationVolume concentration_volume = ConcentrationVolume::kCell;
  long long particle_count() const;
};

// Metaball particles moved by the DEM (paper §2.2; docs/scene.md, "particles").
struct BodyShapeConfig {
  std::string name;
  std::filesystem::path file;      // resolved path of the shape file
  double equivalent_radius = 0.0;  // [m]
  Metaball shape;                  // scaled to equivalent_radius, shape-file frame [m]
  dem::ContactShape contact;       // sphero-metaball core, principal frame
};

struct BodyConfig {
  int shape = 0, material = 0;
  Vec3 position = Vec3::Zero();                                     // centre of mass [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // principal frame -> world
  Vec3 velocity = Vec3::Zero();                                     // [m/s]
  Vec3 angular_velocity = Vec3::Zero();                             // world frame [rad/s]
  bool fixed = false;
  bool driven = false;  // moves with velocity and angular_velocity forever (dem::BodyInit)
};

struct BodiesConfig {
  bool enabled = false;            // false without a particles section (no DEM)
  double dilation_fraction = 0.2;  // R_s / R_eq
  std::vector<BodyShapeConfig> shapes;
  std::vector<std::string> material_names;
  std::vector<dem::Material> materials;
  std::vector<BodyConfig> initial;    // explicit bodies, then the fills, in file order
  std::size_t explicit_count = 0;     // the first explicit_count of initial are particles.bodies
  dem::BodyForces forces;             // gravity, buoyancy (fluid.density), Eq. 37 oscillation
  std::vector<dem::PlaneWall> walls;  // particles.walls plus every non-periodic domain face
  double dem_dt = 0.0;                // DEM sub-step [s] (numerics.dem_dt)
  long long sub_steps = 1;            // numerics.dt / dem_dt
  double safety = 0.2;                // numerics.dem_safety
  double critical_dt = 0.0;           // critical DEM time step of the bodies [s]
  // numerics.dem_max_failed_solves: contact solves that may fail over the run (each treated as
  // no contact, counted in the summary) before the run stops with exit 3 naming the bodies.
  long long max_failed_solves = 0;
  // With fluid.model = "lbm": the bodies' moving-wall rule (numerics.bounce_back; "linear" by
  // default: the paper's "ibb" is unstable at its own tau = 0.5006, docs/fluid_particle.md).
  coupling::BounceBack bounce_back = coupling::BounceBack::kLinear;
  // With fluid.model = "lbm": numerics.hydro_force_average -- the DEM is given the mean of the
  // hydrodynamic force and torque of this lattice step and the last one (docs/fluid_particle.md).
  bool hydro_force_average = true;
};

// output.boundary_height: the paper's §3.2 boundary-height measurement (boundary_observer.hpp).
struct BoundaryHeightConfig {
  bool enabled = false;
  int camera_axis = 1;  // the side view looks along this horizontal axis (x or y)
  double level = 0.5;   // crossing level as a fraction of the layer's initial concentration
};

// output.dispersion: the paper's §4 measurement (dispersion_observer.hpp): profile_z.csv and
// dispersion.csv every `every_steps` steps or `every_time` seconds (default: the output steps).
struct DispersionConfig {
  bool enabled = false;
  long long every_steps = 0;
  double every_time = 0.0;         // [s]
  Vec3 direction = Vec3::UnitX();  // unit vector of the velocities of Eq. 39
};

// output.checkpoint: the whole state every N steps or every T of simulated time (and at the
// last step), keeping the newest `keep` (docs/outputs.md, "Checkpoints").
struct CheckpointConfig {
  bool enabled = false;
  long long every_steps = 0;
  double every_time = 0.0;  // [s]
  int keep = 2;
};

struct OutputConfig {
  std::filesystem::path dir = "out";
  long long every_steps = 0;  // > 0: every N steps
  double every_time = 0.0;    // > 0: every dt of simulated time [s]
  bool write_concentration = true;
  bool write_velocity = false;
  bool solute_cloud_enabled = true;
  long long solute_cloud_subsample = 0;  // 0 = all particles
  bool write_density = false;            // lbm only
  bool write_solid = false;              // lbm with particles: body id per node (or -1)
  // Metaball particles (scenes with a particles section): centres and surfaces as .vtp series.
  bool bodies_enabled = false;
  bool body_surfaces = true;
  int surface_cells = 16;  // surface mesh: samples across the longest side of each shape
  // bodies.csv (one row per body and written step): every N steps; 0 = at the output steps.
  long long bodies_every_steps = 0;
  // output.render: in-situ snapshots (off unless the section is present).
  bool render = false;
  RenderSettings render_settings;
  BoundaryHeightConfig boundary_height;
  DispersionConfig dispersion;
  CheckpointConfig checkpoint;
};

struct NumericsConfig {
  double dt = 1.0;        // [s]
  long long steps = 0;    // number of time steps
  double end_time = 0.0;  // steps * dt [s]
  int threads = 0;        // 0 = all cores
  // The random walk steps once every `solute_every` steps with dt_s = solute_every * dt
  // (Eq. 9 with its own time step); 1 = every step.
  long long solute_every = 1;
  double solute_dt() const { return static_cast<double>(solute_every) * dt; }
  // Distributed runs (mpirun -np N): blocks per axis of the lattice, their product N; all 0 =
  // chosen from N and the lattice shape (solver/common/block_decomposition.hpp).
  std::array<int, 3> blocks = {0, 0, 0};
  // Distributed runs split along y or z alone: the halo exchange overlapped with the even
  // kernel's interior rows (false: exchanged before it; the results are the same bits).
  bool overlap_halo = true;
};

struct Scene {
  DomainConfig domain;
  FluidConfig fluid;
  BodiesConfig bodies;  // the "particles" section: metaball bodies moved by the DEM
  SoluteConfig solute;
  OutputConfig output;
  NumericsConfig numerics;
  nlohmann::json source;  // the scene as read, after --set overrides
};

const char* axis_name(int axis);  // "x", "y", "z"
const char* flow_model_name(FlowModel model);
const char* source_kind_name(SourceKind kind);
const char* binning_name(Binning binning);                          // "nearest", "cic"
const char* concentration_volume_name(ConcentrationVolume volume);  // "cell", "fluid"

}  // namespace rwmi::scene
