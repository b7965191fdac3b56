# DEM validation: contact geometry of the shipped particle shapes (data/particles) against
# brute-force sampling over random relative poses: 200 poses in the quick tier (CI), 3000 in
# the full tier (ctest -L full).
if(NOT TARGET rwmi_dem)
  return()
endif()
foreach(tier quick full)
  rwmi_add_test(dem_validation_contact_shapes_${tier} SOURCES test_dem_contact_shapes.cpp
    DEPS rwmi::dem LABELS ${tier})
  if(tier STREQUAL "quick")
    set(poses 200)
    set(suite DemContactShapesQuick)
  else()
    set(poses 3000)
    set(suite DemContactShapesFull)
  endif()
  target_compile_definitions(dem_validation_contact_shapes_${tier} PRIVATE
    RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}" RWMI_DEM_POSE_COUNT=${poses} RWMI_DEM_SUITE=${suite})
endforeach()
