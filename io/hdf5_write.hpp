#pragma once
// Writing groups, attributes and datasets in the types SWIFT uses. Failures throw
// OutputError naming the object; write_snapshot prefixes the file name.
#include <cstdint>
#include <span>
#include <functional>
#include <string>

#include "io/hdf5_handle.hpp"

namespace sphtask::io::detail {

h5::Group create_group(hid_t loc, const std::string& name);

// 1-D numeric attributes: double -> F64LE, float -> F32LE, int32 -> I32LE, uint32 -> U32LE,
// int64 -> I64LE.
void write_attribute(hid_t loc, const std::string& name, std::span<const double> values);
void write_attribute(hid_t loc, const std::string& name, std::span<const float> values);
void write_attribute(hid_t loc, const std::string& name, std::span<const std::int32_t> values);
void write_attribute(hid_t loc, const std::string& name, std::span<const std::uint32_t> values);
void write_attribute(hid_t loc, const std::string& name, std::span<const std::int64_t> values);
// A 1-element array, as SWIFT stores its scalars.
template <class T>
void write_scalar(hid_t loc, const std::string& name, T value) {
  write_attribute(loc, name, std::span<const T>(&value, 1));
}
// A scalar fixed-length string attribute.
void write_attribute(hid_t loc, const std::string& name, const std::string& text);

// deflate: 0 stores a dataset contiguous; 1-9 in chunks through the shuffle and deflate filters.
// An n (ncomp == 1) or n x ncomp dataset from row-major `data`, stored as F64LE.
h5::Dataset write_dataset(hid_t loc, const std::string& name, const double* data, hsize_t n,
                          hsize_t ncomp, int deflate = 0);
// n IDs stored as U64LE, as SWIFT does.
h5::Dataset write_dataset(hid_t loc, const std::string& name, const std::int64_t* ids, hsize_t n, int deflate = 0);
// An n x ncomp double dataset (n when ncomp == 1) written in chunks of rows that fill(first,
// count, buffer) produces, so the values never exist all at once in memory.
h5::Dataset write_dataset_chunked(hid_t loc, const std::string& name, hsize_t n, hsize_t ncomp,
                                  const std::function<void(std::size_t, std::size_t, double*)>& fill,
                                  int deflate = 0);

void create_soft_link(hid_t loc, const std::string& target, const std::string& name);

}  // namespace sphtask::io::detail
