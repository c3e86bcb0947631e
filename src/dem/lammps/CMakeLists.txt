# The LAMMPS bridge (issue 16): export a DEM scene as a LAMMPS deck, read LAMMPS dumps back.
target_sources(segflow_core PRIVATE dump_reader.cpp contact_translation.cpp data_file.cpp export.cpp measure.cpp
  measure_shear_cell.cpp)
