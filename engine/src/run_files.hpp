#pragma once
// The files of a run in its output and checkpoint directories: their names, finding an earlier
// run's, and replacing them safely.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sphtask::detail {

std::string snapshot_name(const std::string& dir, const std::string& basename, int index);
std::string failed_snapshot_name(const std::string& dir, const std::string& basename);
std::string checkpoint_name(const std::string& dir, std::int64_t step);

// BASENAME_NNNN.hdf5 in dir; BASENAME_failed.hdf5 if there is one; checkpoint_*.hdf5, oldest first.
std::vector<std::filesystem::path> snapshots_in(const std::string& dir, const std::string& basename);
std::vector<std::filesystem::path> failed_snapshot(const std::string& dir, const std::string& basename);
std::vector<std::filesystem::path> checkpoint_files(const std::string& dir);

// "DIR: this run replaces an earlier run's 3 snapshots (snapshot_0000.hdf5 .. snapshot_0002.hdf5),
// timesteps.txt, ...": what a new run will remove, said before it does.
std::string replacing_notice(const std::string& dir, const std::vector<std::filesystem::path>& snapshots,
                             const std::vector<std::filesystem::path>& others,
                             const std::vector<std::filesystem::path>& checkpoints);

// Keeps the `keep` newest checkpoints of dir.
void keep_newest_checkpoints(const std::string& dir, std::size_t keep);

// Creates dir if needed and checks that files can be written there; throws output_error.
void prepare_output_dir(const std::string& dir);
// Checks that dir exists and is writable, or could be created (without creating it).
void check_can_create(const std::string& dir);

// An earlier run's files, moved into .sphtask_replaced beside them until discard() removes them;
// if this run ends before (an error before its first snapshot), they are put back.
class ReplacedFiles {
 public:
  ReplacedFiles() = default;
  ~ReplacedFiles();
  ReplacedFiles(const ReplacedFiles&) = delete;
  ReplacedFiles& operator=(const ReplacedFiles&) = delete;

  // Moves the files aside, all or none; throws output_error naming the one that cannot move.
  void set_aside(const std::vector<std::filesystem::path>& files);
  void discard();

 private:
  void restore() noexcept;
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> moved_;  // from, to
};

}  // namespace sphtask::detail
