# io/: HDF5 initial conditions and snapshots, YAML parameter files. Knows HDF5 and YAML, not TBB;
# includes nothing from engine/ or tasks/.
add_library(sphtask_io STATIC
  hdf5_handle.cpp
  hdf5_read.cpp
  hdf5_write.cpp
  ic_header.cpp
  ic_reader.cpp
  checkpoint_file.cpp
  durable_file.cpp
  parameter_file.cpp
  particle_checks.cpp
  snapshot_writer.cpp
  xdmf_writer.cpp)
target_link_libraries(sphtask_io PUBLIC sphtask_flags PRIVATE HDF5::HDF5 fmt::fmt yaml-cpp)
