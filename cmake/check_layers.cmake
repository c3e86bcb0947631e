# Build-time check that #include points one way between the layers (README "Layout"; the table is
# cmake/layers.cmake). Run as `cmake -DROOT=<source dir> -P check_layers.cmake` (the `check_layers`
# target does this on every build). A file may include headers of its own layer and of the layers
# its row names; anything else fails the build with file:line and the rule. The link check
# (segflow_link_check_*, CMakeLists.txt) catches what an include cannot show: a call upwards.
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/layers.cmake)

# The include prefix that names each layer ("dem/engine.hpp" -> dem).
set(_prefixes "")
foreach(entry IN LISTS SEGFLOW_LAYERS)
  segflow_layer_fields("${entry}" layer folders allowed whole)
  list(APPEND _prefixes ${layer})
endforeach()

set(_errors "")
foreach(entry IN LISTS SEGFLOW_LAYERS)
  segflow_layer_fields("${entry}" layer folders allowed whole)
  list(APPEND allowed ${layer})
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
