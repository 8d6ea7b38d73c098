// write_snapshot: round trip through read_ic, SWIFT's layout, atomic writes, yt.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "io/error.hpp"
#include "io/hdf5_handle.hpp"
#include "io/ic_reader.hpp"
#include "io/snapshot_writer.hpp"
#include "tests/io/test_support.hpp"

namespace fs = std::filesystem;
using namespace sphtask::io;
using sphtask::test::TempDir;

namespace {

// Known, irregular particle arrays in a (1, 0.125, 0.125) box and the views that write them.
struct Particles {
  std::size_t n;
  std::array<std::vector<double>, 3> x, v;
  std::vector<double> m, h, u, rho;
  std::vector<std::int64_t> id;

  explicit Particles(std::size_t count) : n(count) {
    const std::array<double, 3> box = {1, 0.125, 0.125};
    for (std::size_t i = 0; i < n; ++i) {
      for (int d = 0; d < 3; ++d) {
        x[d].push_back(box[d] * std::fmod(0.1 + i * (0.61803398875 + 0.1 * d), 1.0));
        v[d].push_back(std::sin(1.0 + i + d) / 3);
      }
      m.push_back(1e-7 * (1 + i % 3));
      h.push_back(0.01 / 3 * (1 + std::cos(i)));
      u.push_back(std::exp(0.01 * i) / 7);
      rho.push_back(1 + 0.5 * std::sin(0.1 * i));
      id.push_back(static_cast<std::int64_t>(3 * n - i));  // not in file order
    }
  }

  std::vector<FieldView> fields() const {
    auto scalar = [&](const char* name, const std::vector<double>& a, UnitExponents units) {
      FieldView f{name, std::string("test ") + name, units};
      f.comp[0] = a.data();
      f.n = n;
      return f;
    };
    auto vector = [&](const char* name, const std::array<std::vector<double>, 3>& a,
                      UnitExponents units) {
      FieldView f = scalar(name, a[0], units);
      f.ncomp = 3;
      f.comp = {a[0].data(), a[1].data(), a[2].data()};
      return f;
    };
    FieldView ids{"ParticleIDs", "Unique IDs", {}};
    ids.ids = id.data();
    ids.n = n;
    return {vector("Coordinates", x, {0, 1, 0, 0, 0}),
            vector("Velocities", v, {0, 1, -1, 0, 0}),
            scalar("Masses", m, {1, 0, 0, 0, 0}),
            scalar("SmoothingLengths", h, {0, 1, 0, 0, 0}),
            scalar("InternalEnergies", u, {0, 2, -2, 0, 0}),
            scalar("Densities", rho, {1, -3, 0, 0, 0}),
            ids};
  }

  SnapshotHeader header() const {
    SnapshotHeader hd;
    hd.box = {1, 0.125, 0.125};
    hd.time = 0.05;
    hd.n = n;
    hd.code_version = "0.1.0";
    hd.hydro_scheme = {{"Kernel eta", 1.2348, ""}, {"Scheme", 0, "Gadget-2 (Springel 2005)"}};
    hd.parameters = {{"SPH:resolution_eta", 1.2348, ""}, {"MetaData:run_name", 0, "round trip"}};
    return hd;
  }
};

// Values of attribute `name` on `object`, read as doubles.
std::vector<double> attribute(const std::string& path, const std::string& object,
                              const std::string& name) {
  const h5::File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  REQUIRE(file);
  const h5::Attribute a(
      H5Aopen_by_name(file.get(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  REQUIRE_MESSAGE(a, object, " ", name);
  const h5::Dataspace space(H5Aget_space(a.get()));
  std::vector<double> values(H5Sget_simple_extent_npoints(space.get()));
  REQUIRE(H5Aread(a.get(), H5T_NATIVE_DOUBLE, values.data()) >= 0);
  return values;
}

std::string text_attribute(const std::string& path, const std::string& object,
                           const std::string& name) {
  const h5::File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const h5::Attribute a(
      H5Aopen_by_name(file.get(), object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT));
  REQUIRE_MESSAGE(a, object, " ", name);
  const h5::Type type(H5Aget_type(a.get()));
  std::string text(H5Tget_size(type.get()), '\0');
  REQUIRE(H5Aread(a.get(), type.get(), text.data()) >= 0);
  return text.c_str();
}

bool link_exists(const std::string& path, const std::string& object) {
  const h5::File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  return h5::object_exists(file.get(), object);
}

// The particle arrays read back from a snapshot are those written, bit for bit.
void check_read_back(const InitialConditions& ic, const Particles& p) {
  CHECK(ic.x == p.x);
  CHECK(ic.v == p.v);
  CHECK(ic.m == p.m);
  CHECK(ic.h == p.h);
  CHECK(ic.u == p.u);
  CHECK(ic.id == p.id);
}

}  // namespace

TEST_CASE("write_snapshot then read_ic gives the same arrays, bit for bit") {
  const TempDir dir;
  const std::string path = dir.file("snap.hdf5");
  const Particles p(1000);
  write_snapshot(path, p.header(), p.fields());

  const InitialConditions ic = read_ic(path);  // plural names: SmoothingLengths, InternalEnergies
  CHECK(ic.n == p.n);
  CHECK(ic.dimension == 3);
  CHECK(ic.box == std::array<double, 3>{1, 0.125, 0.125});
  CHECK(ic.time == 0.05);
  CHECK_FALSE(ic.entropy_given);
  check_read_back(ic, p);
  CHECK(read_dataset(path, "/PartType0/Densities") == p.rho);
}

namespace {

// The filters on dataset `object` (H5Z_FILTER_* ids, in order) and whether it is chunked.
std::pair<std::vector<int>, bool> storage(const std::string& path, const std::string& object) {
  const h5::File file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  const h5::Dataset d(H5Dopen2(file.get(), object.c_str(), H5P_DEFAULT));
  REQUIRE_MESSAGE(d, object);
  const h5::PropertyList dcpl(H5Dget_create_plist(d.get()));
  std::vector<int> filters;
  for (int k = 0; k < H5Pget_nfilters(dcpl.get()); ++k) {
    unsigned flags = 0;
    std::size_t nvalues = 0;
    filters.push_back(H5Pget_filter2(dcpl.get(), static_cast<unsigned>(k), &flags, &nvalues, nullptr, 0, nullptr,
                                     nullptr));
  }
  return {filters, H5Pget_layout(dcpl.get()) == H5D_CHUNKED};
}

}  // namespace

TEST_CASE("write_snapshot with compression: shuffle and deflate, the same values, a smaller file") {
  const TempDir dir;
  const Particles p(20000);
  SnapshotHeader plain = p.header(), packed = p.header();
  packed.compression = 4;
  write_snapshot(dir.file("plain.hdf5"), plain, p.fields());
  write_snapshot(dir.file("packed.hdf5"), packed, p.fields());
  check_read_back(read_ic(dir.file("plain.hdf5")), p);
  check_read_back(read_ic(dir.file("packed.hdf5")), p);
  for (const char* object : {"/PartType0/Coordinates", "/PartType0/Masses", "/PartType0/ParticleIDs"}) {
    CHECK(storage(dir.file("plain.hdf5"), object) == std::pair<std::vector<int>, bool>{{}, false});
    CHECK(storage(dir.file("packed.hdf5"), object) ==
          std::pair<std::vector<int>, bool>{{H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE}, true});
  }
  // The masses take three values and the IDs are consecutive: deflate must find that.
  CHECK(fs::file_size(dir.file("packed.hdf5")) < fs::file_size(dir.file("plain.hdf5")));
}

TEST_CASE("write_snapshot follows SWIFT's layout") {
  const TempDir dir;
  const std::string path = dir.file("snap.hdf5");
  const Particles p(10);
  write_snapshot(path, p.header(), p.fields());

  CHECK(attribute(path, "/Header", "BoxSize") == std::vector<double>{1, 0.125, 0.125});
  CHECK(attribute(path, "/Header", "NumPart_Total") == std::vector<double>{10, 0, 0, 0, 0, 0});
  CHECK(attribute(path, "/Header", "NumPart_Total_HighWord") == std::vector<double>(6, 0));
  CHECK(attribute(path, "/Header", "NumPart_ThisFile") == std::vector<double>{10, 0, 0, 0, 0, 0});
  CHECK(attribute(path, "/Header", "MassTable") == std::vector<double>(6, 0));
  CHECK(attribute(path, "/Header", "Flag_Entropy_ICs") == std::vector<double>(6, 0));
  CHECK(attribute(path, "/Header", "NumFilesPerSnapshot") == std::vector<double>{1});
  CHECK(attribute(path, "/Header", "Dimension") == std::vector<double>{3});
  CHECK(attribute(path, "/Header", "Time") == std::vector<double>{0.05});
  CHECK(text_attribute(path, "/Header", "Code") == "SWIFT");  // the layout, for yt.load's detection
  CHECK(text_attribute(path, "/Code", "Code") == "sphtask");  // the writer
  CHECK(text_attribute(path, "/Header", "RunName") == "round trip");
  CHECK(text_attribute(path, "/Code", "Code Version") == "0.1.0");
  for (const char* group : {"/Units", "/InternalCodeUnits"})
    CHECK(attribute(path, group, "Unit length in cgs (U_L)") == std::vector<double>{1});
  CHECK(attribute(path, "/HydroScheme", "Kernel eta") == std::vector<double>{1.2348});
  CHECK(text_attribute(path, "/HydroScheme", "Scheme") == "Gadget-2 (Springel 2005)");
  CHECK(attribute(path, "/Parameters", "SPH:resolution_eta") == std::vector<double>{1.2348});
  CHECK(attribute(path, "/RuntimePars", "PeriodicBoundariesOn") == std::vector<double>{1});
  CHECK(attribute(path, "/Policy", "cosmological integration") == std::vector<double>{0});
  CHECK(link_exists(path, "/SubgridScheme"));

  CHECK(attribute(path, "/PartType0/Velocities", "U_L exponent") == std::vector<double>{1});
  CHECK(attribute(path, "/PartType0/Velocities", "U_t exponent") == std::vector<double>{-1});
  CHECK(attribute(path, "/PartType0/Densities", "U_M exponent") == std::vector<double>{1});
  CHECK(attribute(path, "/PartType0/Densities", "a-scale exponent") == std::vector<double>{0});
  CHECK(text_attribute(path, "/PartType0/Masses", "Description") == "test Masses");

  // Soft links for yt 4.1, only where the target was written.
  CHECK(read_dataset(path, "/PartType0/SmoothingLength") == p.h);
  CHECK(read_dataset(path, "/PartType0/Density") == p.rho);
  CHECK(read_dataset(path, "/GasParticles/InternalEnergy") == p.u);
  CHECK_FALSE(link_exists(path, "/PartType0/Pressure"));
  CHECK_FALSE(link_exists(path, "/PartType0/Entropy"));
}

TEST_CASE("write_snapshot is atomic") {
  const TempDir dir;
  const Particles p(20);

  SUBCASE("no temporary file is left, and an existing snapshot is replaced") {
    const std::string path = dir.file("snap.hdf5");
    std::ofstream{path} << "old";
    write_snapshot(path, p.header(), p.fields());
    CHECK_FALSE(fs::exists(path + ".tmp"));
    CHECK(read_ic(path).n == 20);
  }

  SUBCASE("a missing directory gives OutputError and leaves nothing") {
    const std::string path = dir.file("missing/snap.hdf5");
    CHECK_THROWS_WITH_AS(write_snapshot(path, p.header(), p.fields()),
                         doctest::Contains(path.c_str()), OutputError);
    CHECK_FALSE(fs::exists(dir.path() / "missing"));
  }

  SUBCASE("an unwritable place (below a regular file) gives OutputError") {
    std::ofstream{dir.file("plain")} << "x";
    const std::string path = dir.file("plain/snap.hdf5");
    CHECK_THROWS_WITH_AS(write_snapshot(path, p.header(), p.fields()),
                         doctest::Contains(path.c_str()), OutputError);
  }

  SUBCASE("a field of the wrong length gives OutputError and writes nothing") {
    const std::string path = dir.file("snap.hdf5");
    SnapshotHeader header = p.header();
    header.n = 21;
    CHECK_THROWS_WITH_AS(
        write_snapshot(path, header, p.fields()),
        doctest::Contains("field \"Coordinates\" has 20 values but the header says n = 21"),
        OutputError);
    CHECK(fs::is_empty(dir.path()));
  }

  SUBCASE("a failure while writing removes the temporary file") {
    const std::string path = dir.file("snap.hdf5");
    std::vector<FieldView> fields = p.fields();
    fields.push_back(fields.front());  // a second "Coordinates": HDF5 refuses it
    CHECK_THROWS_WITH_AS(write_snapshot(path, p.header(), fields),
                         doctest::Contains("cannot create dataset Coordinates"), OutputError);
    CHECK(fs::is_empty(dir.path()));
  }
}

// yt 4.1.4's SWIFT frontend must open our snapshots (tools/bootstrap installs python3-yt: a
// machine without it fails here rather than passing untested).
TEST_CASE("yt reads the snapshot") {
  const TempDir dir;
  const std::string path = dir.file("snap.hdf5");
  const Particles p(500);
  write_snapshot(path, p.header(), p.fields());
  const std::string script =
      "import sys\n"
      "try:\n"
      "    from yt.frontends.swift.api import SwiftDataset\n"
      "except ImportError:\n"
      "    sys.exit(77)\n"
      "ds = SwiftDataset(sys.argv[1])\n"
      "ad = ds.all_data()\n"
      "print(len(ad['gas', 'density']), float(ad['gas', 'density'][0]), float(ad['gas', "
      "'mass'].sum()))\n";
  std::ofstream{dir.file("check.py")} << script;
  const std::string out = dir.file("out.txt");
  const int status = std::system(("/usr/bin/python3 " + dir.file("check.py") + " " + path + " > " +
                                  out + " 2> " + dir.file("err.txt"))
                                     .c_str());
  REQUIRE_MESSAGE(WEXITSTATUS(status) != 77, "yt is not installed for /usr/bin/python3 (apt-get install python3-yt)");
  std::ifstream err(dir.file("err.txt"));
  const std::string errors((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  REQUIRE_MESSAGE(status == 0, errors);
  std::size_t count = 0;
  double rho0 = 0, mass = 0;
  std::ifstream(out) >> count >> rho0 >> mass;
  CHECK(count == p.n);
  double total = 0;
  for (double m : p.m) total += m;
  CHECK(mass == doctest::Approx(total).epsilon(1e-12));
  CHECK(rho0 == doctest::Approx(p.rho[0]).epsilon(1e-15));  // our Densities, via the Density link
}
