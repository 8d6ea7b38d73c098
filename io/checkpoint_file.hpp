#pragma once
// Checkpoint files: named, typed arrays in an HDF5 file (one dataset each, of the array's own
// HDF5 type: float64, integers of a given width and sign, or text), written under a temporary
// name, synced and renamed when complete, so a crash never leaves a file that looks whole. What
// the arrays mean is the engine's business; the file keeps their values and types exactly, in a
// form any HDF5 reader shows as what they are (h5dump, h5py).
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace sphtask::io {

// An element type as numpy spells it: kind 'f' (float), 'i' (signed), 'u' (unsigned) or 's'
// (text, one byte per character), and the size in bytes.
struct ElementType {
  char kind = 'u';
  std::uint8_t size = 1;
  friend bool operator==(const ElementType&, const ElementType&) = default;
};

struct NamedArray {
  std::string name;
  ElementType type;
  std::span<const std::byte> bytes;  // the elements in this machine's byte order
};

struct StoredArray {
  ElementType type;
  std::vector<std::byte> bytes;
};

// Throws OutputError naming the path on failure; the previous file of that name is kept.
// Throws std::invalid_argument for a type the file cannot hold (a bug of the caller).
void write_checkpoint_file(const std::string& path, const std::vector<NamedArray>& arrays);

// Throws InputError naming the path (missing, not a checkpoint, truncated, a dataset of a type
// that is none of the above).
std::map<std::string, StoredArray> read_checkpoint_file(const std::string& path);

}  // namespace sphtask::io
