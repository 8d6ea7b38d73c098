# The IC reader's fuzz target (clang, libFuzzer): configure with CC=clang CXX=clang++
# -DSPHTASK_FUZZ=ON -DSPHTASK_SANITIZE=address,undefined,fuzzer-no-link; tests/fuzz/corpus holds
# the seeds (valid and broken files) and any input that once crashed (kept as regressions);
# tests/fuzz/run replays them, fuzzes, and sorts the crashes into ours and libhdf5's.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SPHTASK_FUZZ needs clang with libFuzzer (CC=clang-14 CXX=clang++-14)")
endif()
add_executable(fuzz_ic_reader fuzz_ic_reader.cpp)
target_link_libraries(fuzz_ic_reader PRIVATE sphtask_io sphtask_flags)
target_link_options(fuzz_ic_reader PRIVATE -fsanitize=fuzzer)
