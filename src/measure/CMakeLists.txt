# Measurement shared by the continuum and the DEM: IS boxes and the intensity of segregation.
target_sources(segflow_core PRIVATE intensity.cpp tumbler_boxes.cpp)
