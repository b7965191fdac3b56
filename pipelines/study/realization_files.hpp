#pragma once
// The two per-realization files of the oscillating-bed runs (paper §4), written by the run's
// observer (output.dispersion; formats in solver/scene/dispersion_files.hpp) and read by the
// analysis. One folder per realization.
#include <filesystem>
#include <vector>

#include "solver/scene/dispersion_files.hpp"

namespace rwmi::study {

using scene::kDispersionFile;
using scene::kDispersionHeader;
using scene::kProfileFile;
using scene::kProfileHeader;

// The z-profile of one output step: layer centres (increasing) and the solute mass in each.
struct ProfileFrame {
  long step = 0;
  double time = 0.0;         // [s]
  std::vector<double> z;     // [m]
  std::vector<double> mass;  // [kg]
};

struct DispersionSeries {
  std::vector<long> step;
  std::vector<double> time, u_fluid, u_particle, solid_fraction, solute_mass, fluid_mass_change;
  std::size_t size() const { return step.size(); }
};

// Reads folder/profile_z.csv: rows grouped by step in file order, layers sorted by z within a
// step. InputError (naming the file) for a missing file or column, a step whose rows are not
// contiguous, or a repeated layer.
std::vector<ProfileFrame> read_profile_z(const std::filesystem::path& folder);

// Reads folder/dispersion.csv (InputError naming the file as above; at least one row).
DispersionSeries read_dispersion(const std::filesystem::path& folder);

// Writers of the same formats (temporary name + rename), e.g. for synthetic inputs.
void write_profile_z(const std::filesystem::path& folder, const std::vector<ProfileFrame>& frames);
void write_dispersion(const std::filesystem::path& folder, const DispersionSeries& series);

}  // namespace rwmi::study
