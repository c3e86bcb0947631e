# DEM scenes: one file per scene, named after the scene it registers (impact.cpp registers
# `impact`, ...), plus the helpers they share (scene_common, probes). A scene too large for one
# file keeps its phases in a folder of its name (shear_cell/: spec, build, record, drive, report).
# Globbed recursively: a new scene is a new file (or folder) here.
file(GLOB_RECURSE SEGFLOW_SCENE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(segflow_core PRIVATE ${SEGFLOW_SCENE_SOURCES})
