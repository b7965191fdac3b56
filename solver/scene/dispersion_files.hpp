#pragma once
// The two files of output.dispersion (paper §4), one folder per run: written by
// DispersionObserver (dispersion_observer.hpp), read by the analysis of pipelines/study.
//   profile_z.csv    step,time,z,mass: one row per written step per lattice z-layer, every
//                    layer at every step (layer centre z [m], solute mass in the layer [kg]).
//   dispersion.csv   step,time,u_fluid,u_particle,solid_fraction,solute_mass,fluid_mass_change:
//                    one row per written step; u_fluid = fluid velocity along the oscillation
//                    direction averaged over the liquid volume, u_particle = body velocity along
//                    it averaged over the particle volume [m/s], solid volume fraction φ, solute
//                    mass in the domain [kg], fluid mass change since the start [kg].
namespace rwmi::scene {

inline constexpr const char* kProfileFile = "profile_z.csv";
inline constexpr const char* kDispersionFile = "dispersion.csv";
inline constexpr const char* kProfileHeader = "step,time,z,mass";
inline constexpr const char* kDispersionHeader =
    "step,time,u_fluid,u_particle,solid_fraction,solute_mass,fluid_mass_change";

}  // namespace rwmi::scene
