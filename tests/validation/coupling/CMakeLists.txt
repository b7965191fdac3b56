# Solute-body interaction through the scene time loop (issue 12, validations 4 and 5): a body
# driven through a solute cloud, and thread-count bit identity of a coupled scene.
if(NOT TARGET rwmi_scene)
  return()
endif()
rwmi_add_test(coupling_validation_driven_body SOURCES test_driven_body.cpp
  DEPS rwmi::scene LABELS quick)
target_compile_definitions(coupling_validation_driven_body PRIVATE
  RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
