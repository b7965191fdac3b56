# CLI tests run the built rwmi program as a separate process.
if(TARGET rwmi)
  rwmi_add_test(test_rwmi_cli SOURCES test_rwmi_cli.cpp LABELS unit)
  target_compile_definitions(test_rwmi_cli PRIVATE RWMI_BINARY="$<TARGET_FILE:rwmi>"
    RWMI_SCENES_DIR="${PROJECT_SOURCE_DIR}/pipelines/scenes")
  add_dependencies(test_rwmi_cli rwmi)
endif()
