add_executable(bench_shear_cell bench_shear_cell.cpp)
target_link_libraries(bench_shear_cell PRIVATE segflow::all benchmark::benchmark)
add_executable(speed_accuracy_shear_cell speed_accuracy_shear_cell.cpp)
target_link_libraries(speed_accuracy_shear_cell PRIVATE segflow::all)
# Fill-reducing orderings of the tumbler's Newton matrix (KLU directly; METIS through CHOLMOD).
add_executable(ordering_tumbler ordering_tumbler.cpp)
target_link_libraries(ordering_tumbler PRIVATE segflow::all)
