#include "io/hdf5_write.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

#include "io/error.hpp"

namespace sphtask::io::detail {
namespace {

void check(herr_t status, const std::string& what) {
  if (status < 0) throw OutputError(fmt::format("cannot write {}", what));
}

void write_attribute(hid_t loc, const std::string& name, hid_t file_type, hid_t memory_type,
                     hsize_t count, const void* data) {
  const h5::Dataspace space(H5Screate_simple(1, &count, nullptr));
  const h5::Attribute attribute(
      H5Acreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attribute) throw OutputError(fmt::format("cannot create attribute \"{}\"", name));
  check(H5Awrite(attribute.get(), memory_type, data), fmt::format("attribute \"{}\"", name));
}

// The dataset creation properties: contiguous (H5P_DEFAULT) without compression, else chunks of
// up to 2^16 rows through the shuffle and deflate filters (SWIFT's Snapshots:compression).
h5::PropertyList creation(int rank, const hsize_t* dims, int deflate, const std::string& name) {
  if (deflate <= 0 || dims[0] == 0) return h5::PropertyList();
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) <= 0)
    throw OutputError(fmt::format("dataset {}: this HDF5 library has no deflate filter for compression", name));
  h5::PropertyList p(H5Pcreate(H5P_DATASET_CREATE));
  const hsize_t chunk[2] = {std::min<hsize_t>(dims[0], 1 << 16), rank > 1 ? dims[1] : 1};
  if (!p || H5Pset_chunk(p.get(), rank, chunk) < 0 || H5Pset_shuffle(p.get()) < 0 ||
      H5Pset_deflate(p.get(), static_cast<unsigned>(deflate)) < 0)
    throw OutputError(fmt::format("dataset {}: cannot set up compression", name));
  return p;
}

hid_t or_default(const h5::PropertyList& p) { return p ? p.get() : H5P_DEFAULT; }

h5::Dataset write_dataset(hid_t loc, const std::string& name, hid_t file_type, hid_t memory_type,
                          int rank, const hsize_t* dims, const void* data, int deflate) {
  const h5::Dataspace space(H5Screate_simple(rank, dims, nullptr));
  const h5::PropertyList dcpl = creation(rank, dims, deflate, name);
  h5::Dataset dataset(
      H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, or_default(dcpl), H5P_DEFAULT));
  if (!dataset) throw OutputError(fmt::format("cannot create dataset {}", name));
  if (dims[0] > 0)
    check(H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          fmt::format("dataset {}", name));
  return dataset;
}

}  // namespace

h5::Group create_group(hid_t loc, const std::string& name) {
  h5::Group group(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!group) throw OutputError(fmt::format("cannot create group {}", name));
  return group;
}

void write_attribute(hid_t loc, const std::string& name, std::span<const double> values) {
  write_attribute(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.size(), values.data());
}
void write_attribute(hid_t loc, const std::string& name, std::span<const float> values) {
  write_attribute(loc, name, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, values.size(), values.data());
}
void write_attribute(hid_t loc, const std::string& name, std::span<const std::int32_t> values) {
  write_attribute(loc, name, H5T_STD_I32LE, H5T_NATIVE_INT32, values.size(), values.data());
}
void write_attribute(hid_t loc, const std::string& name, std::span<const std::uint32_t> values) {
  write_attribute(loc, name, H5T_STD_U32LE, H5T_NATIVE_UINT32, values.size(), values.data());
}
void write_attribute(hid_t loc, const std::string& name, std::span<const std::int64_t> values) {
  write_attribute(loc, name, H5T_STD_I64LE, H5T_NATIVE_INT64, values.size(), values.data());
}

void write_attribute(hid_t loc, const std::string& name, const std::string& text) {
  const h5::Type type = h5::string_type(text.size());
  const h5::Dataspace space(H5Screate(H5S_SCALAR));
  const h5::Attribute attribute(
      H5Acreate2(loc, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  if (!attribute) throw OutputError(fmt::format("cannot create attribute \"{}\"", name));
  // An empty string is stored as one NUL byte: HDF5 has no zero-size string type.
  check(H5Awrite(attribute.get(), type.get(), text.c_str()), fmt::format("attribute \"{}\"", name));
}

h5::Dataset write_dataset(hid_t loc, const std::string& name, const double* data, hsize_t n,
                          hsize_t ncomp, int deflate) {
  const hsize_t dims[2] = {n, ncomp};
  return write_dataset(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, ncomp == 1 ? 1 : 2, dims,
                       data, deflate);
}

h5::Dataset write_dataset_chunked(hid_t loc, const std::string& name, hsize_t n, hsize_t ncomp,
                                  const std::function<void(std::size_t, std::size_t, double*)>& fill, int deflate) {
  const int rank = ncomp == 1 ? 1 : 2;
  const hsize_t dims[2] = {n, ncomp};
  const h5::Dataspace file_space(H5Screate_simple(rank, dims, nullptr));
  const h5::PropertyList dcpl = creation(rank, dims, deflate, name);
  h5::Dataset dataset(H5Dcreate2(loc, name.c_str(), H5T_IEEE_F64LE, file_space.get(), H5P_DEFAULT, or_default(dcpl),
                                 H5P_DEFAULT));
  if (!dataset) throw OutputError(fmt::format("cannot create dataset {}", name));
  constexpr hsize_t chunk = 1 << 16;  // rows per write: 1.5 MB for 3-vectors
  std::vector<double> buffer(std::min<hsize_t>(n, chunk) * ncomp);
  for (hsize_t first = 0; first < n; first += chunk) {
    const hsize_t count[2] = {std::min(chunk, n - first), ncomp};
    const hsize_t start[2] = {first, 0};
    fill(first, count[0], buffer.data());
    check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr),
          fmt::format("dataset {}", name));
    const h5::Dataspace memory_space(H5Screate_simple(rank, count, nullptr));
    check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, memory_space.get(), file_space.get(), H5P_DEFAULT,
                   buffer.data()),
          fmt::format("dataset {}", name));
  }
  return dataset;
}

h5::Dataset write_dataset(hid_t loc, const std::string& name, const std::int64_t* ids, hsize_t n, int deflate) {
  return write_dataset(loc, name, H5T_STD_U64LE, H5T_NATIVE_INT64, 1, &n, ids, deflate);
}

void create_soft_link(hid_t loc, const std::string& target, const std::string& name) {
  check(H5Lcreate_soft(target.c_str(), loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT),
        fmt::format("soft link {} -> {}", name, target));
}

}  // namespace sphtask::io::detail
