#include "output_lock.hpp"

#include <sphtask/engine.hpp>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <random>
#include <sstream>

namespace sphtask::detail {

namespace {
std::string lock_path(const std::string& dir) { return dir + "/.sphtask.lock"; }

std::string read_all(int fd) {
  std::string text;
  char buffer[512];
  ::lseek(fd, 0, SEEK_SET);
  for (ssize_t got; (got = ::read(fd, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(got));
  return text;
}

std::optional<std::uint64_t> run_in(const std::string& text) {
  std::istringstream in(text);
  std::string word, hex;
  if (!(in >> word >> hex) || word != "run") return std::nullopt;
  try {
    return std::stoull(hex, nullptr, 16);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}
}  // namespace

std::uint64_t new_run_id() {
  std::random_device device;
  const auto now = std::chrono::system_clock::now().time_since_epoch().count();
  return (static_cast<std::uint64_t>(device()) << 32) ^ static_cast<std::uint64_t>(device()) ^
         static_cast<std::uint64_t>(now) ^ (static_cast<std::uint64_t>(::getpid()) << 17);
}

OutputLock::OutputLock(const std::string& dir, std::uint64_t run_id) {
  fd_ = ::open(lock_path(dir).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw output_error(fmt::format("{}: cannot create the lock file {}: {}", dir, lock_path(dir), std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    std::string holder = read_all(fd_);
    ::close(fd_);
    fd_ = -1;
    for (char& c : holder)
      if (c == '\n') c = ' ';
    throw output_error(fmt::format("{}: in use by another sphtask run ({}); wait for it or write elsewhere with -o", dir,
                                   holder.empty() ? "no details" : holder.substr(0, holder.find_last_not_of(' ') + 1)));
  }
  const std::time_t now = std::time(nullptr);
  char when[64];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", std::localtime(&now));
  const std::string text = fmt::format("run {:016x}\npid {}\nstarted {}\n", run_id, ::getpid(), when);
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    throw output_error(fmt::format("{}: cannot write the lock file: {}", dir, std::strerror(errno)));
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the flock; the file stays, naming this run
}

std::optional<std::uint64_t> OutputLock::last_run(const std::string& dir) {
  std::ifstream in(lock_path(dir));
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  return run_in(text.str());
}

}  // namespace sphtask::detail
