// The DEM stress sweep (dem_stress.hpp): tables, figures and findings.
#include "pipelines/stress/dem_stress.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "pipelines/stress/stress_output.hpp"
#include "solver/dem/contact_shape_metaball.hpp"

namespace rwmi::stress {

namespace fs = std::filesystem;

fs::path stress_particles_dir() {
  return RWMI_STRESS_PARTICLES_DIR;
}

dem::ContactShape stress_contact_shape(const std::string& name, double radius) {
  if (name == "sphere") return dem::make_sphere_contact_shape(radius, 0.2);
  // The flat stone D's core fits only at R_s = 0.1 R_eq (docs/shapes.md, particle D).
  const double dilation = name == "D" ? 0.1 : 0.2;
  return dem::contact_shape_from_file((stress_particles_dir() / (name + ".json")).string(), radius,
                                      dilation);
}

namespace {

constexpr double kRadius = 5e-3;          // equivalent radius of every body [m] (dem_pour_AD.json)
constexpr double kErrorTolerance = 0.01;  // 1 %: what "accurate" means in the findings

struct DemSweep {
  std::vector<std::string> shapes = {"sphere", "D"};
  std::vector<double> stiffnesses, ratios, pack_ratios;
  std::vector<double> restitutions = {1.0, 0.5};
  // Contact solver tolerances of the metaball (non-sphere) rows: the time stepping's default
  // (0) and a tight one that isolates the time-step error from the contact-geometry error.
  std::vector<double> tolerances = {0.0, 1e-8};
  int orientations = 3;  // random orientations of D per setting
  PackSettings pack;
};

DemSweep dem_sweep(Sweep sweep) {
  DemSweep s;
  if (sweep == Sweep::kQuick) {
    s.stiffnesses = {1e4, 1e5};
    s.ratios = {0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 2.5, 3.0};
    s.pack_ratios = {0.2, 0.5, 0.8, 1.0, 1.2, 1.5, 2.0};
    s.pack.count = 20;
  } else {
    s.stiffnesses = {1e3, 1e4, 1e5, 1e6};
    s.ratios = {0.01, 0.02, 0.03, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6,
                0.7,  0.85, 1.0,  1.2,  1.4, 1.6,  1.8, 2.0, 2.2, 2.5, 3.0};
    s.pack_ratios = {0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.9, 1.0, 1.1, 1.25, 1.5, 1.75, 2.0, 2.5};
    s.orientations = 12;
    s.pack.count = 50;
  }
  return s;
}

// One row of the collision table: the worst over the orientations of one setting.
struct CollisionRow {
  std::string shape;
  CollisionSettings settings;
  double energy_min = 1e300, energy_max = -1e300;
  double restitution_error = 0.0, restitution = 0.0, max_overlap = 0.0, critical_dt = 0.0;
  long min_contact_steps = 1L << 40;
  int blew_up = 0, orientations = 0;
};

CollisionRow collision_row(const std::string& shape_name, const dem::ContactShape& shape,
                           const CollisionSettings& base, int orientations) {
  CollisionRow row;
  row.shape = shape_name;
  row.settings = base;
  row.orientations = shape_name == "sphere" ? 1 : orientations;
  for (int o = 0; o < row.orientations; ++o) {
    CollisionSettings s = base;
    s.orientation_seed = shape_name == "sphere" ? 0 : 1000 + o;
    const CollisionResult r = run_collision(shape, s);
    row.critical_dt = r.critical_dt;
    row.energy_min = std::min(row.energy_min, r.energy_ratio);
    row.energy_max = std::max(row.energy_max, r.energy_ratio);
    row.restitution += r.restitution / row.orientations;
    row.restitution_error =
        std::max(row.restitution_error, std::abs(r.restitution - s.restitution) / s.restitution);
    row.max_overlap = std::max(row.max_overlap, r.max_overlap_ratio);
    row.min_contact_steps = std::min(row.min_contact_steps, r.steps_in_contact);
    row.blew_up += r.blew_up || !r.separated;
  }
  return row;
}

Table collision_table(const std::vector<CollisionRow>& rows) {
  Table t;
  t.header = {"shape",
              "k_n_N_per_m",
              "restitution_set",
              "contact_tolerance",
              "dt_over_dt_crit",
              "dt_s",
              "dt_crit_s",
              "orientations",
              "energy_ratio_min",
              "energy_ratio_max",
              "restitution_measured",
              "restitution_error_max",
              "max_overlap_over_Rs",
              "contact_steps_min",
              "unstable"};
  for (const CollisionRow& r : rows)
    t.rows.push_back(
        {r.shape, number(r.settings.stiffness), number(r.settings.restitution),
         r.settings.contact_tolerance > 0 ? number(r.settings.contact_tolerance) : "1e-3 (default)",
         number(r.settings.ratio), number(r.settings.ratio * r.critical_dt), number(r.critical_dt),
         std::to_string(r.orientations), number(r.energy_min, 6), number(r.energy_max, 6),
         number(r.restitution, 5), number(r.restitution_error, 3), number(r.max_overlap, 3),
         std::to_string(r.min_contact_steps), std::to_string(r.blew_up)});
  return t;
}

Table pack_table(const std::vector<std::pair<std::string, PackResult>>& rows, int count) {
  Table t;
  t.header = {"shape",
              "bodies",
              "dt_over_dt_crit",
              "dt_s",
              "dt_crit_s",
              "energy_growth_per_s_over_NmgR",
              "kinetic_end_over_NmgR",
              "max_overlap_over_Rs",
              "max_overlap_over_Req",
              "unstable"};
  for (const auto& [shape, r] : rows)
    t.rows.push_back({shape, std::to_string(count), number(r.ratio), number(r.dt),
                      number(r.critical_dt), number(r.energy_growth_rate, 3),
                      number(r.kinetic_end, 3), number(r.max_overlap_ratio, 3),
                      number(r.max_overlap_radius, 3), r.blew_up ? "1" : "0"});
  return t;
}

// Deviation of a row from the exact result: |E ratio - 1| for e = 1, the restitution error else.
double collision_error(const CollisionRow& r) {
  if (r.blew_up > 0) return 1e3;
  if (r.settings.restitution == 1.0)
    return std::max(std::abs(r.energy_max - 1.0), std::abs(r.energy_min - 1.0));
  return r.shape == "sphere" ? r.restitution_error : 0.0;
}

std::string collision_key(const CollisionRow& r) {
  std::string key = r.shape + ", k_n " + number(r.settings.stiffness) + " N/m, e " +
                    number(r.settings.restitution);
  if (r.settings.contact_tolerance > 0.0)
    key += ", contact tolerance " + number(r.settings.contact_tolerance);
  return key;
}

std::string ratio_text(double ratio) {
  return ratio < 1e300 ? number(ratio) : "none swept";
}

// Per (shape, k, e, tolerance): the largest ratio below which every error is <= 1 % (the
// accuracy of the step) and the first unstable ratio (E ratio > 2 or a blow-up). The estimate
// promises stability up to dt / dt_crit = 1: a row unstable there fails the part.
void collision_findings(const std::vector<CollisionRow>& rows, StressReport& report) {
  struct Onset {
    double accurate = 0.0, unstable = 1e300;
    bool inaccurate_yet = false;
  };
  std::map<std::string, Onset> onset;
  for (const CollisionRow& r : rows) {
    Onset& o = onset[collision_key(r)];
    const bool unstable = r.blew_up > 0 || r.energy_max > 2.0;
    if (unstable) o.unstable = std::min(o.unstable, r.settings.ratio);
    const bool measurable = r.settings.restitution == 1.0 || r.shape == "sphere";
    if (measurable && collision_error(r) > kErrorTolerance) o.inaccurate_yet = true;
    if (measurable && !o.inaccurate_yet) o.accurate = r.settings.ratio;
    if (unstable && r.settings.ratio <= 1.0) {
      report.passed = false;
      report.findings.push_back("FAIL collision " + collision_key(r) + ": unstable at dt/dt_crit " +
                                number(r.settings.ratio));
    }
  }
  for (const auto& [key, o] : onset)
    report.findings.push_back("collision " + key + ": error <= 1 % up to dt/dt_crit " +
                              (o.accurate > 0.0 ? number(o.accurate) : "none swept") +
                              ", unstable (E ratio > 2) from " + ratio_text(o.unstable));
}

// Per shape: the first ratio at which the resting pack gains energy (faster than
// kPackGrowthNoise, above the creep of a pack still settling: |rate| <= 0.5 / s measured at
// stable steps) or blows up; a gain at dt / dt_crit <= 1 fails the part.
constexpr double kPackGrowthNoise = 0.5;  // [N m g R_eq per s]

void pack_findings(const std::vector<std::pair<std::string, PackResult>>& rows,
                   StressReport& report) {
  std::map<std::string, double> unstable;
  for (const auto& [shape, r] : rows) {
    auto& u = unstable.try_emplace(shape, 1e300).first->second;
    const bool grows = r.blew_up || r.energy_growth_rate > kPackGrowthNoise;
    if (grows) u = std::min(u, r.ratio);
    if (grows && r.ratio <= 1.0) {
      report.passed = false;
      report.findings.push_back("FAIL pack " + shape + ": energy grows at dt/dt_crit " +
                                number(r.ratio));
    }
  }
  for (const auto& [shape, u] : unstable)
    report.findings.push_back("pack " + shape + ": energy grows from dt/dt_crit " + ratio_text(u));
}

vis::ChartSpec collision_chart(const std::vector<CollisionRow>& rows) {
  vis::ChartSpec spec;
  spec.title = "DEM binary collision, k_n = 1e4 N/m: worst error";
  spec.x_label = "log10 dt / dt_crit (estimate)";
  spec.y_label = "log10 error (e = 1: |E1/E0 - 1|, e = 0.5: |e_meas/e - 1|)";
  std::map<std::string, vis::Series> series;
  for (const CollisionRow& r : rows) {
    if (r.settings.stiffness != 1e4) continue;
    if (r.settings.restitution != 1.0 && r.shape != "sphere") continue;  // no reference for D
    vis::Series& s = series[r.shape + " e=" + number(r.settings.restitution) +
                            (r.settings.contact_tolerance > 0.0 ? " tol 1e-8" : "")];
    s.style = vis::SeriesStyle::kLinePoints;
    s.x.push_back(std::log10(r.settings.ratio));
    s.y.push_back(std::log10(std::clamp(collision_error(r), 1e-8, 1e3)));
  }
  for (auto& [name, s] : series) {
    s.name = name;
    spec.series.push_back(s);
  }
  return spec;
}

vis::ChartSpec pack_chart(const std::vector<std::pair<std::string, PackResult>>& rows) {
  vis::ChartSpec spec;
  spec.title = "DEM resting pack: kinetic energy at the end";
  spec.x_label = "log10 dt / dt_crit (estimate)";
  spec.y_label = "log10 E_kin / (N m g R_eq)";
  std::map<std::string, vis::Series> series;
  for (const auto& [shape, r] : rows) {
    vis::Series& s = series[shape];
    s.style = vis::SeriesStyle::kLinePoints;
    s.x.push_back(std::log10(r.ratio));
    s.y.push_back(std::log10(std::clamp(r.kinetic_end, 1e-12, 1e3)));
  }
  for (auto& [name, s] : series) {
    s.name = name;
    spec.series.push_back(s);
  }
  return spec;
}

std::vector<CollisionRow> collision_sweep(const DemSweep& sweep) {
  std::vector<CollisionRow> rows;
  for (const std::string& name : sweep.shapes) {
    const dem::ContactShape shape = stress_contact_shape(name, kRadius);
    for (double k : sweep.stiffnesses)
      for (double e : sweep.restitutions)
        for (double tolerance : sweep.tolerances) {
          if (name == "sphere" && tolerance > 0.0) continue;  // a one-point core: exact anyway
          for (double ratio : sweep.ratios) {
            CollisionSettings s;
            s.stiffness = k;
            s.restitution = e;
            s.contact_tolerance = tolerance;
            s.ratio = ratio;
            rows.push_back(collision_row(name, shape, s, sweep.orientations));
          }
        }
  }
  return rows;
}

}  // namespace

StressReport run_dem_stress(Sweep sweep_tier, const fs::path& out_dir) {
  const DemSweep sweep = dem_sweep(sweep_tier);
  fs::create_directories(out_dir);
  StressReport report;
  const std::vector<CollisionRow> collisions = collision_sweep(sweep);
  std::vector<std::pair<std::string, PackResult>> packs;
  for (const std::string& name : sweep.shapes)
    for (const PackResult& r :
         run_pack(stress_contact_shape(name, kRadius), sweep.pack, sweep.pack_ratios))
      packs.emplace_back(name, r);
  collision_findings(collisions, report);
  pack_findings(packs, report);
  const Table ct = collision_table(collisions), pt = pack_table(packs, sweep.pack.count);
  write_file(out_dir / "dem_collision.csv", csv_text(ct), report.files);
  write_file(out_dir / "dem_pack.csv", csv_text(pt), report.files);
  report.markdown = "## DEM binary collision\n\n" + markdown_text(ct) +
                    "\n## DEM resting pack\n\n" + markdown_text(pt) + "\n## Findings\n\n";
  for (const std::string& f : report.findings) report.markdown += "- " + f + "\n";
  write_file(out_dir / "dem_stress.md", report.markdown, report.files);
  write_chart(out_dir / "dem_collision.png", collision_chart(collisions), report.files);
  write_chart(out_dir / "dem_pack.png", pack_chart(packs), report.files);
  return report;
}

}  // namespace rwmi::stress
