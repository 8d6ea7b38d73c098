#include "io/hdf5_handle.hpp"

#include <algorithm>

namespace sphtask::io::h5 {

void silence_errors() {
  // HDF5 1.10 cannot close a file whose final flush failed (a full disk): the file stays open,
  // half closed, and the library's exit handler crashes closing it again. Without that handler
  // (set before the library's first use) such a file is left to the operating system; every
  // other file is closed by its owner before exit.
  static const bool no_exit_handler = H5dont_atexit() >= 0;
  (void)no_exit_handler;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

bool object_exists(hid_t loc, const std::string& path) {
  // Test each prefix "/a", "/a/b", ...: H5Lexists fails (rather than says no) past a missing group.
  std::size_t end = 0;
  do {
    end = path.find('/', end + 1);
    const std::string prefix = path.substr(0, end);
    if (prefix != "/" && H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
  } while (end != std::string::npos);
  return H5Oexists_by_name(loc, path.c_str(), H5P_DEFAULT) > 0;
}

Type string_type(std::size_t size) {
  Type type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type.get(), std::max<std::size_t>(size, 1));
  H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
  H5Tset_cset(type.get(), H5T_CSET_ASCII);
  return type;
}

}  // namespace sphtask::io::h5
