#pragma once
// Checkpoint files: named byte blobs in an HDF5 file (one uint8 dataset each), written under a
// temporary name, synced and renamed when complete, so a crash never leaves a file that looks whole.
// What the blobs mean is the engine's business; the file only keeps the bytes exactly.
#include <cstddef>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace sphtask::io {

struct NamedBytes {
  std::string name;
  std::span<const std::byte> bytes;
};

// Throws OutputError naming the path on failure; the previous file of that name is kept.
void write_checkpoint_file(const std::string& path, const std::vector<NamedBytes>& blobs);

// Throws InputError naming the path (missing, not a checkpoint, truncated).
std::map<std::string, std::vector<std::byte>> read_checkpoint_file(const std::string& path);

}  // namespace sphtask::io
