#include "io/checkpoint_file.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>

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
}  // namespace

void write_checkpoint_file(const std::string& path, const std::vector<NamedBytes>& blobs) {
  h5::silence_errors();
  std::uint64_t bytes = 64 << 10;  // the blobs and their metadata: a full disk is found before writing
  for (const NamedBytes& b : blobs) bytes += b.bytes.size() + 1024;
  require_space(path, bytes);
  const std::string tmp = path + ".tmp";
  try {
    {
      h5::File file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
      if (!file) throw OutputError(fmt::format("{}: cannot create the checkpoint", tmp));
      {
        const h5::Group g = detail::create_group(file.get(), group_name);
        for (const NamedBytes& b : blobs) {
          const hsize_t n = b.bytes.size();
          const h5::Dataspace space(H5Screate_simple(1, &n, nullptr));
          const h5::Dataset d(H5Dcreate2(g.get(), escaped(b.name, '/', '|').c_str(), H5T_STD_U8LE, space.get(),
                                         H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
          if (!d || (n > 0 && H5Dwrite(d.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.bytes.data()) < 0))
            throw OutputError(fmt::format("{}: cannot write {} (disk full?)", tmp, b.name));
        }
      }  // every object closed before the file, so that its close is the real one
      if (H5Fflush(file.get(), H5F_SCOPE_GLOBAL) < 0) throw OutputError(fmt::format("{}: cannot write (disk full?)", tmp));
      if (file.close() < 0) throw OutputError(fmt::format("{}: cannot close (disk full?)", tmp));
    }
  } catch (const OutputError&) {
    std::remove(tmp.c_str());
    throw;
  }
  commit_file(tmp, path);
}

std::map<std::string, std::vector<std::byte>> read_checkpoint_file(const std::string& path) {
  h5::silence_errors();
  const detail::InputFile in = detail::open_input(path);
  detail::require_group(in, group_name);
  const h5::Group g(H5Gopen2(in.file.get(), group_name, H5P_DEFAULT));
  hsize_t count = 0;
  if (H5Gget_num_objs(g.get(), &count) < 0) in.fail(group_name, "cannot list the checkpoint's contents");
  std::map<std::string, std::vector<std::byte>> out;
  for (hsize_t k = 0; k < count; ++k) {
    char name[256];
    if (H5Gget_objname_by_idx(g.get(), k, name, sizeof name) < 0) in.fail(group_name, "unreadable entry");
    const h5::Dataset d(H5Dopen2(g.get(), name, H5P_DEFAULT));
    const h5::Dataspace space(H5Dget_space(d.get()));
    if (!d || !space || H5Sget_simple_extent_ndims(space.get()) != 1) in.fail(name, "is not a byte array");
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space.get(), &n, nullptr);
    detail::require_plausible_size(in, name, n, 1, 1);
    std::vector<std::byte>& bytes = out[escaped(name, '|', '/')];
    bytes.resize(n);
    if (n > 0 && H5Dread(d.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) < 0)
      in.fail(name, "cannot be read (truncated checkpoint?)");
  }
  return out;
}

}  // namespace sphtask::io
