#include "io/hdf5_read.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <algorithm>
#include <iterator>
#include <limits>

#include <unistd.h>

#include "io/error.hpp"

namespace sphtask::io::detail {

void fail_input(const std::string& path, std::string_view object, std::string_view problem) {
  if (object.empty()) throw InputError(fmt::format("{}: {}", path, problem));
  throw InputError(fmt::format("{}: {}: {}", path, object, problem));
}

InputFile open_input(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) fail_input(path, "", fmt::format("cannot be opened ({})", ec.message()));
  if (!fs::exists(st)) fail_input(path, "", "no such file");
  if (fs::is_directory(st)) fail_input(path, "", "is a directory, not a file");
  if (!fs::is_regular_file(st)) fail_input(path, "", "is not a regular file");
  // Probe with stdio first: HDF5 reports an unreadable file no differently from a corrupt one.
  std::FILE* probe = std::fopen(path.c_str(), "rb");
  if (probe == nullptr)
    fail_input(path, "", fmt::format("cannot be read ({})", std::strerror(errno)));
  std::fclose(probe);
  if (fs::file_size(path, ec) == 0) fail_input(path, "", "is empty, not an HDF5 file");

  InputFile in{path, h5::File(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT))};
  if (!in.file) {
    if (H5Fis_hdf5(path.c_str()) > 0) fail_input(path, "", "HDF5 file is truncated or corrupt");
    fail_input(path, "", "is not an HDF5 file");
  }
  return in;
}

void require_group(const InputFile& in, const std::string& name) {
  if (!in.has(name)) in.fail(name, "missing group");
  const h5::Object object(H5Oopen(in.file.get(), name.c_str(), H5P_DEFAULT));
  if (!object) in.fail(name, "cannot be opened (file corrupt?)");
  if (H5Iget_type(object.get()) != H5I_GROUP) in.fail(name, "is not a group");
}

// Deflate, HDF5's strongest standard filter, stops near 1032:1, hence the factor.
void require_plausible_size(const InputFile& in, std::string_view object, std::uint64_t count,
                            std::size_t stored_size, std::size_t memory_size) {
  hsize_t file_bytes = 0;
  if (H5Fget_filesize(in.file.get(), &file_bytes) < 0) in.fail(object, "cannot size the file");
  const double declared = static_cast<double>(count) * static_cast<double>(std::max<std::size_t>(stored_size, 1));
  if (declared > 1100.0 * static_cast<double>(file_bytes) + 4096.0)
    in.fail(object, fmt::format("declares {} elements, more than the {}-byte file can hold (file "
                                "corrupt?)",
                                count, file_bytes));
  const double needed = static_cast<double>(count) * static_cast<double>(memory_size);
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_size = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page_size > 0 && needed > static_cast<double>(pages) * static_cast<double>(page_size))
    in.fail(object, fmt::format("needs {:.3g} GiB to read, more than this machine's memory",
                                needed / (1024.0 * 1024.0 * 1024.0)));
}

namespace {

// An opened dataset or attribute (one of the two), with its type and shape.
struct Source {
  std::string object;  // for messages
  h5::Dataset dataset;
  h5::Attribute attribute;
  h5::Type type;
  h5::Dataspace space;

  herr_t read(hid_t memory_type, void* buffer) const {
    if (dataset) return H5Dread(dataset.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer);
    return H5Aread(attribute.get(), memory_type, buffer);
  }
  // Rows first .. first + count - 1 of a dataset (all of every further dimension).
  herr_t read_rows(hid_t memory_type, void* buffer, const std::vector<hsize_t>& dims, Rows rows) const {
    std::vector<hsize_t> start(dims.size(), 0), count(dims);
    start[0] = rows.first;
    count[0] = rows.count;
    const h5::Dataspace file(H5Scopy(space.get()));
    if (!file || H5Sselect_hyperslab(file.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0)
      return -1;
    const h5::Dataspace memory(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr));
    if (!memory) return -1;
    return H5Dread(dataset.get(), memory_type, memory.get(), file.get(), H5P_DEFAULT, buffer);
  }
};

const char* class_name(H5T_class_t c) {
  switch (c) {
    case H5T_INTEGER:
      return "integer";
    case H5T_FLOAT:
      return "floating-point";
    case H5T_STRING:
      return "string";
    case H5T_COMPOUND:
      return "compound";
    case H5T_ENUM:
      return "enum";
    case H5T_ARRAY:
      return "array";
    case H5T_VLEN:
      return "variable-length";
    case H5T_REFERENCE:
      return "reference";
    case H5T_OPAQUE:
      return "opaque";
    case H5T_BITFIELD:
      return "bitfield";
    default:
      return "unknown";
  }
}

std::vector<hsize_t> dims_of(const InputFile& in, const Source& s) {
  const int rank = H5Sget_simple_extent_ndims(s.space.get());
  if (rank < 0) in.fail(s.object, "cannot read its shape");
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(s.space.get(), dims.data(), nullptr);
  return dims;
}

// Only the standard layouts: HDF5's soft conversion of a hand-made (or corrupt) number layout has
// memory errors of its own, and no IC writer makes one.
bool is_standard_number(hid_t type) {
  static const hid_t standard[] = {
      H5T_IEEE_F32LE, H5T_IEEE_F32BE, H5T_IEEE_F64LE, H5T_IEEE_F64BE, H5T_STD_I8LE,  H5T_STD_I8BE,
      H5T_STD_U8LE,   H5T_STD_U8BE,   H5T_STD_I16LE,  H5T_STD_I16BE,  H5T_STD_U16LE, H5T_STD_U16BE,
      H5T_STD_I32LE,  H5T_STD_I32BE,  H5T_STD_U32LE,  H5T_STD_U32BE,  H5T_STD_I64LE, H5T_STD_I64BE,
      H5T_STD_U64LE,  H5T_STD_U64BE};
  return std::any_of(std::begin(standard), std::end(standard),
                     [type](hid_t t) { return H5Tequal(type, t) > 0; });
}

void require_class(const InputFile& in, const Source& s, bool allow_float) {
  const H5T_class_t c = H5Tget_class(s.type.get());
  if (c != H5T_INTEGER && !(allow_float && c == H5T_FLOAT))
    in.fail(s.object, fmt::format("has {} type, expected {}", class_name(c),
                                  allow_float ? "numbers (integer or floating-point)" : "integers"));
  if (!is_standard_number(s.type.get()))
    in.fail(s.object, fmt::format("has a non-standard {}-byte {} layout, expected IEEE 32/64-bit "
                                  "floats or 8-64-bit integers",
                                  H5Tget_size(s.type.get()), class_name(c)));
}

template <class T>
std::vector<T> read_all(const InputFile& in, const Source& s, hid_t memory_type, std::optional<Rows> rows = {}) {
  hssize_t count = H5Sget_simple_extent_npoints(s.space.get());
  if (count < 0) in.fail(s.object, "cannot read its shape");
  if (rows) {
    const std::vector<hsize_t> dims = dims_of(in, s);
    if (dims.empty() || rows->first + rows->count > dims[0]) return {};  // (the caller's shape check says why)
    hssize_t row = 1;
    for (std::size_t k = 1; k < dims.size(); ++k) row *= static_cast<hssize_t>(dims[k]);
    count = static_cast<hssize_t>(rows->count) * row;
    require_plausible_size(in, s.object, static_cast<std::uint64_t>(count), H5Tget_size(s.type.get()), sizeof(T));
    std::vector<T> values(static_cast<std::size_t>(count));
    if (count > 0 && s.read_rows(memory_type, values.data(), dims, *rows) < 0)
      in.fail(s.object, "cannot read the data (file truncated or corrupt?)");
    return values;
  }
  require_plausible_size(in, s.object, static_cast<std::uint64_t>(count), H5Tget_size(s.type.get()),
                         sizeof(T));
  std::vector<T> values(static_cast<std::size_t>(count));
  if (count > 0 && s.read(memory_type, values.data()) < 0)
    in.fail(s.object, "cannot read the data (file truncated or corrupt?)");
  return values;
}

std::vector<double> read_as_doubles(const InputFile& in, const Source& s, std::optional<Rows> rows = {}) {
  require_class(in, s, true);
  return read_all<double>(in, s, H5T_NATIVE_DOUBLE, rows);
}

std::vector<std::int64_t> read_as_ints(const InputFile& in, const Source& s, bool allow_float,
                                       std::optional<Rows> rows = {}) {
  require_class(in, s, allow_float);
  const bool unsigned64 = H5Tget_class(s.type.get()) == H5T_INTEGER &&
                          H5Tget_sign(s.type.get()) == H5T_SGN_NONE &&
                          H5Tget_size(s.type.get()) == 8;
  if (!unsigned64) return read_all<std::int64_t>(in, s, H5T_NATIVE_INT64, rows);
  // HDF5 would clip values above INT64_MAX silently, which could fake duplicate IDs.
  const std::vector<std::uint64_t> raw = read_all<std::uint64_t>(in, s, H5T_NATIVE_UINT64, rows);
  std::vector<std::int64_t> values(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      in.fail(s.object,
              fmt::format("value {} at index {} exceeds the signed 64-bit range", raw[i], i));
    values[i] = static_cast<std::int64_t>(raw[i]);
  }
  return values;
}

std::optional<Source> open_attribute(const InputFile& in, const std::string& owner,
                                     const std::string& name) {
  const hid_t file = in.file.get();
  if (H5Aexists_by_name(file, owner.c_str(), name.c_str(), H5P_DEFAULT) <= 0) return std::nullopt;
  Source s;
  s.object = owner + "/" + name;
  s.attribute =
      h5::Attribute(H5Aopen_by_name(file, owner.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  if (!s.attribute) in.fail(s.object, "cannot be opened (file corrupt?)");
  s.type = h5::Type(H5Aget_type(s.attribute.get()));
  s.space = h5::Dataspace(H5Aget_space(s.attribute.get()));
  if (dims_of(in, s).size() > 1) in.fail(s.object, "must be a scalar or a 1-D array");
  return s;
}

Source open_dataset(const InputFile& in, const std::string& name) {
  if (!in.has(name)) in.fail(name, "missing dataset");
  Source s;
  s.object = name;
  {
    const h5::Object object(H5Oopen(in.file.get(), name.c_str(), H5P_DEFAULT));
    if (!object) in.fail(name, "cannot be opened (file corrupt?)");
    if (H5Iget_type(object.get()) != H5I_DATASET) in.fail(name, "is not a dataset");
  }
  s.dataset = h5::Dataset(H5Dopen2(in.file.get(), name.c_str(), H5P_DEFAULT));
  if (!s.dataset) in.fail(name, "cannot be opened (file corrupt?)");
  s.type = h5::Type(H5Dget_type(s.dataset.get()));
  s.space = h5::Dataspace(H5Dget_space(s.dataset.get()));
  return s;
}

}  // namespace

std::optional<std::vector<double>> read_attribute(const InputFile& in, const std::string& owner,
                                                  const std::string& name) {
  const std::optional<Source> s = open_attribute(in, owner, name);
  if (!s) return std::nullopt;
  return read_as_doubles(in, *s);
}

std::optional<std::vector<std::int64_t>> read_int_attribute(const InputFile& in,
                                                            const std::string& owner,
                                                            const std::string& name) {
  const std::optional<Source> s = open_attribute(in, owner, name);
  if (!s) return std::nullopt;
  return read_as_ints(in, *s, true);
}

Array<double> read_doubles(const InputFile& in, const std::string& name, std::optional<Rows> rows) {
  const Source s = open_dataset(in, name);
  return {read_as_doubles(in, s, rows), dims_of(in, s)};
}

Array<std::int64_t> read_ints(const InputFile& in, const std::string& name, std::optional<Rows> rows) {
  const Source s = open_dataset(in, name);
  return {read_as_ints(in, s, false, rows), dims_of(in, s)};
}

}  // namespace sphtask::io::detail
