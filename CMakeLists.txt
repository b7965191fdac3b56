cmake_minimum_required(VERSION 3.20)
project(rwmi VERSION 0.1.0 LANGUAGES C CXX)  # C is required by Debian's VTK (VTK::mpi)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RWMI_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(RWMI_BUILD_TESTS "Build unit, validation and regression tests" ON)
option(RWMI_BUILD_BENCHMARKS "Build benchmarks" ON)
option(RWMI_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer (scripts/dev sanitize)"
       OFF)
option(RWMI_MPI "Distributed runs with MPI (mpirun -np N rwmi run), when MPI is found" ON)
option(RWMI_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang; implies RWMI_SANITIZE)"
       OFF)

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel IOXML IOGeometry IOPLY FiltersCore
  FiltersGeneral FiltersGeometry FiltersSources ImagingCore IOImage RenderingCore
  RenderingOpenGL2 RenderingFreeType RenderingAnnotation InteractionStyle ChartsCore
  ViewsContext2D RenderingContextOpenGL2 IOOggTheora)
if(RWMI_MPI)
  find_package(MPI COMPONENTS CXX)  # optional: without it rwmi runs on one rank
  if(NOT MPI_CXX_FOUND)
    message(STATUS "MPI not found: rwmi runs on one rank (install libopenmpi-dev for mpirun)")
  endif()
endif()
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

# Warnings and optimisation shared by every rwmi target.
add_library(rwmi_options INTERFACE)
target_compile_options(rwmi_options INTERFACE -Wall -Wextra -Wpedantic -Wno-unknown-pragmas
  $<$<CONFIG:Release>:-O3 -fno-math-errno>)
if(RWMI_NATIVE)
  target_compile_options(rwmi_options INTERFACE -march=native)
endif()
target_include_directories(rwmi_options INTERFACE ${PROJECT_SOURCE_DIR})
if(RWMI_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RWMI_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(RWMI_SANITIZE ON)
  # Coverage feedback in every rwmi library; the fuzz executables link libFuzzer itself.
  target_compile_options(rwmi_options INTERFACE -fsanitize=fuzzer-no-link)
endif()
if(RWMI_SANITIZE)
  # Any report stops the program (no recovery), so a test or a fuzz run cannot pass over it.
  target_compile_options(rwmi_options INTERFACE -fsanitize=address,undefined
    -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  target_link_options(rwmi_options INTERFACE -fsanitize=address,undefined)
endif()
# Eigen's OpenMP-parallel matrix products block their sums by the thread count, so results
# (e.g. the sphero-metaball core fit) would change with it; rwmi parallelises its own loops.
target_compile_definitions(rwmi_options INTERFACE EIGEN_DONT_PARALLELIZE)

# rwmi_add_module(NAME SOURCES... [DEPS ...]): one static library per solver module.
function(rwmi_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(rwmi_${name} STATIC ${M_SOURCES})
  target_link_libraries(rwmi_${name} PUBLIC rwmi_options ${M_DEPS})
  add_library(rwmi::${name} ALIAS rwmi_${name})
endfunction()

add_subdirectory(solver)
add_subdirectory(vis)
add_subdirectory(pipelines)

if(RWMI_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
