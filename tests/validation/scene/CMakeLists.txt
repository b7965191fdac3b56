# Scene-level validation of the DEM (dry pours run through rwmi's time loop): quick tier in CI,
# the 500-particle demo of issue 5 in the full tier.
if(NOT TARGET rwmi_scene)
  return()
endif()
foreach(tier quick full)
  rwmi_add_test(scene_validation_${tier} SOURCES test_pour.cpp
    DEPS rwmi::scene VTK::IOXML LABELS ${tier})
  string(TOUPPER ${tier} upper)
  target_compile_definitions(scene_validation_${tier} PRIVATE
    RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RWMI_POUR_TIER_${upper}=1)
endforeach()
