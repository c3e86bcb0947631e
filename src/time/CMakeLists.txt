target_sources(segflow_core PRIVATE cvode_integrator.cpp)
target_sources(segflow_core PRIVATE kinsol_steady.cpp)
