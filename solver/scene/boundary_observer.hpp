#pragma once
// The paper's §3.2 measurement as an observer of the run (output.boundary_height): at every
// output step one row of <dir>/boundary_height.csv (the projected and 3D boundary heights of
// boundary_height.hpp, the bodies' lowest point, the stage, the fluid's largest speed, whose
// maximum over the output steps is U_p of Eqs. 35-36); at every step the bodies' lowest point
// (for the stage change, against the last measured height). At the end it adds
// the "boundary_height" section to the summary: the stages (approach until the lowest body
// point first reaches the projected boundary, then interaction), their wall times, Re (Eq. 35)
// and Pe (Eq. 36) with L the longest principal-axis extent of the bodies.
#include <filesystem>
#include <memory>
#include <optional>

#include "solver/common/timer.hpp"
#include "solver/io/csv_series.hpp"
#include "solver/scene/boundary_height.hpp"
#include "solver/scene/observer.hpp"
#include "solver/scene/output_schedule.hpp"

namespace rwmi::scene {

struct BoundaryReport {
  double layer_value = 0.0;     // C_0, the layer's initial concentration [kg/m^3]
  double level = 0.0;           // the crossing level, level_fraction * C_0 [kg/m^3]
  double initial_height = 0.0;  // projected h at t = 0 [m]
  double final_height = 0.0, final_height_3d = 0.0, max_height = 0.0;  // [m]
  double approach_max_change = 0.0;  // max |h - h(0)| before the interaction stage [m]
  double interaction_time = -1.0;    // [s]; < 0: the bodies never reached the boundary
  double approach_wall_s = 0.0, interaction_wall_s = 0.0;
  double peak_fluid_speed = 0.0, peak_speed_time = 0.0;            // U_p [m/s], when [s]
  double peak_speed_approach = 0.0, peak_speed_interaction = 0.0;  // per stage [m/s]
  double longest_axis = 0.0;                                       // L [m]
  double fluid_density = 0.0, dynamic_viscosity = 0.0, diffusion = 0.0;
  double final_body_bottom = 0.0;  // [m]
  double reynolds() const;         // rho_f U_p L / mu (Eq. 35)
  double peclet() const;           // U_p L / D (Eq. 36)
  std::string text() const;
  nlohmann::json to_json() const;
};

class BoundaryHeightObserver : public Observer {
 public:
  BoundaryHeightObserver(const Scene& scene, const std::filesystem::path& dir);
  const char* stage_name() const override { return "boundary"; }
  bool needs_shape_meshes() const override { return true; }
  void start(const StepView& view) override;
  bool due(long long step) const override { return step >= 0; }  // every step
  void observe(const StepView& view) override;
  void finish(RunSummary& summary) override;
  void save_state(StateWriter& out) const override;  // the report, the csv, the wall time
  void resume(const StepView& view, StateReader& in) override;
  const BoundaryReport& report() const { return report_; }

 private:
  void measure(const StepView& view, double body_bottom);
  void track_stage(const StepView& view, double body_bottom);

  const Scene& scene_;
  std::filesystem::path dir_;
  OutputSchedule schedule_;
  std::unique_ptr<io::CsvSeries> csv_;
  BoundaryReport report_;
  double last_height_ = 0.0;
  Stopwatch wall_;
  double wall_before_ = 0.0;  // wall time of the run before a restart [s]
};

// The observer when the scene asks for it (output.boundary_height), else null.
std::unique_ptr<Observer> make_boundary_observer(const Scene& scene,
                                                 const std::filesystem::path& dir);

// The lowest world z of the bodies' surface meshes (+inf without bodies), and the longest
// principal-axis extent of the shapes in use.
double lowest_body_point(const StepView& view);
double longest_body_axis(const StepView& view);

}  // namespace rwmi::scene
