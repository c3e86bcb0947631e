# Build-time check that #include points one way between the layers (README "Layout"):
#   core -> time, io -> models, measure, dem -> continuum -> cli
# Run as `cmake -DROOT=<source dir> -P check_layers.cmake` (the `check_layers` target does this
# on every build). A file may include headers of its own layer and of the layers listed for it;
# anything else fails the build with file:line and the rule.
cmake_minimum_required(VERSION 3.25)

# layer;folders (relative to ROOT, comma-separated);layers it may include
set(SEGFLOW_LAYERS
  "core|src/core|"
  "time|src/time|core"
  "io|src/io|core"
  "models|models|core"
  "measure|src/measure|core,io"
  "dem|src/dem|core,io,measure,models"
  "continuum|src/continuum|core,time,io,models,measure"
  "cli|src/cli|core,time,io,models,measure,dem,continuum")

# The include prefix that names each layer ("dem/engine.hpp" -> dem).
set(_prefixes core time io models measure dem continuum cli)

set(_errors "")
foreach(entry IN LISTS SEGFLOW_LAYERS)
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 layer)
  list(GET parts 1 folders)
  list(LENGTH parts n)
  set(allowed "")
  if(n GREATER 2)
    list(GET parts 2 allowed)
  endif()
  string(REPLACE "," ";" allowed "${allowed}")
  list(APPEND allowed ${layer})
  string(REPLACE "," ";" folders "${folders}")
  foreach(folder IN LISTS folders)
    file(GLOB_RECURSE sources "${ROOT}/${folder}/*.cpp" "${ROOT}/${folder}/*.hpp" "${ROOT}/${folder}/*.h")
    foreach(src IN LISTS sources)
      file(STRINGS "${src}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
      file(STRINGS "${src}" all_lines)
      foreach(line IN LISTS lines)
        if(line MATCHES "#[ \t]*include[ \t]*\"([a-z_]+)/")
          set(target "${CMAKE_MATCH_1}")
          if(target IN_LIST _prefixes AND NOT target IN_LIST allowed)
            list(FIND all_lines "${line}" idx)
            math(EXPR lineno "${idx} + 1")
            file(RELATIVE_PATH rel "${ROOT}" "${src}")
            string(REPLACE ";" ", " allowed_text "${allowed}")
            string(APPEND _errors "  ${rel}:${lineno}: ${line}\n    (layer '${layer}' may include only: ${allowed_text})\n")
          endif()
        endif()
      endforeach()
    endforeach()
  endforeach()
endforeach()

if(_errors)
  message(FATAL_ERROR "segflow layering: includes that point up or across the layers:\n${_errors}"
                      "Move the code to the right layer, or the interface below both (see README, Layout).")
endif()
