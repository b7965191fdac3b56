// rwmi panel OUTDIR --images DIR [--times CSV | --fps F --t0 T]: side-by-side panels (paper
// Figs. 7-8) of each reference image next to the run's snapshot nearest in time, written to
// OUTDIR/panels/panel_<k>.png and the montage OUTDIR/panels/panels.png.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "pipelines/rwmi/commands.hpp"
#include "vis/panel.hpp"

namespace rwmi {
namespace {

struct PanelArguments {
  std::string out_dir, images, times;
  double fps = 0.0, t0 = 0.0;
  std::string simulation_label = "Simulation", reference_label = "Experiment";
  int height = 360, columns = 3;
};

int panel(const PanelArguments& a) {
  namespace fs = std::filesystem;
  if (!fs::exists(fs::path(a.out_dir) / "snapshots" / "frames.csv"))
    throw InputError("OUTDIR", a.out_dir, "a run folder holding snapshots/frames.csv");
  if (a.times.empty() == (a.fps <= 0.0))
    throw InputError("--times/--fps", a.times.empty() ? format_number(a.fps) : a.times,
                     "either --times CSV (file,time rows) or --fps > 0 with --images");
  if (a.height < 16 || a.height > 4096)
    throw InputError("--height", std::to_string(a.height), "an integer in [16, 4096]");
  if (a.columns < 1 || a.columns > 64)
    throw InputError("--columns", std::to_string(a.columns), "an integer in [1, 64]");
  std::vector<vis::TimedImage> reference;
  try {
    reference = a.times.empty() ? vis::image_sequence_by_rate(a.images, a.fps, a.t0)
                                : vis::image_sequence_from_csv(a.times);
  } catch (const std::runtime_error& e) {
    throw InputError(a.times.empty() ? "--images" : "--times", a.times.empty() ? a.images : a.times,
                     e.what());
  }
  vis::PanelOptions options;
  options.simulation_label = a.simulation_label;
  options.reference_label = a.reference_label;
  options.height = a.height;
  options.columns = a.columns;
  const auto result = vis::make_panels(vis::read_snapshot_index(a.out_dir), reference,
                                       (fs::path(a.out_dir) / "panels").string(), options);
  std::printf("panels: %zu pairs, montage %s, largest time gap %s s\n", result.panels.size(),
              result.montage.c_str(), format_number(result.max_time_gap).c_str());
  return kExitOk;
}

}  // namespace

void register_panel_command(CLI::App& app, CommandStatus& status) {
  auto args = std::make_shared<PanelArguments>();
  CLI::App* sub = app.add_subcommand(
      "panel", "side-by-side panels: reference images next to the snapshots nearest in time");
  sub->add_option("OUTDIR", args->out_dir, "run output folder (with snapshots/)")->required();
  sub->add_option("--images", args->images, "folder of reference PNG/JPEG images (name order)");
  sub->add_option("--times", args->times, "CSV of file,time rows (instead of --images/--fps)");
  sub->add_option("--fps", args->fps, "frame rate of the --images sequence [1/s]");
  sub->add_option("--t0", args->t0, "time of the first --images image [s] (default 0)");
  sub->add_option("--sim-label", args->simulation_label, "label of the simulation side");
  sub->add_option("--ref-label", args->reference_label, "label of the reference side");
  sub->add_option("--height", args->height, "image height in a panel [px] (default 360)");
  sub->add_option("--columns", args->columns, "pairs per montage row (default 3)");
  sub->callback([args, &status]() { run_reporting_errors(status, [&] { return panel(*args); }); });
}

}  // namespace rwmi
