#pragma once
// The two per-realization files of the oscillating-bed runs (paper §4), written by the run's
// observer and read by the analysis. One folder per realization:
//   profile_z.csv    step,time,z,mass: one row per output step per lattice z-layer, every
//                    layer at every step (layer centre z [m], solute mass in the layer [kg]).
//   dispersion.csv   step,time,u_fluid,u_particle,solid_fraction,solute_mass,fluid_mass_change:
//                    one row per output step; u_fluid = fluid velocity along the oscillation
//                    direction averaged over the liquid volume, u_particle = body velocity along
//                    it averaged over the particle volume [m/s], solid volume fraction φ, solute
//                    mass in the domain [kg], fluid mass change since the start [kg].
#include <filesystem>
#include <vector>

namespace rwmi::study {

inline constexpr const char* kProfileFile = "profile_z.csv";
inline constexpr const char* kDispersionFile = "dispersion.csv";
inline constexpr const char* kProfileHeader = "step,time,z,mass";
inline constexpr const char* kDispersionHeader =
    "step,time,u_fluid,u_particle,solid_fraction,solute_mass,fluid_mass_change";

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
