#pragma once
// The lock a run holds on its output directory: DIR/.sphtask.lock, locked with flock() while the
// run lasts (the operating system releases it when the process ends, however it ends) and naming
// the run that uses, or last used, the directory.
#include <cstdint>
#include <optional>
#include <string>

namespace sphtask::detail {

class OutputLock {
 public:
  // Throws output_error naming the directory and the run that holds it.
  OutputLock(const std::string& dir, std::uint64_t run_id);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  // The run that last used dir, if a lock file names one.
  static std::optional<std::uint64_t> last_run(const std::string& dir);

 private:
  int fd_ = -1;
};

// A new run's identity: distinct for runs started at different moments or in different processes.
std::uint64_t new_run_id();

}  // namespace sphtask::detail
