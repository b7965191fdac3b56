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
# Paper §3.2, a body settling into a dyed layer (issue 13): the reduced default scene in the
# quick tier (seconds), shapes A-C at the paper's resolution in the full tier.
foreach(tier quick full)
  rwmi_add_test(settling_layer_${tier} SOURCES test_settling_layer.cpp
    DEPS rwmi::scene LABELS ${tier})
  string(TOUPPER ${tier} upper)
  target_compile_definitions(settling_layer_${tier} PRIVATE
    RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RWMI_SETTLING_TIER_${upper}=1)
endforeach()
