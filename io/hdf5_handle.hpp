#pragma once
// RAII ownership of HDF5 C API identifiers. Internal to io/ (and its tests): public headers
// never expose HDF5 types.
#include <hdf5.h>

#include <string>
#include <utility>

namespace sphtask::io::h5 {

// Owns one identifier and closes it with Close; an invalid id (< 0) is held as "empty",
// so a failed H5*open can be wrapped first and tested afterwards.
template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) : id_(id) {}
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& other) noexcept {
    if (this != &other) {
      close();
      id_ = std::exchange(other.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { close(); }

  hid_t get() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }

  // Closes now; the status matters for files, whose close flushes the metadata.
  herr_t close() {
    herr_t status = 0;
    if (id_ >= 0) status = Close(std::exchange(id_, H5I_INVALID_HID));
    return status;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using File = Handle<H5Fclose>;
using Group = Handle<H5Gclose>;
using Dataset = Handle<H5Dclose>;
using Dataspace = Handle<H5Sclose>;
using Attribute = Handle<H5Aclose>;
using Type = Handle<H5Tclose>;
using Object = Handle<H5Oclose>;  // a group or dataset opened without knowing which
using PropertyList = Handle<H5Pclose>;

// Stops HDF5 printing its error stack to stderr; failures become our own one-line messages.
// Thread-safe HDF5 builds (Debian's) keep this setting per thread, so every public io/
// function calls it on entry.
void silence_errors();

// True when every link along `path` exists and the last one resolves to an object
// (false for a dangling soft link).
bool object_exists(hid_t loc, const std::string& path);

// A fixed-length, null-terminated ASCII string type of `size` bytes (at least 1), as SWIFT writes.
Type string_type(std::size_t size);

}  // namespace sphtask::io::h5
