# One file per contact law; each .cpp registers itself (segflow_core is linked whole-archive).
file(GLOB SEGFLOW_CONTACT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
target_sources(segflow_core PRIVATE ${SEGFLOW_CONTACT_SOURCES})
