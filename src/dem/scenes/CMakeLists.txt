# DEM scenes: one file per scene, named after the scene it registers (impact.cpp registers
# `impact`, ...), plus the helpers they share (scene_common, probes). Globbed: a new scene is a
# new file here.
file(GLOB SEGFLOW_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(segflow_core PRIVATE ${SEGFLOW_SCENE_SOURCES})
