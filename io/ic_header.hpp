#pragma once
// The /Header of a SWIFT / Gadget IC or snapshot, parsed and checked.
#include <array>
#include <cstddef>
#include <cstdint>

#include "io/hdf5_read.hpp"

namespace sphtask::io::detail {

struct IcHeader {
  int dimension = 3;
  std::array<double, 3> box{};
  double time = 0;
  bool entropy_given = false;
  std::size_t n = 0;      // gas particles, NumPart_Total[0] with its high word
  std::uint64_t others = 0;  // particles of the other types (1-5 or 1-6), which are not read
  double mass_table = 0;  // MassTable[0], 0 when absent
};

// Throws InputError for a missing /Header, BoxSize or NumPart_Total, wrong entry counts,
// BoxSize <= 0, zero gas particles, NumPart_ThisFile != NumPart_Total, NumFilesPerSnapshot != 1,
// Dimension not 1, 2 or 3, and non-finite values.
IcHeader read_ic_header(const InputFile& in);

}  // namespace sphtask::io::detail
