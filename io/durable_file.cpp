#include "io/durable_file.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "io/error.hpp"

namespace sphtask::io {

namespace {
// fsync of a file or directory opened read-only (Linux allows both).
bool sync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0 || errno == EINVAL;  // EINVAL: a file system without fsync
  ::close(fd);
  return ok;
}

std::string directory_of(const std::string& path) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  return dir.empty() ? std::string(".") : dir.string();
}
}  // namespace

void commit_file(const std::string& tmp, const std::string& path) {
  auto fail = [&](const std::string& what) {
    std::remove(tmp.c_str());
    throw OutputError(fmt::format("{}: {}", path, what));
  };
  if (!sync_path(tmp)) fail(fmt::format("cannot sync {} to disk ({})", tmp, std::strerror(errno)));
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail(fmt::format("cannot rename {} to it ({})", tmp, std::strerror(errno)));
  if (!sync_path(directory_of(path))) throw OutputError(fmt::format("{}: cannot sync its directory ({})", path, std::strerror(errno)));
}

void write_text_file(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw OutputError(fmt::format("{}: cannot write ({})", path, std::strerror(errno)));
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int saved = errno;
  if (std::fclose(f) != 0 || !written) {
    std::remove(tmp.c_str());
    throw OutputError(fmt::format("{}: cannot write ({})", path, std::strerror(written ? errno : saved)));
  }
  commit_file(tmp, path);
}

std::int64_t free_bytes(const std::string& dir) {
  struct statvfs s {};
  if (::statvfs(dir.c_str(), &s) != 0) return -1;
  return static_cast<std::int64_t>(s.f_bavail) * static_cast<std::int64_t>(s.f_frsize);
}

void require_space(const std::string& path, std::uint64_t needed) {
  const std::int64_t free = free_bytes(directory_of(path));
  if (free >= 0 && static_cast<std::uint64_t>(free) < needed)
    throw OutputError(fmt::format("{}: the disk is full: the file needs about {:.1f} MiB, {:.1f} MiB are free", path,
                                  static_cast<double>(needed) / 1048576.0, static_cast<double>(free) / 1048576.0));
}

}  // namespace sphtask::io
