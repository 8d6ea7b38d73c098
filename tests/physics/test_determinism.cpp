// The headline property of chained symmetric tasks: the same bits for any number of threads.
#include <doctest/doctest.h>

#include <filesystem>
#include <set>

#include "io/ic_reader.hpp"
#include "scenes.hpp"

using namespace sphtask;

namespace {

struct Run {
  std::string snapshot;
  int threads_seen = 0;
};

Run run(int threads, const std::filesystem::path& dir, const std::string& scheme) {
  Config c;
  c.sph.scheme = scheme;
  c.scheduler.threads = threads;
  c.scheduler.block_particles = 48;  // many small tasks: plenty of interleaving between threads
  Engine e = Engine::from_arrays(test::periodic_box(16, 0.5, false, 0.3), c);
  // The threads that ran any task in any of the 20 steps: on a loaded 2-core machine one step
  // alone can be run by two of four threads.
  e.record_timeline(true);
  std::set<int> threads_used;
  for (int s = 0; s < 20; ++s) {
    e.step();
    for (const TaskRecord& r : e.timeline()) threads_used.insert(r.thread);
  }
  Run out{(dir / (scheme + "_" + std::to_string(threads) + "_threads.hdf5")).string(),
          static_cast<int>(threads_used.size())};
  e.write_snapshot(out.snapshot);
  return out;
}

void identical_for_any_thread_count(const std::string& scheme) {
  CAPTURE(scheme);
  ThreadAllowance allow(4);  // 4 threads even on a 2-core machine
  const auto dir = std::filesystem::temp_directory_path() / "sphtask_determinism";
  std::filesystem::create_directories(dir);
  const Run one = run(1, dir, scheme), two = run(2, dir, scheme), four = run(4, dir, scheme);
  CHECK(one.threads_seen == 1);
  CHECK(two.threads_seen == 2);
  CHECK(four.threads_seen >= 3);  // the work really was spread over the threads

  for (const char* name : {"Coordinates", "Velocities", "Masses", "SmoothingLengths", "Densities", "Pressures",
                           "Entropies", "InternalEnergies"}) {
    const std::string ds = std::string("/PartType0/") + name;
    const auto a = io::read_dataset(one.snapshot, ds);
    CAPTURE(ds);
    CHECK(a == io::read_dataset(two.snapshot, ds));
    CHECK(a == io::read_dataset(four.snapshot, ds));
  }
  CHECK(io::read_int_dataset(one.snapshot, "/PartType0/ParticleIDs") ==
        io::read_int_dataset(four.snapshot, "/PartType0/ParticleIDs"));
  std::filesystem::remove_all(dir);
}

}  // namespace

TEST_CASE("snapshots after 20 steps are bitwise identical for 1, 2 and 4 threads, for every scheme") {
  for (const std::string& scheme : schemes()) identical_for_any_thread_count(scheme);
}
