#pragma once
// Side-by-side panels like the paper's Figs. 7-8: each image of a user-supplied sequence
// (e.g. experiment photos) next to the simulation snapshot nearest in time, with labels,
// plus one montage of all pairs.
#include <string>
#include <vector>

namespace rwmi::vis {

struct TimedImage {
  std::string path;
  double time = 0.0;  // seconds
};

// The simulation snapshots of a run: <run_dir>/snapshots/frames.csv (step,time,file).
std::vector<TimedImage> read_snapshot_index(const std::string& run_dir);

// A reference sequence: the PNG/JPEG files of `dir` in name order, at times t0 + i / fps.
std::vector<TimedImage> image_sequence_by_rate(const std::string& dir, double fps, double t0);
// A reference sequence from a CSV of `file,time` rows (file relative to the CSV's folder; a
// header row is skipped).
std::vector<TimedImage> image_sequence_from_csv(const std::string& csv);

// Index of the entry of `candidates` nearest in time to t (candidates non-empty).
std::size_t nearest_in_time(const std::vector<TimedImage>& candidates, double t);

struct PanelOptions {
  std::string simulation_label = "Simulation";
  std::string reference_label = "Experiment";
  int height = 360;  // pixels of each image in a panel
  int columns = 3;   // pairs per row of the montage
};

struct PanelResult {
  std::vector<std::string> panels;  // out_dir/panel_<k>.png, one per reference image
  std::string montage;              // out_dir/panels.png
  double max_time_gap = 0.0;        // largest |t_sim - t_ref| of the matched pairs
};

// Writes one panel per reference image and the montage into out_dir.
PanelResult make_panels(const std::vector<TimedImage>& simulation,
                        const std::vector<TimedImage>& reference, const std::string& out_dir,
                        const PanelOptions& options = {});

}  // namespace rwmi::vis
