#pragma once
// Making a written file durable: its bytes and its name survive a crash of the machine. A file is
// written under a temporary name, synced, renamed, and its directory synced, so after any crash
// the final name holds either the previous complete file or the new complete one.
#include <cstdint>
#include <string>

namespace sphtask::io {

// fsync(tmp), rename(tmp, path), fsync(directory of path). Throws OutputError naming path (tmp
// is removed then).
void commit_file(const std::string& tmp, const std::string& path);

// Writes text to path that way. Throws OutputError naming path.
void write_text_file(const std::string& path, const std::string& text);

// Free bytes for an unprivileged writer in the file system holding dir (-1 if unknown).
std::int64_t free_bytes(const std::string& dir);

// Throws OutputError naming path when the file system of its directory has fewer than `needed`
// bytes free (a full disk found before writing, not half-way through a file).
void require_space(const std::string& path, std::uint64_t needed);

}  // namespace sphtask::io
