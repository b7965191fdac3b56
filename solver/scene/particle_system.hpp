#pragma once
// The DEM of a scene (paper §2.2): its configuration from the validated scene (the particles
// section, the numerics.dem_* keys, walls on every non-periodic domain face) and the system
// with every body placed.
#include <memory>

#include "solver/dem/dem_system.hpp"
#include "solver/scene/scene.hpp"

namespace rwmi::scene {

// The DEM configuration (time step: particles.dem_dt once set; else a placeholder of 1 s).
dem::DemConfig dem_config(const Scene& scene);

// The system with the scene's shapes and bodies (null without particles).
std::unique_ptr<dem::DemSystem> make_dem_system(const Scene& scene);

// Solid fraction of the settled bed, sampled in the central 60 % of the domain across gravity
// and between 20 % and 80 % of the bed height (the mean top of the highest 10 % of
// particles); NaN when gravity is zero or not along an axis.
struct BedReport {
  double packing_fraction = 0.0;
  double bed_height = 0.0;  // [m] from the floor the gravity points to
};
BedReport bed_packing(const dem::DemSystem& dem, const Scene& scene, int samples = 40000);

}  // namespace rwmi::scene
