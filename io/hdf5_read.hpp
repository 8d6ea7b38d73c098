#pragma once
// Reading the objects of an input file; every failure is an InputError
// "<file>: <object>: <problem>" (see io/error.hpp).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/hdf5_handle.hpp"

namespace sphtask::io::detail {

// Throws InputError "<path>: <object>: <problem>", or "<path>: <problem>" when object is empty.
[[noreturn]] void fail_input(const std::string& path, std::string_view object,
                             std::string_view problem);

// An input file opened read-only, named by its path in messages.
struct InputFile {
  std::string path;
  h5::File file;

  [[noreturn]] void fail(std::string_view object, std::string_view problem) const {
    fail_input(path, object, problem);
  }
  bool has(const std::string& object) const { return h5::object_exists(file.get(), object); }
};

// Opens `path`, telling apart a missing file, a directory, an unreadable, empty, non-HDF5
// and a truncated or corrupt file.
InputFile open_input(const std::string& path);

// Throws unless `name` exists and is a group.
void require_group(const InputFile& in, const std::string& name);

// Fails unless `count` elements of `stored_size` bytes could come from this file and
// `memory_size`-byte copies of them fit in this machine's memory: a corrupt header can
// declare any shape, and the reader must refuse it before allocating.
void require_plausible_size(const InputFile& in, std::string_view object, std::uint64_t count,
                            std::size_t stored_size, std::size_t memory_size);

// The values of attribute `name` of the object `owner` (scalar or 1-D, any numeric type,
// converted); nullopt when the attribute is absent.
std::optional<std::vector<double>> read_attribute(const InputFile& in, const std::string& owner,
                                                  const std::string& name);
std::optional<std::vector<std::int64_t>> read_int_attribute(const InputFile& in,
                                                            const std::string& owner,
                                                            const std::string& name);

// A whole dataset, row-major, with its shape.
template <class T>
struct Array {
  std::vector<T> values;
  std::vector<hsize_t> dims;
};

// Rows first .. first + count - 1 of a dataset, by hyperslab (each MPI rank its share).
struct Rows {
  std::uint64_t first = 0, count = 0;
};

// Any numeric type as double; any integer type as int64 (unsigned values above 2^63 - 1
// are rejected rather than wrapped). With rows, only those (dims stays the whole shape).
Array<double> read_doubles(const InputFile& in, const std::string& name, std::optional<Rows> rows = {});
Array<std::int64_t> read_ints(const InputFile& in, const std::string& name, std::optional<Rows> rows = {});

}  // namespace sphtask::io::detail
