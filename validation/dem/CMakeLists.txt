# DEM measurement programs (not run by ctest): heap allocations in the steady step loop.
add_executable(segflow_dem_alloc bench_alloc.cpp)
target_link_libraries(segflow_dem_alloc PRIVATE segflow::all)
