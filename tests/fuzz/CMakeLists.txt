# Fuzzing (tests/fuzz/README.md). The entry points are two small libraries (the mesh one needs
# only the imaging module); the corpus replay test runs in every build (unit tier), the
# libFuzzer executables only with -DRWMI_FUZZ=ON (clang).
if(NOT TARGET rwmi_scene OR NOT TARGET rwmi_imaging)
  return()
endif()
add_library(rwmi_fuzz_scene_entry STATIC fuzz_scene_entry.cpp)
target_link_libraries(rwmi_fuzz_scene_entry PUBLIC rwmi::scene)
target_compile_definitions(rwmi_fuzz_scene_entry PRIVATE RWMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_library(rwmi_fuzz_mesh_entry STATIC fuzz_mesh_entry.cpp)
target_link_libraries(rwmi_fuzz_mesh_entry PUBLIC rwmi::imaging)

rwmi_add_test(fuzz_test_corpus SOURCES test_fuzz_corpus.cpp
  DEPS rwmi_fuzz_scene_entry rwmi_fuzz_mesh_entry LABELS unit)
target_compile_definitions(fuzz_test_corpus PRIVATE
  RWMI_FUZZ_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/corpus")

if(RWMI_FUZZ)
  foreach(target scene mesh)
    add_executable(rwmi-fuzz-${target} fuzz_${target}.cpp)
    target_link_libraries(rwmi-fuzz-${target} PRIVATE rwmi_fuzz_${target}_entry)
    target_link_options(rwmi-fuzz-${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
