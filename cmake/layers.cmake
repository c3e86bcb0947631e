# The layers of segflow (README, Layout), lowest first: name | folders | layers it may use | whole.
# One table for the build (CMakeLists.txt makes one static library per row, linked to the rows it
# names) and for cmake/check_layers.cmake (an #include may point only at the rows it names).
# "whole": the layer's files register themselves (closures, geometries, scenes, contact laws), so
# it is linked whole-archive and the linker keeps registrations that nothing else refers to.
set(SEGFLOW_LAYERS
  "core|src/core||"
  "time|src/time|core|"
  "io|src/io|core|"
  "models|models|core|whole"
  "measure|src/measure|core,io|"
  "dem|src/dem|core,io,measure,models|whole"
  "continuum|src/continuum|core,time,io,models,measure|whole"
  "parallel|src/parallel|core,time,io,models,measure,continuum|"
  "cli|src/cli|core,time,io,models,measure,dem,continuum,parallel|")

# segflow_layer_fields(ENTRY NAME FOLDERS DEPS WHOLE): the fields of one row, as lists.
macro(segflow_layer_fields entry name folders deps whole)
  string(REPLACE "|" ";" _f "${entry}")
  list(GET _f 0 ${name})
  list(GET _f 1 ${folders})
  list(GET _f 2 ${deps})
  list(GET _f 3 ${whole})
  string(REPLACE "," ";" ${folders} "${${folders}}")
  string(REPLACE "," ";" ${deps} "${${deps}}")
endmacro()
