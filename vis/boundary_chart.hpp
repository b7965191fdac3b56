#pragma once
// The h(t) chart of the paper's §3.2 (Figs. 10-12): the boundary heights a run wrote to
// boundary_height.csv (solver/scene/boundary_observer.hpp), projected and 3D, in mm against
// time, with an optional experiment curve (a CSV with `time,height` columns, SI units)
// overlaid as points. Also an observer that draws it at the end of a run.
#include <filesystem>
#include <string>

#include "solver/scene/observer.hpp"
#include "vis/chart.hpp"

namespace rwmi::vis {

// Series y(x) of two named columns of a CSV with a header row, scaled by `y_scale`; rows whose
// y is not a number (e.g. "nan") are skipped. Throws InputError naming the file and the column.
Series read_csv_series(const std::string& csv, const std::string& x_column,
                       const std::string& y_column, double y_scale = 1.0);

// The chart of a run's boundary_height.csv, with `experiment_csv` overlaid when non-empty.
ChartSpec boundary_height_chart(const std::string& run_csv, const std::string& experiment_csv,
                                const std::string& title);

// Draws <dir>/boundary_height.png from <dir>/boundary_height.csv when the run ends.
class BoundaryChartObserver : public scene::Observer {
 public:
  BoundaryChartObserver(std::filesystem::path dir, std::string title)
      : dir_(std::move(dir)), title_(std::move(title)) {}
  const char* stage_name() const override { return "chart"; }
  bool due(long long) const override { return false; }
  void observe(const scene::StepView&) override {}
  void finish(scene::RunSummary& summary) override;

 private:
  std::filesystem::path dir_;
  std::string title_;
};

}  // namespace rwmi::vis
