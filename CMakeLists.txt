cmake_minimum_required(VERSION 3.25)
project(segflow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SEGFLOW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SEGFLOW_BUILD_BENCHMARKS "Build Google Benchmark programs" ON)
option(SEGFLOW_FUZZ "Build the libFuzzer targets (clang) instead of segflow" OFF)
option(SEGFLOW_SANITIZE "Build everything with -fsanitize=address,undefined (.ci/sanitize)" OFF)
if(SEGFLOW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every dependency comes from Debian; a missing one names its apt package.
macro(segflow_require pkg aptname)
  find_package(${pkg} ${ARGN} QUIET)
  if(NOT ${pkg}_FOUND)
    message(FATAL_ERROR "segflow needs ${pkg}. Install it with:  apt-get install ${aptname}")
  endif()
endmacro()

segflow_require(SUNDIALS libsundials-dev CONFIG)
if(SUNDIALS_VERSION VERSION_LESS 6.4)
  message(FATAL_ERROR "segflow needs SUNDIALS >= 6.4 (found ${SUNDIALS_VERSION}); apt-get install libsundials-dev")
endif()
if(NOT TARGET SUNDIALS::sunlinsolklu_shared)
  message(FATAL_ERROR "SUNDIALS was built without KLU. Install: apt-get install libsundials-dev libsuitesparse-dev")
endif()
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse)
find_library(KLU_LIBRARY klu)
if(NOT KLU_INCLUDE_DIR OR NOT KLU_LIBRARY)
  message(FATAL_ERROR "segflow needs SuiteSparse KLU. Install it with:  apt-get install libsuitesparse-dev")
endif()
segflow_require(Eigen3 libeigen3-dev CONFIG)
segflow_require(CLI11 libcli11-dev CONFIG)
segflow_require(tomlplusplus libtomlplusplus-dev CONFIG)
segflow_require(nlohmann_json nlohmann-json3-dev CONFIG)
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 COMPONENTS C QUIET)
if(NOT HDF5_FOUND)
  message(FATAL_ERROR "segflow needs HDF5 (C API). Install it with:  apt-get install libhdf5-dev")
endif()
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(CAIRO IMPORTED_TARGET cairo)
endif()
if(NOT CAIRO_FOUND)
  message(FATAL_ERROR "segflow needs cairo for PNG pictures. Install it with:  apt-get install libcairo2-dev pkg-config")
endif()
find_package(OpenMP QUIET)
if(NOT OpenMP_CXX_FOUND)
  message(FATAL_ERROR "segflow needs OpenMP. Install it with:  apt-get install libomp-dev (or use g++'s libgomp)")
endif()

if(SEGFLOW_FUZZ)  # a separate clang build tree with only the fuzz targets (.ci/fuzz)
  find_package(tomlplusplus REQUIRED CONFIG)
  add_subdirectory(tests/fuzz)
  return()
endif()

# Cases are found from the build tree and after install (see src/core/case_paths.cpp).
set(SEGFLOW_SOURCE_CASES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/cases")
include(GNUInstallDirs)
set(SEGFLOW_INSTALL_CASES_DIR "${CMAKE_INSTALL_DATADIR}/segflow/cases")

# segflow_core: all physics, numerics and I/O. Static, linked whole so that the
# self-registering models (one file each) are never dropped by the linker.
add_library(segflow_core STATIC)
target_include_directories(segflow_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR} ${KLU_INCLUDE_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(segflow_core PUBLIC
  SEGFLOW_VERSION="${PROJECT_VERSION}"
  SEGFLOW_SOURCE_CASES_DIR="${SEGFLOW_SOURCE_CASES_DIR}"
  SEGFLOW_INSTALL_CASES_DIR="${SEGFLOW_INSTALL_CASES_DIR}"
  ${HDF5_DEFINITIONS})
target_link_libraries(segflow_core PUBLIC
  SUNDIALS::cvode_shared SUNDIALS::kinsol_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared
  Eigen3::Eigen CLI11::CLI11 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  ${HDF5_C_LIBRARIES} PkgConfig::CAIRO OpenMP::OpenMP_CXX)
target_compile_options(segflow_core PRIVATE -Wall -Wextra -Wpedantic)

# The layers point one way (README, Layout): checked on every build, before anything compiles.
add_custom_target(check_layers COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}
                  -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layers.cmake
                  COMMENT "Checking that #include points one way between the layers")
add_dependencies(segflow_core check_layers)

add_library(segflow_core_whole INTERFACE)
target_link_libraries(segflow_core_whole INTERFACE "$<LINK_LIBRARY:WHOLE_ARCHIVE,segflow_core>")
add_library(segflow::core ALIAS segflow_core_whole)

# Each folder adds its own sources: touching one folder adds one piece.
foreach(dir src/core src/time src/measure src/continuum src/io src/dem src/dem/scenes src/dem/contact src/dem/lammps models src/parallel)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

add_subdirectory(src/cli)

install(TARGETS segflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY cases/ DESTINATION ${SEGFLOW_INSTALL_CASES_DIR} FILES_MATCHING PATTERN "*.toml")

if(SEGFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SEGFLOW_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/validation/CMakeLists.txt)
  add_subdirectory(validation)
endif()
