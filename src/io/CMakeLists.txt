target_sources(segflow_core PRIVATE hdf5_file.cpp progress.cpp png_image.cpp atomic_file.cpp output_generation.cpp readable_json.cpp)
target_sources(segflow_core PRIVATE xdmf_writer.cpp)  # XDMF sidecars (tumbler)
