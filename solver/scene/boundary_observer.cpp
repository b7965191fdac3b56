#include "solver/scene/boundary_observer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "solver/scene/run_summary.hpp"

namespace rwmi::scene {

namespace fs = std::filesystem;

namespace {

constexpr const char* kHeader =
    "time,height,height_3d,height_3d_std,columns_3d,body_bottom,stage,fluid_speed_max";

double finite_or_null(double v) {
  return std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN();
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

double max_fluid_speed(const StepView& view) {
  const auto* u = view.fluid().velocity;
  if (!u) return 0.0;
  double largest = 0.0;
  const std::size_t n = (*u)[0].size();
  for (std::size_t i = 0; i < n; ++i) {
    const double s2 = (*u)[0][i] * (*u)[0][i] + (*u)[1][i] * (*u)[1][i] + (*u)[2][i] * (*u)[2][i];
    largest = std::max(largest, s2);
  }
  return std::sqrt(largest);
}

}  // namespace

double lowest_body_point(const StepView& view) {
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t b = 0; b < view.body_count(); ++b) {
    const Pose pose = view.body_shape_pose(b);
    for (const Vec3& v : view.shape_meshes()[view.body_shape(b)].vertices)
      lowest = std::min(lowest, pose.to_world(v).z());
  }
  return lowest;
}

double longest_body_axis(const StepView& view) {
  double longest = 0.0;
  for (std::size_t b = 0; b < view.body_count(); ++b) {
    const int s = view.body_shape(b);
    const Eigen::Quaterniond r = view.scene().bodies.shapes[s].contact.shape_to_principal;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Vec3& v : view.shape_meshes()[s].vertices) {
      const Vec3 p = r * v;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    longest = std::max(longest, (hi - lo).maxCoeff());
  }
  return longest;
}

double BoundaryReport::reynolds() const {
  return dynamic_viscosity > 0 ? fluid_density * peak_fluid_speed * longest_axis / dynamic_viscosity
                               : 0.0;
}

double BoundaryReport::peclet() const {
  return diffusion > 0 ? peak_fluid_speed * longest_axis / diffusion : 0.0;
}

std::string BoundaryReport::text() const {
  char stage[128];
  if (interaction_time >= 0)
    std::snprintf(stage, sizeof stage, "interaction from t = %.4g s", interaction_time);
  else
    std::snprintf(stage, sizeof stage, "the bodies never reached the boundary");
  char line[768];
  std::snprintf(line, sizeof line,
                "boundary height: layer C0 = %.4g kg/m^3, h(0) = %.5g m, h(end) = %.5g m "
                "(3D %.5g m), max %.5g m; approach stage max |h - h(0)| = %.3g m; %s "
                "(wall time approach %.1f s, interaction %.1f s); U_p = %.4g m/s at t = %.4g s "
                "(approach %.4g, interaction %.4g), L = %.4g m, Re = %.4g (Eq. 35), Pe = %.4g "
                "(Eq. 36)\n",
                layer_value, initial_height, final_height, final_height_3d, max_height,
                approach_max_change, stage, approach_wall_s, interaction_wall_s, peak_fluid_speed,
                peak_speed_time, peak_speed_approach, peak_speed_interaction, longest_axis,
                reynolds(), peclet());
  return line;
}

nlohmann::json BoundaryReport::to_json() const {
  return {{"layer_concentration_kg_m3", layer_value},
          {"crossing_level_kg_m3", level},
          {"initial_height_m", number_or_null(initial_height)},
          {"final_height_m", number_or_null(final_height)},
          {"final_height_3d_m", number_or_null(final_height_3d)},
          {"max_height_m", number_or_null(max_height)},
          {"approach_max_change_m", approach_max_change},
          {"interaction_start_s",
           interaction_time >= 0 ? nlohmann::json(interaction_time) : nlohmann::json(nullptr)},
          {"stages_wall_s", {{"approach", approach_wall_s}, {"interaction", interaction_wall_s}}},
          {"peak_fluid_speed_m_s", peak_fluid_speed},
          {"peak_fluid_speed_time_s", peak_speed_time},
          {"peak_fluid_speed_by_stage_m_s",
           {{"approach", peak_speed_approach}, {"interaction", peak_speed_interaction}}},
          {"longest_axis_m", longest_axis},
          {"fluid_density_kg_m3", fluid_density},
          {"dynamic_viscosity_Pa_s", dynamic_viscosity},
          {"diffusion_m2_s", diffusion},
          {"final_body_bottom_m", number_or_null(final_body_bottom)},
          {"reynolds", reynolds()},
          {"peclet", peclet()}};
}

BoundaryHeightObserver::BoundaryHeightObserver(const Scene& scene, const fs::path& dir)
    : scene_(scene),
      dir_(dir),
      schedule_(scene.numerics.steps, scene.numerics.dt, scene.output.every_steps,
                scene.output.every_time) {
  report_.fluid_density = scene.fluid.density;
  report_.dynamic_viscosity =
      scene.fluid.model == FlowModel::kLbm ? scene.fluid.density * scene.fluid.lbm.viscosity : 0;
  report_.diffusion = scene.solute.diffusion;
}

void BoundaryHeightObserver::start(const StepView& view) {
  csv_ = std::make_unique<io::CsvSeries>(dir_ / "boundary_height.csv", kHeader);
  const int axis = scene_.output.boundary_height.camera_axis;
  const auto p = project_concentration(view.grid(), view.concentration(), view.fluid().solid, axis);
  report_.layer_value = layer_value(p, view.grid().n[axis == 0 ? 1 : 0], view.grid().n[2]);
  report_.level = scene_.output.boundary_height.level * report_.layer_value;
  report_.longest_axis = longest_body_axis(view);
  wall_.restart();
}

namespace {

// Every field of the report, in one order (all doubles).
template <class Report, class Fn>
void for_report_fields(Report& r, Fn&& fn) {
  for (auto* v : {&r.layer_value, &r.level, &r.initial_height, &r.final_height, &r.final_height_3d,
                  &r.max_height, &r.approach_max_change, &r.interaction_time, &r.approach_wall_s,
                  &r.interaction_wall_s, &r.peak_fluid_speed, &r.peak_speed_time,
                  &r.peak_speed_approach, &r.peak_speed_interaction, &r.longest_axis,
                  &r.fluid_density, &r.dynamic_viscosity, &r.diffusion, &r.final_body_bottom})
    fn(*v);
}

}  // namespace

void BoundaryHeightObserver::save_state(StateWriter& out) const {
  for_report_fields(report_, [&](double v) { out.put(v); });
  out.put(last_height_);
  out.put(wall_before_ + wall_.seconds());
  csv_->save_state(out);
}

void BoundaryHeightObserver::resume(const StepView& view, StateReader& in) {
  (void)view;
  for_report_fields(report_, [&](double& v) { v = in.get<double>(); });
  last_height_ = in.get<double>();
  wall_before_ = in.get<double>();
  csv_ = std::make_unique<io::CsvSeries>(dir_ / "boundary_height.csv", in);
  wall_.restart();
}

void BoundaryHeightObserver::track_stage(const StepView& view, double body_bottom) {
  if (report_.interaction_time < 0 && view.body_count() > 0 && body_bottom <= last_height_) {
    report_.interaction_time = view.time();
    report_.approach_wall_s = wall_before_ + wall_.seconds();
  }
}

void BoundaryHeightObserver::measure(const StepView& view, double body_bottom) {
  const BoundaryHeights h =
      measure_boundary(view.grid(), view.concentration(), view.fluid().solid,
                       scene_.output.boundary_height.camera_axis, report_.level);
  if (view.step() == 0) report_.initial_height = h.projected;
  if (std::isfinite(h.projected)) last_height_ = h.projected;
  const bool interacting = report_.interaction_time >= 0;
  if (!interacting && std::isfinite(h.projected))
    report_.approach_max_change =
        std::max(report_.approach_max_change, std::abs(h.projected - report_.initial_height));
  report_.final_height = h.projected;
  report_.final_height_3d = h.three_d;
  if (std::isfinite(h.projected) && (view.step() == 0 || h.projected > report_.max_height))
    report_.max_height = h.projected;
  // U_p on the output steps only: the fluid's SI fields are converted for the output anyway,
  // asking for them on other steps would cost a pass over the lattice.
  const double speed = max_fluid_speed(view);
  if (speed > report_.peak_fluid_speed) {
    report_.peak_fluid_speed = speed;
    report_.peak_speed_time = view.time();
  }
  double& stage_peak = interacting ? report_.peak_speed_interaction : report_.peak_speed_approach;
  stage_peak = std::max(stage_peak, speed);
  char row[320];
  std::snprintf(row, sizeof row, "%.9g,%.9g,%.9g,%.6g,%d,%.9g,%d,%.6g", view.time(),
                finite_or_null(h.projected), finite_or_null(h.three_d), h.three_d_std,
                h.three_d_columns, std::isfinite(body_bottom) ? body_bottom : -1.0,
                interacting ? 2 : 1, speed);
  csv_->append({row});
}

void BoundaryHeightObserver::observe(const StepView& view) {
  const double bottom = lowest_body_point(view);
  report_.final_body_bottom = bottom;
  if (view.step() > 0) track_stage(view, bottom);
  if (view.step() == 0 || schedule_.writes_at(view.step())) measure(view, bottom);
}

void BoundaryHeightObserver::finish(RunSummary& summary) {
  const double total = wall_before_ + wall_.seconds();
  if (report_.interaction_time >= 0)
    report_.interaction_wall_s = total - report_.approach_wall_s;
  else
    report_.approach_wall_s = total;
  summary.observer_text += report_.text();
  summary.observer_json["boundary_height"] = report_.to_json();
}

std::unique_ptr<Observer> make_boundary_observer(const Scene& scene, const fs::path& dir) {
  if (!scene.output.boundary_height.enabled) return nullptr;
  return std::make_unique<BoundaryHeightObserver>(scene, dir);
}

}  // namespace rwmi::scene
