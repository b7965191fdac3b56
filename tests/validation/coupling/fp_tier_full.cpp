#include <gtest/gtest.h>

#include "tests/validation/coupling/fluid_particle_validation.hpp"

namespace rwmi::validation {

// Full tier: the convergence in the radius, a = 4, 6, 8, 12 at every Phi of Zick & Homsy's
// table up to 0.216 (Phi = 0.001: a = 4 and 6 only, L = 64 and 97; a = 12 would need
// L = 193), each within 2 % at a = 12 (at Phi = 0.001: 3 % at a = 6); coarser radii reported.
const FluidParticleTier kFluidParticleTier = {
    "full",
    {{0.001, 4.0, 0.0},
     {0.001, 6.0, 0.03},
     {0.027, 4.0, 0.0},
     {0.027, 6.0, 0.0},
     {0.027, 8.0, 0.0},
     {0.027, 12.0, 0.02},
     {0.064, 4.0, 0.0},
     {0.064, 6.0, 0.0},
     {0.064, 8.0, 0.0},
     {0.064, 12.0, 0.02},
     {0.125, 4.0, 0.0},
     {0.125, 6.0, 0.0},
     {0.125, 8.0, 0.0},
     {0.125, 12.0, 0.02},
     {0.216, 4.0, 0.0},
     {0.216, 6.0, 0.0},
     {0.216, 8.0, 0.0},
     {0.216, 12.0, 0.02}},
    8.0,
    {{0.027, 6.0, 0.0}, {0.027, 12.0, 0.02}, {0.125, 8.0, 0.0}, {0.125, 12.0, 0.02}},
    {6.0, 0.5, {3.0, 4.0, 5.0}},
    // walls, measured: ibb +1.8 %, linear +2.1 % at a = 6 (quick, a = 3: +1.1 / +1.2 %). The
    // difference grows with resolution, so it is not the scheme's: Faxen's series at lambda =
    // 0.5 is itself uncertain by about its last kept term, 0.169 lambda^5 = 1 % of 1/K.
    0.03};

TEST(FluidParticleValidationFull, SphereArrayDragMatchesZickHomsy) {
  validate_sphere_array();
}
TEST(FluidParticleValidationFull, MovingSphereDragIsGalileanInvariant) {
  validate_galilean_invariance();
}
TEST(FluidParticleValidationFull, SpinningSphereTorqueMatchesHofmann) {
  validate_rotating_sphere();
}
TEST(FluidParticleValidationFull, SphereBetweenWallsMatchesFaxen) {
  validate_sphere_between_walls();
}

}  // namespace rwmi::validation
