# The DEM engine; its contact laws are in contact/, its scenes in scenes/.
target_sources(segflow_core PRIVATE
  contact_law.cpp neighbour.cpp engine.cpp checkpoint.cpp impact.cpp dem_case.cpp)
