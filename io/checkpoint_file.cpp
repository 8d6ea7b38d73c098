#include "io/checkpoint_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "io/durable_file.hpp"
#include "io/error.hpp"
#include "io/hdf5_handle.hpp"
#include "io/hdf5_read.hpp"
#include "io/hdf5_write.hpp"

namespace sphtask::io {

namespace {
constexpr const char* group_name = "/Checkpoint";

// Blob names may contain '/', which HDF5 would take for groups: stored as '|'.
std::string escaped(std::string name, char from, char to) {
  for (char& c : name)
    if (c == from) c = to;
  return name;
}

// The HDF5 type of an element type, in the file (little-endian, as SWIFT and h5py write) and in
// memory; null where the file cannot hold it.
hid_t file_type(ElementType t) {
  switch (t.kind) {
    case 'f': return t.size == 8 ? H5T_IEEE_F64LE : H5I_INVALID_HID;
    case 'i':
      return t.size == 8 ? H5T_STD_I64LE : t.size == 4 ? H5T_STD_I32LE : t.size == 1 ? H5T_STD_I8LE : H5I_INVALID_HID;
    case 'u':
      return t.size == 8 ? H5T_STD_U64LE : t.size == 4 ? H5T_STD_U32LE : t.size == 1 ? H5T_STD_U8LE : H5I_INVALID_HID;
    default: return H5I_INVALID_HID;
  }
}
hid_t memory_type(ElementType t) {
  switch (t.kind) {
    case 'f': return H5T_NATIVE_DOUBLE;
    case 'i': return t.size == 8 ? H5T_NATIVE_INT64 : t.size == 4 ? H5T_NATIVE_INT32 : H5T_NATIVE_INT8;
    default: return t.size == 8 ? H5T_NATIVE_UINT64 : t.size == 4 ? H5T_NATIVE_UINT32 : H5T_NATIVE_UINT8;
  }
}

// Text as one fixed-length string (at least one character: HDF5 has no empty ones; the padding
// is NULs, which the reader strips).
h5::Type text_type(std::size_t n) {
  h5::Type t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), std::max<std::size_t>(n, 1));
  H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
  return t;
}

void write_array(hid_t group, const std::string& tmp, const NamedArray& a) {
  const std::string name = escaped(a.name, '/', '|');
  auto failed = [&] { return OutputError(fmt::format("{}: cannot write {} (disk full?)", tmp, a.name)); };
  if (a.type.kind == 's') {
    const h5::Type t = text_type(a.bytes.size());
    const h5::Dataspace space(H5Screate(H5S_SCALAR));
    const h5::Dataset d(H5Dcreate2(group, name.c_str(), t.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    std::vector<std::byte> text(a.bytes.begin(), a.bytes.end());
    text.resize(std::max<std::size_t>(text.size(), 1));  // zero-padded
    if (!d || H5Dwrite(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, text.data()) < 0) throw failed();
    return;
  }
  const hid_t ft = file_type(a.type);
  if (ft == H5I_INVALID_HID || a.bytes.size() % a.type.size != 0)
    throw std::invalid_argument(
        fmt::format("checkpoint array {}: no HDF5 type for '{}{}'", a.name, a.type.kind, a.type.size));
  const hsize_t n = a.bytes.size() / a.type.size;
  const h5::Dataspace space(H5Screate_simple(1, &n, nullptr));
  const h5::Dataset d(H5Dcreate2(group, name.c_str(), ft, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!d || (n > 0 && H5Dwrite(d.get(), memory_type(a.type), H5S_ALL, H5S_ALL, H5P_DEFAULT, a.bytes.data()) < 0))
    throw failed();
}

// The element type of a dataset's HDF5 type, or kind 0 for one a checkpoint never holds.
ElementType element_type(hid_t t) {
  const std::size_t size = H5Tget_size(t);
  switch (H5Tget_class(t)) {
    case H5T_FLOAT: return {size == 8 ? 'f' : '\0', 8};
    case H5T_INTEGER:
      if (size != 1 && size != 4 && size != 8) return {'\0', 0};
      return {H5Tget_sign(t) == H5T_SGN_2 ? 'i' : 'u', static_cast<std::uint8_t>(size)};
    case H5T_STRING: return {H5Tis_variable_str(t) > 0 ? '\0' : 's', 1};
    default: return {'\0', 0};
  }
}

void read_array(const detail::InputFile& in, hid_t group, const char* name, StoredArray& out) {
  const h5::Dataset d(H5Dopen2(group, name, H5P_DEFAULT));
  const h5::Type t(d ? H5Dget_type(d.get()) : H5I_INVALID_HID);
  const h5::Dataspace space(d ? H5Dget_space(d.get()) : H5I_INVALID_HID);
  if (!d || !t || !space) in.fail(name, "cannot be opened (damaged checkpoint?)");
  out.type = element_type(t.get());
  if (out.type.kind == 's') {
    const std::size_t n = H5Tget_size(t.get());
    if (H5Sget_simple_extent_ndims(space.get()) != 0) in.fail(name, "is not one text");
    detail::require_plausible_size(in, name, n, 1, 1);
    out.bytes.resize(n);
    if (H5Dread(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.bytes.data()) < 0)
      in.fail(name, "cannot be read (truncated checkpoint?)");
    while (!out.bytes.empty() && out.bytes.back() == std::byte{0}) out.bytes.pop_back();
    return;
  }
  if (out.type.kind == '\0') in.fail(name, "is not of a type a checkpoint holds (float64, integers or text)");
  if (H5Sget_simple_extent_ndims(space.get()) != 1) in.fail(name, "is not a 1-D array");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.get(), &n, nullptr);
  detail::require_plausible_size(in, name, n, out.type.size, out.type.size);
  out.bytes.resize(n * out.type.size);
  if (n > 0 && H5Dread(d.get(), memory_type(out.type), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.bytes.data()) < 0)
    in.fail(name, "cannot be read (truncated checkpoint?)");
}
}  // namespace

void write_checkpoint_file(const std::string& path, const std::vector<NamedArray>& arrays) {
  h5::silence_errors();
  std::uint64_t bytes = 64 << 10;  // the arrays and their metadata: a full disk is found before writing
  for (const NamedArray& a : arrays) bytes += a.bytes.size() + 1024;
  require_space(path, bytes);
  const std::string tmp = path + ".tmp";
  try {
    {
      h5::File file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
      if (!file) throw OutputError(fmt::format("{}: cannot create the checkpoint", tmp));
      {
        const h5::Group g = detail::create_group(file.get(), group_name);
        for (const NamedArray& a : arrays) write_array(g.get(), tmp, a);
      }  // every object closed before the file, so that its close is the real one
      if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0)
        throw OutputError(fmt::format("{}: cannot write (disk full?)", tmp));
      if (file.close() < 0) throw OutputError(fmt::format("{}: cannot close (disk full?)", tmp));
    }
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  commit_file(tmp, path);
}

std::map<std::string, StoredArray> read_checkpoint_file(const std::string& path) {
  h5::silence_errors();
  const detail::InputFile in = detail::open_input(path);
  detail::require_group(in, group_name);
  const h5::Group g(H5Gopen2(in.file.get(), group_name, H5P_DEFAULT));
  hsize_t count = 0;
  if (H5Gget_num_objs(g.get(), &count) < 0) in.fail(group_name, "cannot list the checkpoint's contents");
  std::map<std::string, StoredArray> out;
  for (hsize_t k = 0; k < count; ++k) {
    char name[256];
    if (H5Gget_objname_by_idx(g.get(), k, name, sizeof name) < 0) in.fail(group_name, "unreadable entry");
    read_array(in, g.get(), name, out[escaped(name, '|', '/')]);
  }
  return out;
}

}  // namespace sphtask::io
