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
# Issue 15: every shipped scene runs only the stages it needs and peaks within 20 % of rwmi
# check's memory estimate (a few steps each through the executable; the §4 full size in full).
if(TARGET rwmi)
  foreach(tier quick full)
    add_executable(memory_estimate_${tier} test_memory_estimate.cpp)
    target_link_libraries(memory_estimate_${tier} PRIVATE GTest::gtest_main
      nlohmann_json::nlohmann_json)
    string(TOUPPER ${tier} upper)
    target_compile_definitions(memory_estimate_${tier} PRIVATE RWMI_BINARY="$<TARGET_FILE:rwmi>"
      RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RWMI_MEMORY_TIER_${upper}=1)
    target_include_directories(memory_estimate_${tier} PRIVATE ${PROJECT_SOURCE_DIR})
    add_dependencies(memory_estimate_${tier} rwmi)
    gtest_discover_tests(memory_estimate_${tier} PROPERTIES LABELS ${tier} TIMEOUT 900
      ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE" DISCOVERY_TIMEOUT 60)
  endforeach()
endif()
