# On-demand: the PNG of the reduced thesis Fig. 4.5 (fig45.sh writes the CSV, this draws it).
add_executable(dem_scenes_plot_fig45 plot_fig45.cpp)
target_link_libraries(dem_scenes_plot_fig45 PRIVATE segflow::all)
