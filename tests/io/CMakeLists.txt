# tests/io: the HDF5 IC reader and snapshot writer.
sphtask_test(test_io
  SOURCES test_support.cpp test_bad_input.cpp test_ic_reader.cpp test_snapshot_writer.cpp test_swift_files.cpp
  LIBS sphtask_io HDF5::HDF5)
target_compile_definitions(test_io PRIVATE SPHTASK_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
