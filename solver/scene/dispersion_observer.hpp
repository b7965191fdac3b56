#pragma once
// The paper's §4 measurement as an observer of the run (output.dispersion): at each of its
// steps one block of <dir>/profile_z.csv -- the solute mass in every lattice layer along z, the
// profile whose Gaussian width sigma(t) gives the dispersion coefficient (Eq. 38) -- and one row
// of <dir>/dispersion.csv with the velocities of Eq. 39 along the oscillation direction: the
// fluid's, averaged over the liquid volume, and the bodies', averaged over the particle volume
// (Derksen's definitions), the solid volume fraction phi of Eq. 40, the solute mass present and
// the fluid's mass change since the start. pipelines/study reads both files.
#include <filesystem>
#include <memory>

#include "solver/io/csv_series.hpp"
#include "solver/scene/observer.hpp"
#include "solver/scene/output_schedule.hpp"

namespace rwmi::scene {

// One row of dispersion.csv.
struct DispersionSample {
  double u_fluid = 0.0;     // <u . d> over the fluid nodes [m/s]
  double u_particle = 0.0;  // sum V_b v_b . d / sum V_b [m/s]
  double solid_fraction = 0.0;
  double solute_mass = 0.0;        // [kg]
  double fluid_mass_change = 0.0;  // [kg], since the start
};

// Solute mass per z layer of the grid (n[2] layers of height dx from grid.lo.z).
std::vector<double> solute_mass_per_layer(const StepView& view);
DispersionSample sample_dispersion(const StepView& view, const Vec3& direction);

class DispersionObserver : public Observer {
 public:
  DispersionObserver(const Scene& scene, const std::filesystem::path& dir);
  const char* stage_name() const override { return "dispersion"; }
  void start(const StepView& view) override;
  bool due(long long step) const override { return schedule_.writes_at(step); }
  void observe(const StepView& view) override;
  void save_state(StateWriter& out) const override;  // the lengths of the two series
  void resume(const StepView& view, StateReader& in) override;

 private:
  const Scene& scene_;
  std::filesystem::path dir_;
  OutputSchedule schedule_;
  std::unique_ptr<io::CsvSeries> profile_, velocities_;
};

// The observer when the scene asks for it (output.dispersion), else null.
std::unique_ptr<Observer> make_dispersion_observer(const Scene& scene,
                                                   const std::filesystem::path& dir);

}  // namespace rwmi::scene
