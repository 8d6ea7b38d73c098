// libFuzzer target for the IC reader: any bytes, read as an initial-conditions file, must give
// either particles or an InputError; never a crash, a hang or a leak.
// Built with -DSPHTASK_FUZZ=ON by clang; run by tests/fuzz/run (corpus replay, fuzzing, triage).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "io/error.hpp"
#include "io/ic_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The reader takes a path: the input goes to a file in memory-backed /dev/shm, a new name for
  // each input, as HDF5 may keep a corrupt file it failed to close open under its old name.
  static unsigned long long serial = 0;
  const std::string path = "/dev/shm/sphtask_fuzz_" + std::to_string(getpid()) + "_" +
                           std::to_string(serial++) + ".hdf5";
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  try {
    const sphtask::io::InitialConditions ic = sphtask::io::read_ic(path);
    if (ic.n != ic.m.size() || ic.n != ic.x[0].size()) __builtin_trap();  // a reader contract broken
  } catch (const sphtask::io::InputError&) {
  }
  std::remove(path.c_str());
  return 0;
}
