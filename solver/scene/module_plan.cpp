#include "solver/scene/module_plan.hpp"

#include <cmath>
#include <cstdio>

#include "solver/common/error.hpp"
#include "solver/common/memory.hpp"
#include "solver/common/units.hpp"

namespace rwmi::scene {

namespace {

// The estimate's terms follow the data structures (bytes per particle, per node, per body); the
// constants of the program and of off-screen rendering are measured (heaptrack and peak RSS of
// the shipped scenes, docs/benchmarks.md "Memory"), and tests/validation/scene/
// test_memory_estimate.cpp checks the whole estimate against the peak resident size of every
// shipped scene within 20 %.
constexpr double kMiB = 1024.0 * 1024.0;

// The plan's items as they are estimated, and the part of them a checkpoint serialises.
struct MemoryTally {
  ModulePlan& plan;
  double checkpointed = 0.0;
  void add(const std::string& what, double bytes, bool in_checkpoint = false) {
    plan.memory.emplace_back(what, bytes);
    plan.memory_bytes += bytes;
    if (in_checkpoint) checkpointed += bytes;
  }
};

void estimate_solute_memory(const Scene& scene, MemoryTally& tally) {
  const ModulePlan& plan = tally.plan;
  if (!plan.rwm) return;
  const double particles = static_cast<double>(scene.solute.particle_count());
  tally.add("solute particles (x, y, z, id)", 32.0 * particles, true);
  if (plan.solute_particle_coupling)
    tally.add("solute positions at the step's start (solute-body step)", 24.0 * particles, true);
  if (plan.lbm)
    // sort_by_cell before sampling the lattice velocity: keys, order, one gathered array, ids.
    tally.add("solute cell sort (lattice velocity sampling)", 24.0 * particles);
  if (scene.output.solute_cloud_enabled) {
    const double k = scene.output.solute_cloud_subsample > 0
                         ? std::min<double>(particles, scene.output.solute_cloud_subsample)
                         : particles;
    // float32 points, uint64 ids, two 64-bit cell arrays, compression buffer.
    double bytes = k * (12.0 + 8.0 + 16.0 + 20.0);
    if (scene.output.solute_cloud_subsample > 0 && k < particles)
      bytes += particles * 16.0;  // hashes
    tally.add("solute particle cloud output", bytes);
  }
}

void estimate_lattice_memory(const Scene& scene, MemoryTally& tally) {
  const ModulePlan& plan = tally.plan;
  if (!plan.lbm) return;
  const auto& n = scene.domain.cells;
  const double nodes = static_cast<double>(scene.domain.node_count());
  const auto& c = scene.fluid.lbm;
  const double value = c.precision == lbm::Precision::kFloat ? 4.0 : 8.0;
  const double lattices = c.streaming == lbm::Streaming::kFast ? 1.0 : 2.0;
  tally.add("lbm populations (19 per node)", nodes * 19 * value * lattices, true);
  // SI density + velocity (double) kept by the solver, and the solid flags.
  tally.add("lbm density, velocity and flags", nodes * (4 * 8.0 + 1.0));
  if (plan.rwm) tally.add("lattice velocity for the walk (float)", nodes * 3 * 4.0);
  // Face links: up to 5 per face node, (node, direction, q) 16 bytes, a growing vector.
  const double face_nodes = 2.0 * (double(n[0]) * n[1] + double(n[1]) * n[2] + double(n[0]) * n[2]);
  tally.add("lbm boundary links", face_nodes * 5 * 16.0 * 2);
  if (plan.fluid_particle_coupling) tally.add("solid map (body id per node)", nodes * 4.0);
}

void estimate_field_output_memory(const Scene& scene, MemoryTally& tally) {
  const ModulePlan& plan = tally.plan;
  const double nodes = static_cast<double>(scene.domain.node_count());
  if (plan.bin_concentration)
    // double field + float32 copy for VTK + LZ4 buffer of about the same size.
    tally.add("concentration field and its output copy", nodes * (8.0 + 4.0 + 4.0));
  if (scene.output.write_velocity)
    tally.add("velocity field and its output copy", nodes * 3 * (plan.lbm ? 4.0 + 4.0 : 8.0));
  const int scalars = (scene.output.write_density && plan.lbm ? 1 : 0) +
                      (scene.output.write_solid && plan.fluid_particle_coupling ? 1 : 0);
  if (scalars > 0) tally.add("density / solid output copies", nodes * scalars * 8.0);
}

void estimate_body_memory(const Scene& scene, MemoryTally& tally) {
  const ModulePlan& plan = tally.plan;
  if (!plan.dem) return;
  const double bodies = static_cast<double>(scene.bodies.initial.size());
  // Rigid-body state and accumulators (~60 doubles), contact history (~12 contacts of ~25
  // doubles), posed cores.
  tally.add("metaball particles (DEM state, contact history)", bodies * 3000.0);
  if (scene.output.bodies_enabled && scene.output.body_surfaces) {
    // Marching-cubes meshes of every body, their VTK copy and the compressed writer buffer:
    // 780 bytes per surface cell squared (measured: 0.19 MiB a body at 16 cells).
    const double cells = scene.output.surface_cells;
    tally.add("particle surface output", bodies * cells * cells * 780.0);
  }
}

// VTK's off-screen rendering through OSMesa (llvmpipe): a context with its shader code and
// buffers (56 MiB measured, nearly independent of the lattice: the isosurface of a confined
// solute is small), 0.18 MiB per drawn body surface, the frame buffer; a chart needs its own
// context (50 MiB alone, 35 MiB more next to the snapshots' one).
void estimate_rendering_memory(const Scene& scene, MemoryTally& tally) {
  const ModulePlan& plan = tally.plan;
  const bool snapshots = scene.output.render && scene.output.render_settings.enabled;
  if (snapshots) {
    const double nodes = static_cast<double>(scene.domain.node_count());
    const double bodies = plan.dem ? static_cast<double>(scene.bodies.initial.size()) : 0.0;
    const auto& r = scene.output.render_settings;
    tally.add("snapshots (off-screen OpenGL context, isosurface, body surfaces)",
              56.0 * kMiB + nodes * 4.0 + bodies * 0.18 * kMiB + double(r.width) * r.height * 8.0);
  }
  if (scene.output.boundary_height.enabled)
    tally.add("boundary-height chart (off-screen OpenGL context)",
              (snapshots ? 35.0 : 50.0) * kMiB);
}

void estimate_memory(const Scene& scene, MemoryTally& tally) {
  estimate_solute_memory(scene, tally);
  estimate_lattice_memory(scene, tally);
  estimate_field_output_memory(scene, tally);
  estimate_body_memory(scene, tally);
  estimate_rendering_memory(scene, tally);
  // A checkpoint serialises the state into one buffer before writing it: populations and
  // particles once more.
  if (scene.output.checkpoint.enabled) tally.add("checkpoint buffer", tally.checkpointed);
  // The program and its shared libraries (VTK, OSMesa, libgomp), thread stacks and allocator
  // slack: the peak resident size of a run whose own data is a few MiB.
  tally.add("program and libraries", 84.0 * kMiB);
}

std::string yes_no(bool on) {
  return on ? "on " : "off";
}

// Four significant digits: derived quantities in the plan, not values to copy back.
std::string brief(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

}  // namespace

ModulePlan make_plan(const Scene& scene) {
  ModulePlan plan;
  // A prescribed flow skips lbm; no solute skips rwm (an lbm scene without solute runs only
  // the fluid).
  plan.lbm = scene.fluid.model == FlowModel::kLbm;
  plan.rwm = scene.solute.enabled;
  plan.dem = scene.bodies.enabled;
  plan.fluid_particle_coupling = plan.lbm && plan.dem;
  plan.solute_particle_coupling = plan.rwm && plan.dem;
  plan.bin_concentration = plan.rwm && scene.output.write_concentration;
  plan.schedule = OutputSchedule(scene.numerics.steps, scene.numerics.dt, scene.output.every_steps,
                                 scene.output.every_time);
  MemoryTally tally{plan};
  estimate_memory(scene, tally);
  return plan;
}

std::string format_bytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 4) {
    bytes /= 1024.0;
    ++u;
  }
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, u == 0 ? "%.0f %s" : "%.1f %s", bytes, units[u]);
  return buffer;
}

namespace {

// The lines of describe_plan, one function per section.
using Lines = std::vector<std::string>;

Units plan_units(const Scene& scene, const ModulePlan& plan) {
  Units units;
  units.dx = scene.domain.dx;
  units.dt = scene.numerics.dt;
  if (plan.lbm) units.rho = scene.fluid.lbm.units.rho;
  return units;
}

void describe_lattice(const DomainConfig& d, Lines& out) {
  out.push_back("lattice: " + std::to_string(d.cells[0]) + " x " + std::to_string(d.cells[1]) +
                " x " + std::to_string(d.cells[2]) + " = " + std::to_string(d.node_count()) +
                " nodes, domain [" + format_number(d.min.x()) + ", " + format_number(d.max.x()) +
                "] x [" + format_number(d.min.y()) + ", " + format_number(d.max.y()) + "] x [" +
                format_number(d.min.z()) + ", " + format_number(d.max.z()) + "] m");
  std::string faces = "boundaries:";
  for (int f = 0; f < 6; ++f)
    faces += std::string(" ") + face_name(f) + " " + boundary_name(d.faces[f]);
  out.push_back(faces);
}

void describe_fluid(const Scene& scene, const ModulePlan& plan, const Units& units, Lines& out) {
  if (!plan.lbm) {
    const double u = scene.fluid.max_speed(scene.domain);
    out.push_back("fluid: " + std::string(flow_model_name(scene.fluid.model)) +
                  " (prescribed), max |u| = " + format_number(u) +
                  " m/s = " + brief(units.velocity_to_lattice(u)) + " dx/dt");
    return;
  }
  const lbm::LbmConfig& c = scene.fluid.lbm;
  std::string faces = "fluid: lbm (D3Q19), collision " + lbm::to_string(c.collision) +
                      ", precision " + lbm::to_string(c.precision) + ", faces:";
  for (int f = 0; f < 6; ++f)
    faces += std::string(" ") + lbm::kFaceNames[f] + " " + lbm::to_string(c.faces[f].kind);
  out.push_back(faces);
  std::string described = c.describe();
  if (!described.empty() && described.back() == '\n') described.pop_back();
  out.push_back(described);
  for (const std::string& w : c.warnings()) out.push_back("warning: " + w);
}

void describe_modules(const ModulePlan& plan, Lines& out) {
  out.push_back("modules: lbm " + yes_no(plan.lbm) + "  dem " + yes_no(plan.dem) +
                "  fluid-particle " + yes_no(plan.fluid_particle_coupling) + "  solute-particle " +
                yes_no(plan.solute_particle_coupling) + "  rwm " + yes_no(plan.rwm) +
                "  concentration binning " + (plan.bin_concentration ? "on output steps" : "off"));
}

void describe_bodies(const BodiesConfig& p, Lines& out) {
  std::string shapes;
  for (const BodyShapeConfig& s : p.shapes)
    shapes += (shapes.empty() ? "" : ", ") + s.name + " (R_eq " + brief(s.equivalent_radius) +
              " m, " + std::to_string(s.contact.size()) + " core points, bounding radius " +
              brief(s.contact.bounding_radius) + " m)";
  out.push_back("bodies: " + std::to_string(p.initial.size()) + ", shapes " + shapes + ", R_s = " +
                brief(p.dilation_fraction) + " R_eq, " + std::to_string(p.walls.size()) +
                " walls, gravity " + brief(p.forces.gravity.norm()) + " m/s^2");
  out.push_back("        DEM dt = " + brief(p.dem_dt) + " s = " + brief(p.dem_dt / p.critical_dt) +
                " x the critical step " + brief(p.critical_dt) + " s (allowed " + brief(p.safety) +
                "), " + std::to_string(p.sub_steps) + " sub-steps per step");
}

void describe_solute(const Scene& scene, const Units& units, Lines& out) {
  const SoluteConfig& s = scene.solute;
  const double step_length = std::sqrt(2 * s.diffusion * scene.numerics.solute_dt());
  out.push_back("solute: " + std::to_string(s.particle_count()) + " particles in " +
                std::to_string(s.sources.size()) + " source(s), D = " + format_number(s.diffusion) +
                " m^2/s = " + brief(units.diffusivity_to_lattice(s.diffusion)) +
                " dx^2/dt, step length sqrt(2 D dt) = " + brief(step_length) +
                " m = " + brief(step_length / scene.domain.dx) + " dx");
  out.push_back("        mass per particle " + format_number(s.mass_per_particle) + " kg, total " +
                format_number(s.total_mass) + " kg, seed " + std::to_string(s.seed) + ", binning " +
                binning_name(s.binning));
  const long long k = scene.numerics.solute_every;
  if (k > 1) {
    out.push_back("        the walk steps every " + std::to_string(k) + " steps (dt_s = " +
                  format_number(scene.numerics.solute_dt()) + " s, numerics.solute_every)");
    if (scene.fluid.model == FlowModel::kLbm)
      out.push_back("        with the mean lattice velocity of its " + std::to_string(k) +
                    " steps (docs/paper_4.md)");
  }
}

std::string solute_cloud_text(const OutputConfig& o) {
  if (!o.solute_cloud_enabled) return "off";
  if (o.solute_cloud_subsample > 0)
    return "subsample of " + std::to_string(o.solute_cloud_subsample);
  return "all";
}

void describe_output(const Scene& scene, const ModulePlan& plan, Lines& out) {
  const OutputConfig& o = scene.output;
  std::string fields;
  if (o.write_concentration) fields += " concentration";
  if (o.write_velocity) fields += " velocity";
  if (o.write_density) fields += " density";
  out.push_back("output: " + o.dir.string() + "/  fields:" + (fields.empty() ? " none" : fields) +
                "  particles: " + solute_cloud_text(o));
  if (plan.dem && o.bodies_enabled)
    out.push_back("        particles: centres" +
                  std::string(o.body_surfaces
                                  ? " and surfaces (" + std::to_string(o.surface_cells) +
                                        " cells across each shape)"
                                  : "") +
                  " as .vtp series");
  out.push_back("        " + plan.schedule.describe());
  if (o.render) {
    const auto& r = o.render_settings;
    out.push_back("        snapshots every " + std::to_string(r.every) + " steps, " +
                  std::to_string(r.width) + " x " + std::to_string(r.height) + " px" +
                  (r.movie ? ", movie at the end" : ""));
  }
  if (o.boundary_height.enabled) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "        boundary height (paper 3.2): side view along %s, crossing at %.3g of "
                  "the layer's initial concentration, boundary_height.csv at every output step",
                  axis_name(o.boundary_height.camera_axis), o.boundary_height.level);
    out.push_back(line);
  }
  if (o.dispersion.enabled) {
    char line[200];
    std::snprintf(
        line, sizeof line,
        "        dispersion (paper 4): z profile and Eq. 39 velocities along (%.3g, %.3g, "
        "%.3g) into profile_z.csv, dispersion.csv",
        o.dispersion.direction.x(), o.dispersion.direction.y(), o.dispersion.direction.z());
    out.push_back(line);
  }
  const CheckpointConfig& c = o.checkpoint;
  if (c.enabled)
    out.push_back("        checkpoints every " +
                  (c.every_steps > 0 ? std::to_string(c.every_steps) + " steps"
                                     : format_number(c.every_time) + " s") +
                  " and at the final step into checkpoints/, the newest " + std::to_string(c.keep) +
                  " kept (rwmi run --restart DIR continues)");
}

}  // namespace

std::string describe_plan(const Scene& scene, const ModulePlan& plan) {
  const Units units = plan_units(scene, plan);
  const NumericsConfig& n = scene.numerics;
  Lines lines{units.describe()};
  describe_lattice(scene.domain, lines);
  describe_fluid(scene, plan, units, lines);
  describe_modules(plan, lines);
  if (plan.dem) describe_bodies(scene.bodies, lines);
  if (plan.rwm) describe_solute(scene, units, lines);
  lines.push_back("time: dt = " + format_number(n.dt) + " s, " + std::to_string(n.steps) +
                  " steps, end time " + format_number(n.end_time) + " s");
  describe_output(scene, plan, lines);
  lines.push_back("memory estimate: " + format_bytes(plan.memory_bytes) +
                  "; this machine: " + describe_available_memory());
  for (const auto& [what, bytes] : plan.memory)
    lines.push_back("  " + what + ": " + format_bytes(bytes));
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

void check_memory_fits(const ModulePlan& plan) {
  const double available = available_memory_bytes();
  if (plan.memory_bytes <= available) return;
  throw InputError(
      "(scene)", "a memory estimate of " + format_bytes(plan.memory_bytes),
      "a scene that fits in the memory this process may use: " + describe_available_memory() +
          " (rwmi check lists the estimate by item; coarsen domain.dx or use "
          "fewer solute particles or bodies)");
}

}  // namespace rwmi::scene
