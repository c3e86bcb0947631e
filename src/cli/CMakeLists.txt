# The executable is thin: main.cpp plus one file per subcommand (cmd_*.cpp, self-registering).
file(GLOB SEGFLOW_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(segflow ${SEGFLOW_CLI_SOURCES})
target_link_libraries(segflow PRIVATE segflow::all)
set_target_properties(segflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
