target_sources(segflow_core PRIVATE fv_system.cpp cvode_integrator.cpp)
target_sources(segflow_core PRIVATE kinsol_steady.cpp)
