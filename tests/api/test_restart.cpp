// Checkpoints: a run stopped after some step and continued from its checkpoint writes snapshots
// bitwise identical to the uninterrupted run's, with mixed time bins in flight.
#include <sphtask/engine.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "../physics/scenes.hpp"
#include "io/checkpoint_file.hpp"
#include "io/ic_reader.hpp"

using namespace sphtask;
namespace fs = std::filesystem;

namespace {

ParticleArrays hot_spot() {
  ParticleArrays a = test::periodic_box(10, 0.2, false, 0.2, 1e-2);
  for (std::size_t p = 0; p < a.mass.size(); ++p) {
    double r2 = 0;
    for (int d = 0; d < 3; ++d) r2 += std::pow(a.position[3 * p + d] - 0.5, 2);
    if (r2 < 0.2 * 0.2) a.internal_energy[p] *= 1e4;
  }
  return a;
}

Config config() {
  Config c;
  c.scheduler.threads = 2;
  c.scheduler.block_particles = 64;
  return c;
}

RunPlan plan(const fs::path& dir) {
  RunPlan p;
  p.t_end = 0.03;
  p.snapshot_dt = 0.01;
  p.output_dir = (dir / "out").string();
  p.checkpoint_dir = (dir / "restart").string();
  return p;
}

void require_same_snapshots(const fs::path& a, const fs::path& b) {
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(a)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("snapshot_", 0) != 0) continue;
    CAPTURE(name);
    REQUIRE(fs::exists(b / name));
    for (const char* ds : {"Coordinates", "Velocities", "SmoothingLengths", "Densities", "Entropies", "Pressures"})
      REQUIRE(io::read_dataset(entry.path().string(), std::string("/PartType0/") + ds) ==
              io::read_dataset((b / name).string(), std::string("/PartType0/") + ds));
    ++compared;
  }
  CHECK(compared == 4);  // t = 0, 0.01, 0.02, 0.03
}

}  // namespace

TEST_CASE("a run continued from a checkpoint gives the uninterrupted run's snapshots bit for bit") {
  const fs::path dir = fs::temp_directory_path() / "sphtask_restart_test";
  fs::remove_all(dir);
  // Uninterrupted.
  Engine whole = Engine::from_arrays(hot_spot(), config());
  whole.run(plan(dir / "whole"));
  const std::int64_t total_steps = whole.steps();
  MESSAGE("uninterrupted: ", total_steps, " steps");
  REQUIRE(total_steps > 10);

  // Stopped after 7 steps (a checkpoint with steps of several bins in flight), then continued in a
  // new engine with a different thread count.
  Engine first = Engine::from_arrays(hot_spot(), config());
  int calls = 0;
  RunObserver stop_at_7;
  stop_at_7.stop_requested = [&] { return ++calls == 7; };
  const RunResult stopped = first.run(plan(dir / "split"), stop_at_7);
  REQUIRE(stopped.stopped);
  REQUIRE(fs::exists(stopped.checkpoint));
  CHECK(Engine::newest_checkpoint((dir / "split" / "restart").string()) == stopped.checkpoint);
  CHECK(first.steps() == 7);

  RunPlan saved;
  Engine second = Engine::from_checkpoint(stopped.checkpoint, &saved, 1);
  CHECK(saved.t_end == plan(dir).t_end);
  CHECK(second.time() == first.time());
  const RunResult rest = second.run(saved);
  CHECK_FALSE(rest.stopped);
  CHECK(second.steps() == total_steps);
  CHECK(second.time() == whole.time());
  require_same_snapshots(dir / "whole" / "out", dir / "split" / "out");
  fs::remove_all(dir);
}

TEST_CASE("a stop asked for during the run's last step lets the run finish with its final snapshot") {
  const fs::path dir = fs::temp_directory_path() / "sphtask_restart_last_step";
  fs::remove_all(dir);
  Engine e = Engine::from_arrays(hot_spot(), config());
  RunPlan p = plan(dir);
  RunObserver stop_at_end;
  stop_at_end.stop_requested = [&] { return e.time() >= p.t_end; };  // true only after the last step
  const RunResult r = e.run(p, stop_at_end);
  CHECK_FALSE(r.stopped);
  CHECK(e.time() == p.t_end);
  CHECK(fs::exists(dir / "out" / "snapshot_0003.hdf5"));  // t = 0, 0.01, 0.02 and the final 0.03
  fs::remove_all(dir);
}

TEST_CASE("a damaged or foreign checkpoint is an input error naming the file") {
  const fs::path dir = fs::temp_directory_path() / "sphtask_restart_bad";
  fs::create_directories(dir);
  const std::string not_hdf5 = (dir / "checkpoint_0000000001.hdf5").string();
  { std::ofstream(not_hdf5) << "not a checkpoint"; }
  CHECK_THROWS_WITH_AS(Engine::from_checkpoint(not_hdf5), doctest::Contains("checkpoint_0000000001.hdf5"), input_error);
  Engine e = Engine::from_arrays(hot_spot(), config());
  const std::string snapshot = (dir / "snap.hdf5").string();
  e.write_snapshot(snapshot);  // a snapshot is not a checkpoint
  CHECK_THROWS_WITH_AS(Engine::from_checkpoint(snapshot), doctest::Contains("snap.hdf5"), input_error);
  fs::remove_all(dir);
}

TEST_CASE("a checkpoint of another format or scheme signature is refused, naming the difference") {
  const fs::path dir = fs::temp_directory_path() / "sphtask_restart_signature";
  fs::remove_all(dir);
  Engine e = Engine::from_arrays(hot_spot(), config());
  e.step();
  const std::string good = (dir / "checkpoint_0000000001.hdf5").string();
  fs::create_directories(dir);
  e.write_checkpoint(good);
  CHECK_NOTHROW(Engine::from_checkpoint(good));
  // Rewrites the checkpoint with one array replaced (or removed when it has no type).
  auto edited = [&](const std::string& name, const io::StoredArray& replacement) {
    auto arrays = io::read_checkpoint_file(good);
    if (replacement.type.kind == 0) arrays.erase(name);
    else arrays[name] = replacement;
    std::vector<io::NamedArray> out;
    for (const auto& [n, a] : arrays) out.push_back({n, a.type, a.bytes});
    const std::string path = (dir / "edited.hdf5").string();
    io::write_checkpoint_file(path, out);
    return path;
  };
  auto text = [](const std::string& t) {
    return io::StoredArray{{'s', 1}, {reinterpret_cast<const std::byte*>(t.data()),
                                      reinterpret_cast<const std::byte*>(t.data() + t.size())}};
  };
  // A checkpoint made with other physics than its own scene says (or by another build).
  auto arrays = io::read_checkpoint_file(good);
  const io::StoredArray& sig = arrays["solver/signature"];
  REQUIRE(sig.type == io::ElementType{'s', 1});
  std::string signature(reinterpret_cast<const char*>(sig.bytes.data()), sig.bytes.size());
  const std::size_t at = signature.find("eta=");
  REQUIRE(at != std::string::npos);
  signature.replace(at, signature.find('\n', at) - at, "eta=1.5");
  CHECK_THROWS_WITH_AS(Engine::from_checkpoint(edited("solver/signature", text(signature))),
                       doctest::Contains("made with eta=1.5, but this run has eta=1.2348"), input_error);
  // A checkpoint of the format before versions were written.
  CHECK_THROWS_WITH_AS(Engine::from_checkpoint(edited("solver/format", {{0, 0}, {}})),
                       doctest::Contains("written by an older sphtask (no format version)"), input_error);
  // Format 4 kept its arrays as bytes, the version among them: a uint32 in four bytes.
  const std::uint32_t four = 4;
  const io::StoredArray old_format{{'u', 1}, {reinterpret_cast<const std::byte*>(&four),
                                               reinterpret_cast<const std::byte*>(&four + 1)}};
  CHECK_THROWS_WITH_AS(Engine::from_checkpoint(edited("solver/format", old_format)),
                       doctest::Contains("format 4, but this build reads format 6"), input_error);
  // A woken step that ends before it began.
  io::StoredArray woken = arrays["particles/ti_end_woken"];
  REQUIRE(woken.type == io::ElementType{'i', 8});
  const std::int64_t before_start = -1;
  std::memcpy(woken.bytes.data(), &before_start, sizeof before_start);
  CHECK_THROWS_WITH_AS(Engine::from_checkpoint(edited("particles/ti_end_woken", woken)),
                       doctest::Contains("has a woken step ending at tick -1, not after its start"), input_error);
  // An array of the wrong type (the particle IDs as float64) is refused by name, not reinterpreted.
  io::StoredArray ids = arrays["particles/id"];
  ids.type = {'f', 8};
  CHECK_THROWS_WITH_AS(Engine::from_checkpoint(edited("particles/id", ids)),
                       doctest::Contains("particles/id holds 'f8' values, expected 'i8'"), input_error);
  fs::remove_all(dir);
}

// Every array has the type of what it holds, so any HDF5 reader sees the values (and no build's
// struct layout is in the file): positions and scalars are float64, IDs int64, texts are text.
TEST_CASE("a checkpoint holds typed arrays, one per field and per scalar") {
  const fs::path dir = fs::temp_directory_path() / "sphtask_restart_typed";
  fs::remove_all(dir);
  fs::create_directories(dir);
  Engine e = Engine::from_arrays(hot_spot(), config());
  e.step();
  const std::string path = (dir / "checkpoint_0000000001.hdf5").string();
  e.write_checkpoint(path);
  const auto arrays = io::read_checkpoint_file(path);
  const std::size_t n = e.size();
  auto check = [&](const std::string& name, io::ElementType type, std::size_t count) {
    CAPTURE(name);
    REQUIRE(arrays.contains(name));
    const io::StoredArray& a = arrays.at(name);
    CHECK(a.type == type);
    CHECK(a.bytes.size() == count * type.size);
  };
  for (int d = 0; d < 3; ++d) check("particles/x/" + std::to_string(d), {'f', 8}, n);
  check("particles/id", {'i', 8}, n);
  check("particles/bin", {'i', 1}, n);
  check("solver/format", {'u', 4}, 1);
  check("solver/clock/tick", {'f', 8}, 1);
  check("solver/clock/ti_cur", {'i', 8}, 1);
  check("solver/grid/periodic", {'u', 1}, 1);
  check("solver/grid/region_size", {'f', 8}, 3);
  check("engine/time", {'f', 8}, 1);
  CHECK(arrays.at("engine/scene").type == io::ElementType{'s', 1});
  // The position read back is the engine's, value for value.
  std::vector<double> x0(n);
  std::memcpy(x0.data(), arrays.at("particles/x/0").bytes.data(), n * sizeof(double));
  const FieldView x = e.field("x");
  REQUIRE(x.size == n);
  for (std::size_t i = 0; i < n; ++i) CHECK(x0[i] == x.data[0][i]);
  fs::remove_all(dir);
}

// A checkpoint just before a re-sort, with most blocks asleep (their predictions lag), must
// continue to the uninterrupted run's bits too. (This once failed: the h limit of the cells, which
// the predictions before a sort use, was not saved.) A larger box than above, so that blocks far
// from the hot spot sleep; every checkpoint that precedes a re-sort is tried, and a few others.
TEST_CASE("checkpoints just before a re-sort continue to the same bits") {
  const fs::path dir = fs::temp_directory_path() / "sphtask_restart_resort";
  fs::remove_all(dir);
  ParticleArrays arrays = test::periodic_box(16, 0.2, false, 0.2, 1e-2);
  for (std::size_t q = 0; q < arrays.mass.size(); ++q) {
    double r2 = 0;
    for (int d = 0; d < 3; ++d) r2 += std::pow(arrays.position[3 * q + d] - 0.5, 2);
    if (r2 < 0.1 * 0.1) arrays.internal_energy[q] *= 1e4;
  }
  Config c = config();
  c.scheduler.block_particles = 16;  // blocks of one cell: most are out of the hot spot's reach
  RunPlan p = plan(dir);
  p.t_end = 0.02;
  p.snapshot_dt = 0;
  Engine whole = Engine::from_arrays(arrays, c);
  std::vector<std::int64_t> before_resort;
  std::uint64_t asleep = 0;
  RunObserver watch;
  watch.on_step = [&](const StepInfo& s) {
    if (s.rebuilt && s.step > 1) before_resort.push_back(s.step - 1);
    if (!s.synchronised) asleep = std::max<std::uint64_t>(asleep, arrays.mass.size() - s.updates);
  };
  whole.run(p, watch);
  MESSAGE(whole.steps(), " steps, ", before_resort.size(), " of them re-sort the cells; up to ", asleep, " of ",
          arrays.mass.size(), " particles asleep");
  REQUIRE_FALSE(before_resort.empty());
  auto state = [](const Engine& e) {
    std::vector<std::vector<double>> out;
    for (const char* name : {"x", "v", "h", "rho", "A", "a", "Adot"}) {
      const FieldView f = e.field(name);
      for (int c = 0; c < f.components; ++c) out.emplace_back(f.data[c], f.data[c] + f.size);
    }
    return out;
  };
  const auto expected = state(whole);
  std::vector<std::int64_t> checkpoints = before_resort;
  for (std::int64_t k : {std::int64_t{1}, whole.steps() / 2, whole.steps() - 1}) checkpoints.push_back(k);
  for (const std::int64_t k : checkpoints) {
    CAPTURE(k);
    Engine first = Engine::from_arrays(arrays, c);
    std::int64_t calls = 0;
    RunObserver stop;
    stop.stop_requested = [&] { return ++calls == k; };
    const RunResult stopped = first.run(p, stop);
    REQUIRE(stopped.stopped);
    RunPlan saved;
    Engine second = Engine::from_checkpoint(stopped.checkpoint, &saved, 1);
    second.run(saved);
    CHECK(second.steps() == whole.steps());
    CHECK(std::ranges::equal(second.ids(), whole.ids()));
    CHECK(state(second) == expected);
  }
  fs::remove_all(dir);
}
