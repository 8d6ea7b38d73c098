// The files of a real SWIFT run (tests/data/swift-sod3d): its IC (singular names) and its
// snapshot (plural names, 7-entry attributes, 1-element arrays).
#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <numeric>

#include "io/ic_reader.hpp"
#include "io/snapshot_writer.hpp"
#include "tests/io/test_support.hpp"

namespace fs = std::filesystem;
using namespace sphtask::io;
using sphtask::test::swift_data_dir;
using sphtask::test::TempDir;

namespace {

const std::string kData = swift_data_dir();

void check_sod3d(const InitialConditions& ic) {
  CHECK(ic.n == 36000);
  CHECK(ic.dimension == 3);
  CHECK(ic.box == std::array<double, 3>{1, 0.125, 0.125});
  CHECK(ic.time == 0);
  CHECK_FALSE(ic.entropy_given);
  for (const auto* field : {&ic.x[0], &ic.x[1], &ic.x[2], &ic.v[0], &ic.m, &ic.h, &ic.u})
    CHECK(field->size() == 36000);
}

// Index permutation that sorts by ID.
std::vector<std::size_t> by_id(const InitialConditions& ic) {
  std::vector<std::size_t> order(ic.n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return ic.id[a] < ic.id[b]; });
  return order;
}

}  // namespace

TEST_SUITE("SWIFT files") {
  TEST_CASE("SWIFT's IC reads (singular names)") {
    check_sod3d(read_ic(kData + "/sod3d_n160_ic.hdf5"));
  }

  TEST_CASE("SWIFT's snapshot reads (plural names) and matches its IC") {
    const InitialConditions ic = read_ic(kData + "/sod3d_n160_ic.hdf5");
    const InitialConditions snap = read_ic(kData + "/swift_sod3d_n160_0000.hdf5");
    check_sod3d(snap);
    const std::vector<std::size_t> a = by_id(ic), b = by_id(snap);
    for (std::size_t k = 0; k < ic.n; ++k) {
      REQUIRE(ic.id[a[k]] == snap.id[b[k]]);
      for (int d = 0; d < 3; ++d) REQUIRE(ic.x[d][a[k]] == snap.x[d][b[k]]);
      // SWIFT stores snapshot masses as float32.
      REQUIRE(snap.m[b[k]] == static_cast<double>(static_cast<float>(ic.m[a[k]])));
    }
    CHECK(read_dataset(kData + "/swift_sod3d_n160_0000.hdf5", "/PartType0/Densities").size() ==
          36000);
    CHECK(read_int_dataset(kData + "/swift_sod3d_n160_0000.hdf5", "/PartType0/ParticleIDs") ==
          snap.id);
  }

  TEST_CASE("SWIFT's IC survives write_snapshot and read_ic bit for bit") {
    const InitialConditions ic = read_ic(kData + "/sod3d_n160_ic.hdf5");
    SnapshotHeader header;
    header.box = ic.box;
    header.n = ic.n;
    auto field = [&](const char* name, const std::vector<double>& a) {
      FieldView f{name, name, {}};
      f.comp[0] = a.data();
      f.n = ic.n;
      return f;
    };
    auto vector = [&](const char* name, const std::array<std::vector<double>, 3>& a) {
      FieldView f = field(name, a[0]);
      f.ncomp = 3;
      f.comp = {a[0].data(), a[1].data(), a[2].data()};
      return f;
    };
    FieldView ids{"ParticleIDs", "IDs", {}};
    ids.ids = ic.id.data();
    ids.n = ic.n;
    const TempDir dir;
    const std::string path = dir.file("sod3d.hdf5");
    write_snapshot(path, header,
                   {vector("Coordinates", ic.x), vector("Velocities", ic.v), field("Masses", ic.m),
                    field("SmoothingLengths", ic.h), field("InternalEnergies", ic.u), ids});
    const InitialConditions back = read_ic(path);
    CHECK(back.x == ic.x);
    CHECK(back.v == ic.v);
    CHECK(back.m == ic.m);
    CHECK(back.h == ic.h);
    CHECK(back.u == ic.u);
    CHECK(back.id == ic.id);
  }

  TEST_CASE("a truncated copy of SWIFT's IC is a clean InputError") {
    const TempDir dir;
    const std::string cut = dir.file("t.hdf5");
    fs::copy_file(kData + "/sod3d_n160_ic.hdf5", cut);
    fs::permissions(cut, fs::perms::owner_write, fs::perm_options::add);
    fs::resize_file(cut, fs::file_size(cut) / 2);
    CHECK(sphtask::test::read_ic_error(cut).find("t.hdf5: HDF5 file is truncated or corrupt") !=
          std::string::npos);
  }
}
