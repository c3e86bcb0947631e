# The models layer's sources are globbed by the top CMakeLists.txt (cmake/layers.cmake); this
# file adds only what is generated.
# The shipped parameter sets (models/parameter_sets/NAME.toml, closure.parameter_set = "NAME")
# are compiled in; editing one re-runs the configure step.
file(GLOB SEGFLOW_PARAMETER_SETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/parameter_sets/*.toml)
set(SEGFLOW_EMBEDDED_SETS "")
foreach(set_file ${SEGFLOW_PARAMETER_SETS})
  file(READ ${set_file} set_text)
  get_filename_component(set_name ${set_file} NAME_WE)
  string(APPEND SEGFLOW_EMBEDDED_SETS "    {\"${set_name}\", R\"segflow_set(${set_text})segflow_set\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${set_file})
endforeach()
configure_file(parameter_sets_embedded.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/parameter_sets_embedded.cpp @ONLY)
target_sources(segflow_models PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/parameter_sets_embedded.cpp)
