# Physics modules never link each other; only coupling/ and scene/ join them.
foreach(module common shape lbm dem rwm imaging coupling io scene)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
