#include "run_files.hpp"

#include <sphtask/engine.hpp>

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>

namespace sphtask::detail {

namespace fs = std::filesystem;

std::string snapshot_name(const std::string& dir, const std::string& basename, int index) {
  return fmt::format("{}/{}_{:04d}.hdf5", dir, basename, index);
}

std::string failed_snapshot_name(const std::string& dir, const std::string& basename) {
  return fmt::format("{}/{}_failed.hdf5", dir, basename);
}

std::string checkpoint_name(const std::string& dir, std::int64_t step) {
  return fmt::format("{}/checkpoint_{:010d}.hdf5", dir, step);
}

std::vector<fs::path> snapshots_in(const std::string& dir, const std::string& basename) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    const std::size_t k = basename.size();
    if (name.size() == k + 10 && name.compare(0, k, basename) == 0 && name[k] == '_' &&
        name.compare(k + 5, 5, ".hdf5") == 0 &&
        std::all_of(name.begin() + k + 1, name.begin() + k + 5, [](char c) { return c >= '0' && c <= '9'; }))
      out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<fs::path> failed_snapshot(const std::string& dir, const std::string& basename) {
  const fs::path p = failed_snapshot_name(dir, basename);
  std::error_code ec;
  return fs::exists(fs::symlink_status(p, ec)) ? std::vector<fs::path>{p} : std::vector<fs::path>{};
}

std::vector<fs::path> checkpoint_files(const std::string& dir) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("checkpoint_", 0) == 0 && name.size() > 5 && name.substr(name.size() - 5) == ".hdf5")
      found.push_back(e.path());
  }
  std::sort(found.begin(), found.end());  // by step: the numbers have a fixed width
  return found;
}

std::string replacing_notice(const std::string& dir, const std::vector<fs::path>& snapshots,
                             const std::vector<fs::path>& others, const std::vector<fs::path>& checkpoints) {
  std::vector<std::string> parts;
  auto range = [](const std::vector<fs::path>& files, const char* what) {
    if (files.size() == 1) return fmt::format("1 {} ({})", what, files[0].filename().string());
    return fmt::format("{} {}s ({} .. {})", files.size(), what, files.front().filename().string(),
                       files.back().filename().string());
  };
  if (!snapshots.empty()) parts.push_back(range(snapshots, "snapshot"));
  for (const fs::path& f : others) parts.push_back(f.filename().string());
  if (!checkpoints.empty()) parts.push_back(range(checkpoints, "checkpoint"));
  std::string list;
  for (std::size_t k = 0; k < parts.size(); ++k) list += (k ? ", " : "") + parts[k];
  return fmt::format("{}: this run replaces an earlier run's {} (removed once this run's first snapshot is written)",
                     dir, list);
}

void keep_newest_checkpoints(const std::string& dir, std::size_t keep) {
  const std::vector<fs::path> found = checkpoint_files(dir);
  std::error_code ec;
  for (std::size_t k = 0; k + keep < found.size(); ++k) fs::remove(found[k], ec);
}

void prepare_output_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw output_error(fmt::format("{}: cannot create the output directory: {}", dir, ec.message()));
  if (!fs::is_directory(dir)) throw output_error(fmt::format("{}: is not a directory", dir));
  // A file written and removed says it, for root too (access() does not).
  const std::string probe = dir + "/.sphtask_write_test";
  if (!std::ofstream(probe)) throw output_error(fmt::format("{}: the output directory is not writable", dir));
  fs::remove(probe, ec);
}

void check_can_create(const std::string& dir) {
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return prepare_output_dir(dir);
  // Created and removed again: no empty directory is left by a run that writes no checkpoint.
  fs::path first_new = fs::absolute(dir);
  while (first_new.has_parent_path() && first_new != first_new.parent_path() && !fs::exists(first_new.parent_path(), ec))
    first_new = first_new.parent_path();
  prepare_output_dir(dir);
  fs::remove_all(first_new, ec);
}

namespace {
fs::path trash_of(const fs::path& file) { return file.parent_path() / ".sphtask_replaced"; }
}  // namespace

ReplacedFiles::~ReplacedFiles() { restore(); }

void ReplacedFiles::set_aside(const std::vector<fs::path>& files) {
  std::error_code ec;
  for (const fs::path& f : files) {
    const fs::path trash = trash_of(f);
    fs::create_directories(trash, ec);
    const fs::path to = trash / f.filename();
    if (!ec) fs::rename(f, to, ec);
    if (ec) {
      const std::string why = ec.message();
      restore();
      throw output_error(fmt::format("{}: cannot replace this earlier run's file: {}", f.string(), why));
    }
    moved_.emplace_back(f, to);
  }
}

void ReplacedFiles::discard() {
  std::error_code ec;
  for (const auto& [from, to] : moved_) fs::remove_all(to.parent_path(), ec);
  moved_.clear();
}

void ReplacedFiles::restore() noexcept {
  std::error_code ec;
  for (auto it = moved_.rbegin(); it != moved_.rend(); ++it) fs::rename(it->second, it->first, ec);
  for (const auto& [from, to] : moved_) fs::remove(to.parent_path(), ec);  // only if empty
  moved_.clear();
}

}  // namespace sphtask::detail
