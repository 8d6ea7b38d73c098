#include "run_logs.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace sphtask::detail {

namespace {

std::FILE* open_log(const std::string& path, bool append, const char* header) {
  const bool fresh = !append || !std::filesystem::exists(path);  // (a missing file gets its header)
  std::FILE* f = std::fopen(path.c_str(), fresh ? "w" : "a");
  if (!f) throw output_error(fmt::format("{}: cannot open for writing ({})", path, std::strerror(errno)));
  if (fresh && std::fputs(header, f) < 0) {
    std::fclose(f);
    throw output_error(fmt::format("{}: cannot write ({})", path, std::strerror(errno)));
  }
  return f;
}

constexpr const char* timesteps_header =
    "# sphtask time-step log: one row per step (SWIFT's timesteps.txt)\n"
    "# (0) step  (1) time at the end of the step  (2) dt  (3) smallest bin  (4) largest bin  (5) particles\n"
    "# updated  (6) wall-clock ms of the step  (7) 1: every particle's step ended here  (8) 1: re-sorted\n"
    "# into cells first  (9) most density evaluations of a particle (h iteration)\n";

constexpr const char* statistics_header =
    "# sphtask statistics: one row at the start, then at the first step on or after each\n"
    "# Statistics:delta_time of simulated time, and at the end (SWIFT's statistics.txt)\n"
    "# Velocities and energies are those the particles hold: at a synchronised step (column 2 = 1) every\n"
    "# particle's, between them a half step ahead for particles in the middle of their steps.\n"
    "# (0) step  (1) time  (2) synchronised  (3) kinetic energy  (4) thermal energy  (5) total energy\n"
    "# (6) (7) (8) momentum x y z  (9) mass  (10) wall-clock seconds since the run (or its continuation) began\n";

}  // namespace

RunLogs::RunLogs(const std::string& dir, bool append)
    : timesteps_path_(dir + "/" + timesteps_file),
      statistics_path_(dir + "/" + statistics_file),
      timesteps_(open_log(timesteps_path_, append, timesteps_header)),
      statistics_(open_log(statistics_path_, append, statistics_header)) {}

void RunLogs::write(const File& f, const std::string& path, const std::string& line) {
  if (std::fputs(line.c_str(), f.get()) < 0 || std::fflush(f.get()) != 0)
    throw output_error(fmt::format("{}: cannot write ({})", path, std::strerror(errno)));
}

void RunLogs::step(const StepInfo& s) {
  write(timesteps_, timesteps_path_,
        fmt::format("{} {:.17g} {:.17g} {} {} {} {:.3f} {:d} {:d} {}\n", s.step, s.time, s.dt, s.min_bin, s.max_bin,
                    s.updates, 1e3 * s.wall_seconds, s.synchronised, s.rebuilt, s.h_iterations));
}

void RunLogs::statistics(std::int64_t step, double time, bool synchronised, const Totals& t, double wall) {
  write(statistics_, statistics_path_,
        fmt::format("{} {:.17g} {:d} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.3f}\n", step, time,
                    synchronised, t.kinetic, t.thermal, t.kinetic + t.thermal, t.momentum[0], t.momentum[1],
                    t.momentum[2], t.mass, wall));
}

}  // namespace sphtask::detail
