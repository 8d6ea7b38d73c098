#pragma once
// Errors raised by io/: one line that names the file, the dataset or attribute, and the particle.
#include <stdexcept>
#include <string>

namespace sphtask::io {

// Something is wrong with an input file (missing, malformed, inconsistent, unphysical values).
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An output could not be written (unwritable directory, disk full, HDF5 failure while writing).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace sphtask::io
