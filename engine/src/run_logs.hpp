#pragma once
// The run's two text logs beside its snapshots, as SWIFT writes them: timesteps.txt, one row per
// step, and statistics.txt, the conserved totals every Statistics:delta_time of simulated time.
// Lines are flushed as they are written, so a run that stops leaves whole lines; a continued run
// (restart) appends to them.
#include <sphtask/engine.hpp>

#include <cstdio>
#include <memory>
#include <string>

namespace sphtask::detail {

inline constexpr const char* timesteps_file = "timesteps.txt";
inline constexpr const char* statistics_file = "statistics.txt";

class RunLogs {
 public:
  // Opens (append: continues) both files in dir; throws output_error naming the file.
  RunLogs(const std::string& dir, bool append);
  void step(const StepInfo& s);
  // step: the step count; wall: seconds since the run (or its continuation) began.
  void statistics(std::int64_t step, double time, bool synchronised, const Totals& t, double wall);

 private:
  struct Close {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  using File = std::unique_ptr<std::FILE, Close>;
  void write(const File& f, const std::string& path, const std::string& line);
  std::string timesteps_path_, statistics_path_;
  File timesteps_, statistics_;
};

}  // namespace sphtask::detail
