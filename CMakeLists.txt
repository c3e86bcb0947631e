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
# METIS nested dissection for large KLU systems (src/time/klu_ordering.hpp), through CHOLMOD.
find_library(CHOLMOD_LIBRARY cholmod)
if(NOT CHOLMOD_LIBRARY)
  message(FATAL_ERROR "segflow needs SuiteSparse CHOLMOD (METIS ordering). Install it with:  apt-get install libsuitesparse-dev")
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

# Cases are found from the build tree and after install (see src/core/case_paths.cpp).
set(SEGFLOW_SOURCE_CASES_DIR "${CMAKE_CURRENT_SOURCE_DIR}/cases")
include(GNUInstallDirs)
set(SEGFLOW_INSTALL_CASES_DIR "${CMAKE_INSTALL_DATADIR}/segflow/cases")

# What every layer compiles against: our include roots, the build's definitions, the Debian
# libraries.
add_library(segflow_base INTERFACE)
target_include_directories(segflow_base INTERFACE
  ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR} ${KLU_INCLUDE_DIR} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(segflow_base INTERFACE
  SEGFLOW_VERSION="${PROJECT_VERSION}"
  SEGFLOW_SOURCE_CASES_DIR="${SEGFLOW_SOURCE_CASES_DIR}"
  SEGFLOW_INSTALL_CASES_DIR="${SEGFLOW_INSTALL_CASES_DIR}"
  ${HDF5_DEFINITIONS})
target_link_libraries(segflow_base INTERFACE
  SUNDIALS::cvode_shared SUNDIALS::kinsol_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared
  Eigen3::Eigen CLI11::CLI11 tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
  ${KLU_LIBRARY} ${CHOLMOD_LIBRARY}
  ${HDF5_C_LIBRARIES} PkgConfig::CAIRO OpenMP::OpenMP_CXX)

# The layers point one way (README, Layout): checked on every build, before anything compiles.
add_custom_target(check_layers COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}
                  -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/check_layers.cmake
                  COMMENT "Checking that #include points one way between the layers")

# One static library per layer (cmake/layers.cmake), from every .cpp under its folders (a new file
# is picked up without editing a list), linked to the layers below it that its row names.
# segflow::NAME is what other targets link: whole-archive for the self-registering layers.
include(cmake/layers.cmake)
set(SEGFLOW_LIBRARY_LAYERS "")
# segflow_add_layer(ENTRY): the static library segflow_NAME of one row of the table and
# segflow::NAME, what other targets link; appends NAME to SEGFLOW_LIBRARY_LAYERS.
function(segflow_add_layer entry)
  segflow_layer_fields("${entry}" name folders deps whole)
  set(sources "")
  foreach(folder IN LISTS folders)
    file(GLOB_RECURSE found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
    list(APPEND sources ${found})
  endforeach()
  add_library(segflow_${name} STATIC ${sources})
  target_link_libraries(segflow_${name} PUBLIC segflow_base)
  foreach(dep IN LISTS deps)
    target_link_libraries(segflow_${name} PUBLIC segflow::${dep})
  endforeach()
  target_compile_options(segflow_${name} PRIVATE -Wall -Wextra -Wpedantic)
  add_dependencies(segflow_${name} check_layers)
  add_library(segflow_${name}_link INTERFACE)
  if(whole)
    target_link_libraries(segflow_${name}_link INTERFACE "$<LINK_LIBRARY:WHOLE_ARCHIVE,segflow_${name}>")
  else()
    target_link_libraries(segflow_${name}_link INTERFACE segflow_${name})
  endif()
  add_library(segflow::${name} ALIAS segflow_${name}_link)
  set(SEGFLOW_LIBRARY_LAYERS ${SEGFLOW_LIBRARY_LAYERS} ${name} PARENT_SCOPE)
endfunction()

if(SEGFLOW_FUZZ)  # a separate clang build tree with only the fuzz targets (.ci/fuzz) and the core layer
  list(GET SEGFLOW_LAYERS 0 core_row)  # the lowest layer: the case parser and the --set path
  segflow_add_layer("${core_row}")
  add_subdirectory(tests/fuzz)
  return()
endif()
foreach(entry IN LISTS SEGFLOW_LAYERS)
  segflow_layer_fields("${entry}" name folders deps whole)
  if(NOT name STREQUAL "cli")  # the executable, src/cli/CMakeLists.txt
    segflow_add_layer("${entry}")
  endif()
endforeach()

# The DEM force pass calls sqrt per contact: without errno the call is one instruction, with no
# branch to the library for negative arguments (none occur). The results are the same bits.
target_compile_options(segflow_dem PRIVATE -fno-math-errno)

add_subdirectory(models)        # the shipped parameter sets, compiled into segflow_models
add_subdirectory(src/parallel)  # MPI for segflow_parallel, when OpenMPI is installed

# The link check: each layer linked whole into a program with only the layers below it, so a
# call that points up a layer fails here, at build time (cmake/link_check_main.cpp).
foreach(name IN LISTS SEGFLOW_LIBRARY_LAYERS)
  add_executable(segflow_link_check_${name} cmake/link_check_main.cpp)
  set_target_properties(segflow_link_check_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/link_check)
  get_target_property(_is_whole segflow_${name}_link INTERFACE_LINK_LIBRARIES)
  if(_is_whole MATCHES "WHOLE_ARCHIVE")
    target_link_libraries(segflow_link_check_${name} PRIVATE segflow::${name})
  else()
    target_link_libraries(segflow_link_check_${name} PRIVATE "$<LINK_LIBRARY:WHOLE_ARCHIVE,segflow_${name}>")
  endif()
endforeach()

# Every layer, for the executable, the tests and the validation programs.
add_library(segflow_all INTERFACE)
foreach(name IN LISTS SEGFLOW_LIBRARY_LAYERS)
  target_link_libraries(segflow_all INTERFACE segflow::${name})
endforeach()
add_library(segflow::all ALIAS segflow_all)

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
