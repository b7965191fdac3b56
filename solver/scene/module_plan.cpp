#include "solver/scene/module_plan.hpp"

#include <cmath>
#include <cstdio>

#include "solver/common/error.hpp"
#include "solver/common/units.hpp"

namespace rwmi::scene {

namespace {

// Bytes per solute particle: x, y, z (double) and id (uint64).
constexpr double kParticleBytes = 4 * 8.0;

void add_memory(ModulePlan& plan, const std::string& what, double bytes) {
  plan.memory.emplace_back(what, bytes);
  plan.memory_bytes += bytes;
}

void estimate_memory(const Scene& scene, ModulePlan& plan) {
  const double nodes = static_cast<double>(scene.domain.node_count());
  const double particles = static_cast<double>(scene.solute.particle_count());
  if (plan.rwm) add_memory(plan, "solute particles (x, y, z, id)", kParticleBytes * particles);
  if (plan.lbm) {
    const auto& c = scene.fluid.lbm;
    const double value = c.precision == lbm::Precision::kFloat ? 4.0 : 8.0;
    const double lattices = c.streaming == lbm::Streaming::kFast ? 1.0 : 2.0;
    add_memory(plan, "lbm populations (19 per node)", nodes * 19 * value * lattices);
    // SI density + velocity (double) kept by the solver, and the solid flags.
    add_memory(plan, "lbm density, velocity and flags", nodes * (4 * 8.0 + 1.0));
  }
  if (plan.bin_concentration)
    // double field + float32 copy for VTK + LZ4 buffer of about the same size.
    add_memory(plan, "concentration field and its output copy", nodes * (8.0 + 4.0 + 4.0));
  if (scene.output.write_velocity && !plan.lbm)
    add_memory(plan, "velocity field and its output copy", nodes * 3 * (8.0 + 4.0 + 4.0));
  if (scene.output.particles_enabled) {
    const double k = scene.output.particles_subsample > 0
                         ? std::min<double>(particles, scene.output.particles_subsample)
                         : particles;
    // float32 points, uint64 ids, two 64-bit cell arrays, compression buffer.
    double bytes = k * (12.0 + 8.0 + 16.0 + 20.0);
    if (scene.output.particles_subsample > 0 && k < particles) bytes += particles * 16.0;  // hashes
    add_memory(plan, "solute particle cloud output", bytes);
  }
  if (plan.dem) {
    const double bodies = static_cast<double>(scene.particles.bodies.size());
    // Rigid-body state and accumulators (~60 doubles), contact history (~12 contacts of ~25
    // doubles), posed cores; the surface output: float points, velocity, ids, triangles.
    add_memory(plan, "metaball particles (DEM state, contact history)", bodies * 3000.0);
    if (scene.output.bodies_enabled && scene.output.body_surfaces) {
      const double cells = scene.output.surface_cells;
      const double vertices = 2.5 * cells * cells;  // closed mesh of a compact shape
      add_memory(plan, "particle surface output", bodies * vertices * (24.0 + 8.0 + 3 * 8.0));
    }
  }
  // The program, its shared libraries (VTK, OSMesa) and allocator slack: calibrated so that
  // the default scene's estimate matches its measured peak resident size (162 MiB).
  add_memory(plan, "program and libraries", 50.0 * 1024 * 1024);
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
  plan.dem = scene.particles.enabled;
  plan.bin_concentration = plan.rwm && scene.output.write_concentration;
  plan.schedule = OutputSchedule(scene.numerics.steps, scene.numerics.dt, scene.output.every_steps,
                                 scene.output.every_time);
  estimate_memory(scene, plan);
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

std::string describe_plan(const Scene& scene, const ModulePlan& plan) {
  const auto& d = scene.domain;
  const auto& n = scene.numerics;
  const auto& s = scene.solute;
  std::string text;
  auto line = [&](const std::string& l) { text += l + "\n"; };
  Units units;
  units.dx = d.dx;
  units.dt = n.dt;
  if (plan.lbm) units.rho = scene.fluid.lbm.units.rho;
  line(units.describe());
  line("lattice: " + std::to_string(d.cells[0]) + " x " + std::to_string(d.cells[1]) + " x " +
       std::to_string(d.cells[2]) + " = " + std::to_string(d.node_count()) + " nodes, domain [" +
       format_number(d.min.x()) + ", " + format_number(d.max.x()) + "] x [" +
       format_number(d.min.y()) + ", " + format_number(d.max.y()) + "] x [" +
       format_number(d.min.z()) + ", " + format_number(d.max.z()) + "] m");
  std::string faces = "boundaries:";
  for (int f = 0; f < 6; ++f)
    faces += std::string(" ") + face_name(f) + " " + boundary_name(d.faces[f]);
  line(faces);
  if (plan.lbm) {
    const lbm::LbmConfig& c = scene.fluid.lbm;
    std::string faces_lbm = "fluid: lbm (D3Q19), collision " + lbm::to_string(c.collision) +
                            ", precision " + lbm::to_string(c.precision) + ", faces:";
    for (int f = 0; f < 6; ++f)
      faces_lbm += std::string(" ") + lbm::kFaceNames[f] + " " + lbm::to_string(c.faces[f].kind);
    line(faces_lbm);
    std::string described = c.describe();
    if (!described.empty() && described.back() == '\n') described.pop_back();
    line(described);
    for (const std::string& w : c.warnings()) line("warning: " + w);
  } else {
    line("fluid: " + std::string(flow_model_name(scene.fluid.model)) +
         " (prescribed), max |u| = " + format_number(scene.fluid.max_speed(d)) +
         " m/s = " + brief(units.velocity_to_lattice(scene.fluid.max_speed(d))) + " dx/dt");
  }
  line("modules: lbm " + yes_no(plan.lbm) + "  dem " + yes_no(plan.dem) + "  fluid-particle " +
       yes_no(plan.fluid_particle_coupling) + "  solute-particle " +
       yes_no(plan.solute_particle_coupling) + "  rwm " + yes_no(plan.rwm) +
       "  concentration binning " + (plan.bin_concentration ? "on output steps" : "off"));
  if (plan.dem) {
    const ParticlesConfig& p = scene.particles;
    std::string shapes;
    for (const ParticleShapeConfig& s : p.shapes)
      shapes += (shapes.empty() ? "" : ", ") + s.name + " (R_eq " + brief(s.equivalent_radius) +
                " m, " + std::to_string(s.contact.size()) + " core points, bounding radius " +
                brief(s.contact.bounding_radius) + " m)";
    line("particles: " + std::to_string(p.bodies.size()) + " bodies, shapes " + shapes +
         ", R_s = " + brief(p.dilation_fraction) + " R_eq, " + std::to_string(p.walls.size()) +
         " walls, gravity " + brief(p.forces.gravity.norm()) + " m/s^2");
    line("        DEM dt = " + brief(p.dem_dt) + " s = " + brief(p.dem_dt / p.critical_dt) +
         " x the critical step " + brief(p.critical_dt) + " s (allowed " + brief(p.safety) + "), " +
         std::to_string(p.sub_steps) + " sub-steps per step");
  }
  if (plan.rwm) {
    line("solute: " + std::to_string(s.particle_count()) + " particles in " +
         std::to_string(s.sources.size()) + " source(s), D = " + format_number(s.diffusion) +
         " m^2/s = " + brief(units.diffusivity_to_lattice(s.diffusion)) +
         " dx^2/dt, step length sqrt(2 D dt) = " + brief(std::sqrt(2 * s.diffusion * n.dt)) +
         " m = " + brief(std::sqrt(2 * s.diffusion * n.dt) / d.dx) + " dx");
    line("        mass per particle " + format_number(s.mass_per_particle) + " kg, total " +
         format_number(s.total_mass) + " kg, seed " + std::to_string(s.seed) + ", binning " +
         binning_name(s.binning));
  }
  line("time: dt = " + format_number(n.dt) + " s, " + std::to_string(n.steps) +
       " steps, end time " + format_number(n.end_time) + " s");
  std::string fields;
  if (scene.output.write_concentration) fields += " concentration";
  if (scene.output.write_velocity) fields += " velocity";
  if (scene.output.write_density) fields += " density";
  line("output: " + scene.output.dir.string() + "/  fields:" + (fields.empty() ? " none" : fields) +
       "  particles: " +
       (scene.output.particles_enabled
            ? (scene.output.particles_subsample > 0
                   ? "subsample of " + std::to_string(scene.output.particles_subsample)
                   : std::string("all"))
            : std::string("off")));
  if (plan.dem && scene.output.bodies_enabled)
    line("        particles: centres" +
         std::string(scene.output.body_surfaces
                         ? " and surfaces (" + std::to_string(scene.output.surface_cells) +
                               " cells across each shape)"
                         : "") +
         " as .vtp series");
  line("        " + plan.schedule.describe());
  if (scene.output.render) {
    const auto& r = scene.output.render_settings;
    line("        snapshots every " + std::to_string(r.every) + " steps, " +
         std::to_string(r.width) + " x " + std::to_string(r.height) + " px" +
         (r.movie ? ", movie at the end" : ""));
  }
  line("memory estimate: " + format_bytes(plan.memory_bytes));
  for (const auto& [what, bytes] : plan.memory) line("  " + what + ": " + format_bytes(bytes));
  return text;
}

}  // namespace rwmi::scene
