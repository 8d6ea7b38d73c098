// read_ic on valid inputs in the variants SWIFT and Gadget write.
#include <doctest/doctest.h>

#include "io/ic_reader.hpp"
#include "tests/io/test_support.hpp"

using sphtask::io::InitialConditions;
using sphtask::io::read_ic;
using sphtask::test::TempDir;
using sphtask::test::TestIc;
using sphtask::test::valid_ic;
using sphtask::test::write_ic;

namespace {

InitialConditions write_and_read(const TestIc& ic) {
  const TempDir dir;
  const std::string path = dir.file("ic.hdf5");
  write_ic(ic, path);
  return read_ic(path);
}

}  // namespace

TEST_CASE("read_ic: the valid test IC comes back exactly") {
  TestIc written = valid_ic();
  const InitialConditions ic = write_and_read(written);
  CHECK(ic.n == 8);
  CHECK(ic.dimension == 3);
  CHECK(ic.box == std::array<double, 3>{1, 1, 1});
  CHECK(ic.time == 0);
  CHECK_FALSE(ic.entropy_given);
  for (std::size_t i = 0; i < 8; ++i) {
    for (int d = 0; d < 3; ++d) {
      CHECK(ic.x[d][i] == written.x(i, d));
      CHECK(ic.v[d][i] == written.v(i, d));
    }
    CHECK(ic.m[i] == written.value("Masses", i));
    CHECK(ic.h[i] == written.value("SmoothingLength", i));
    CHECK(ic.u[i] == written.value("InternalEnergy", i));
    CHECK(ic.id[i] == static_cast<std::int64_t>(i + 1));
  }
}

TEST_CASE("read_ic: a scalar BoxSize means a cube") {
  TestIc written = valid_ic();
  written.header["BoxSize"] = {{2.5}, {}, H5T_IEEE_F32LE};
  CHECK(write_and_read(written).box == std::array<double, 3>{2.5, 2.5, 2.5});
}

TEST_CASE("read_ic: float32 datasets and int32 IDs are converted") {
  TestIc written = valid_ic();
  for (const char* name :
       {"Coordinates", "Velocities", "Masses", "SmoothingLength", "InternalEnergy"})
    written.gas[name].type = H5T_IEEE_F32LE;
  written.gas["ParticleIDs"].type = H5T_STD_I32LE;
  const InitialConditions ic = write_and_read(written);
  CHECK(ic.x[2][4] == 0.75);
  CHECK(ic.v[0][1] == static_cast<double>(0.1f));
  CHECK(ic.u[3] == 1.75);
  CHECK(ic.id[7] == 8);
}

TEST_CASE("read_ic: MassTable[0] stands in for a missing Masses dataset") {
  TestIc written = valid_ic();
  written.gas.erase("Masses");
  written.header["MassTable"].values[0] = 0.5;
  CHECK(write_and_read(written).m == std::vector<double>(8, 0.5));
}

TEST_CASE("read_ic: SWIFT's 7-entry and 1-element-array attributes") {
  TestIc written = valid_ic();
  written.header["NumPart_Total"] = {{8, 0, 0, 0, 0, 0, 0}, {7}, H5T_STD_U32LE};
  written.header["NumPart_Total_HighWord"] = {{0, 0, 0, 0, 0, 0, 0}, {7}, H5T_STD_U32LE};
  written.header["NumPart_ThisFile"] = {{8, 0, 0, 0, 0, 0, 0}, {7}, H5T_STD_I64LE};
  written.header["MassTable"] = {{0, 0, 0, 0, 0, 0, 0}, {7}};
  written.header["Flag_Entropy_ICs"] = {{1, 0, 0, 0, 0, 0, 0}, {7}, H5T_STD_U32LE};
  written.header["Dimension"] = {{3}, {1}, H5T_STD_I32LE};
  written.header["NumFilesPerSnapshot"] = {{1}, {1}, H5T_STD_I32LE};
  written.header["Time"] = {{0.25}, {1}};
  const InitialConditions ic = write_and_read(written);
  CHECK(ic.n == 8);
  CHECK(ic.time == 0.25);
  CHECK(ic.entropy_given);
}

TEST_CASE("read_ic: optional attributes may be absent; attributes may be floats") {
  TestIc written = valid_ic();
  for (const char* name : {"NumPart_Total_HighWord", "NumPart_ThisFile", "MassTable",
                           "NumFilesPerSnapshot", "Flag_Entropy_ICs", "Dimension", "Time"})
    written.header.erase(name);
  written.header["NumPart_Total"].type = H5T_IEEE_F64LE;
  const InitialConditions ic = write_and_read(written);
  CHECK(ic.n == 8);
  CHECK(ic.dimension == 3);
  CHECK(ic.time == 0);
}

TEST_CASE("read_ic: 2D and 1D with constant unused components") {
  TestIc written = valid_ic();
  for (std::size_t i = 0; i < 8; ++i) written.x(i, 2) = 0.5;
  written.header["Dimension"].values[0] = 2;
  CHECK(write_and_read(written).dimension == 2);

  for (std::size_t i = 0; i < 8; ++i) {
    written.x(i, 0) = 0.1 * i;
    written.x(i, 1) = 0;
  }
  written.header["Dimension"].values[0] = 1;
  const InitialConditions ic = write_and_read(written);
  CHECK(ic.dimension == 1);
  CHECK(ic.x[1] == std::vector<double>(8, 0.0));
}

TEST_CASE("read_ic: all particles at one point is left to the engine") {
  TestIc written = valid_ic();
  for (std::size_t i = 0; i < 8; ++i)
    for (int d = 0; d < 3; ++d) written.x(i, d) = 0.5;
  CHECK(write_and_read(written).x[0] == std::vector<double>(8, 0.5));
}
