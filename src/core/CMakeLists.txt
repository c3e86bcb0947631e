target_sources(segflow_core PRIVATE error.cpp params.cpp case.cpp case_paths.cpp toml_depth.cpp resource_budget.cpp)
