# CLI tests run the built rwmi program as a separate process.
if(TARGET rwmi)
  rwmi_add_test(test_rwmi_cli SOURCES test_rwmi_cli.cpp LABELS unit)
  target_compile_definitions(test_rwmi_cli PRIVATE RWMI_BINARY="$<TARGET_FILE:rwmi>"
    RWMI_SCENES_DIR="${PROJECT_SOURCE_DIR}/pipelines/scenes")
  add_dependencies(test_rwmi_cli rwmi)
  target_include_directories(test_rwmi_cli PRIVATE ${PROJECT_SOURCE_DIR})
  # The bad-input reproducers of issue 16 (tests/data/bad_input).
  rwmi_add_test(test_bad_input SOURCES test_bad_input.cpp LABELS unit)
  target_compile_definitions(test_bad_input PRIVATE RWMI_BINARY="$<TARGET_FILE:rwmi>"
    RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(RWMI_SANITIZE)  # the rwmi it runs is an AddressSanitizer build
    target_compile_definitions(test_bad_input PRIVATE RWMI_ASAN=1)
  endif()
  target_include_directories(test_bad_input PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(test_bad_input rwmi)
endif()
# The dispersion analysis of issue 14 (pipelines/study): the library on synthetic input, and
# `rwmi study analyse` as a process.
if(TARGET rwmi_study)
  rwmi_add_test(test_study_analysis SOURCES test_study_analysis.cpp DEPS rwmi::study LABELS unit)
  target_include_directories(test_study_analysis PRIVATE ${PROJECT_SOURCE_DIR})
endif()
if(TARGET rwmi)
  rwmi_add_test(test_study_cli SOURCES test_study_cli.cpp DEPS rwmi::common LABELS unit)
  target_compile_definitions(test_study_cli PRIVATE RWMI_BINARY="$<TARGET_FILE:rwmi>")
  target_include_directories(test_study_cli PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(test_study_cli rwmi)
endif()
# Crash safety (issue 16): SIGKILL at random moments, a full disk, an unwritable folder.
if(TARGET rwmi)
  rwmi_add_test(test_crash_safety SOURCES test_crash_safety.cpp
    DEPS rwmi::io VTK::IOXML VTK::CommonDataModel LABELS unit)
  target_compile_definitions(test_crash_safety PRIVATE RWMI_BINARY="$<TARGET_FILE:rwmi>"
    RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(test_crash_safety PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(test_crash_safety rwmi)
endif()
# The Pareto study's library (issue 15): front, files, child protocol and runner.
if(TARGET rwmi_pareto)
  rwmi_add_test(test_pareto SOURCES test_pareto.cpp DEPS rwmi::pareto LABELS unit)
endif()
# `rwmi check` against the coupled stability map, `rwmi study stability`'s input errors
# (issue 15).
if(TARGET rwmi)
  rwmi_add_test(test_stability_cli SOURCES test_stability_cli.cpp
    DEPS rwmi::coupling nlohmann_json::nlohmann_json LABELS unit)
  target_compile_definitions(test_stability_cli PRIVATE RWMI_BINARY="$<TARGET_FILE:rwmi>"
    RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(test_stability_cli PRIVATE ${PROJECT_SOURCE_DIR})
  add_dependencies(test_stability_cli rwmi)
endif()
