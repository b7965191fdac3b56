#pragma once
// The runs of `rwmi study oscillator` (paper §4): one run of the embedded oscillator scene per
// shape and realization, in <out>/runs/<shape>/r<k>/, reusing a finished run whose scene is
// the same; then the per-run figures the study reports beside the analysis (the stroke, peak
// body speed, particle Re and lattice velocity that the paper's choices of Eq. 37 give).
#include <filesystem>
#include <string>
#include <vector>

namespace rwmi {

// The shapes of the paper's study, in its order.
inline const std::vector<std::string> kOscillatorShapes = {"sphere", "A", "B", "C", "D"};

struct OscillatorStudyPlan {
  bool quick = false;
  std::vector<std::string> shapes = kOscillatorShapes;
  int realizations = 3;
  std::filesystem::path out = "study_oscillator";
  std::vector<std::string> overrides;  // --set key.path=value, applied to every run
  int threads = -1;                    // < 0: the scene's numerics.threads
  bool quiet = false;
};

// One finished realization and what its dispersion.csv and summary.json say about it.
struct OscillatorRun {
  std::string shape;
  int realization = 0;
  std::filesystem::path dir;
  std::filesystem::path shape_file;
  double equivalent_radius = 0.0;  // R of the bodies [m]
  bool reused = false;
  std::string failure;  // non-empty: the run stopped with this numerical error (exit 3)
  double wall_s = 0.0;  // the run's own wall time (summary.json)
  long long steps = 0;
  double peak_body_speed = 0.0;        // max |<u_p>| over the output times [m/s]
  double stroke = 0.0;                 // peak-to-peak bed displacement over the last period [m]
  double particle_reynolds = 0.0;      // peak_body_speed * 2R / nu
  double lattice_velocity = 0.0;       // peak_body_speed * dt / dx
  double max_fluid_mass_change = 0.0;  // max |fluid mass change| / fluid mass
  bool ledger_balanced = false;
  double max_overlap_ratio = 0.0;  // largest DEM overlap / R_s
};

// The shape file of a study shape name (sphere, A, B, C, D): data/particles/<name>.json in the
// source tree; InputError for another name.
std::filesystem::path oscillator_shape_file(const std::string& shape);

// Runs (or reuses) every realization of every shape. A run that stops with a NumericalError
// (exit 3) is recorded in its `failure` and the others go on; InputError is thrown.
std::vector<OscillatorRun> run_oscillator_cases(const OscillatorStudyPlan& plan);

// <out>/runs.csv: one row per realization with the figures above.
void write_runs_table(const std::vector<OscillatorRun>& runs, const std::filesystem::path& file);

}  // namespace rwmi
