# Image-regression tests (label `image`): canonical scenes vs PNG baselines in baselines/.
# Refresh the baselines: RWMI_REFRESH_BASELINES=1 ctest --test-dir <build> -L image
if(TARGET rwmi_vis)
  rwmi_add_test(image_regression
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/test_image_regression.cpp ${CMAKE_CURRENT_LIST_DIR}/scenes.cpp
    DEPS rwmi::vis rwmi::shape_mesh LABELS image)
  set_target_properties(image_regression PROPERTIES ENABLE_EXPORTS ON)
  target_compile_definitions(image_regression PRIVATE
    RWMI_BASELINE_DIR="${CMAKE_CURRENT_LIST_DIR}/baselines"
    RWMI_IMAGE_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
endif()
