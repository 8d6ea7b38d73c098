// The catalogue of bad inputs: each must give an InputError of one line that names the file,
// the dataset or attribute and, for per-particle problems, the particle and its ID.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "tests/io/test_support.hpp"

using sphtask::test::expect_input_error;
using sphtask::test::read_ic_error;
using sphtask::test::TempDir;
using sphtask::test::valid_ic;
using sphtask::test::write_ic;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

TEST_SUITE("read_ic bad input: files") {
  TEST_CASE("missing file") {
    const TempDir dir;
    const std::string message = read_ic_error(dir.file("nothing.hdf5"));
    CHECK(message.find("nothing.hdf5: no such file") != std::string::npos);
  }

  TEST_CASE("a directory is not a file") {
    const TempDir dir;
    const std::string message = read_ic_error(dir.path().string());
    CHECK(message.find("is a directory") != std::string::npos);
  }

  TEST_CASE("empty file") {
    const TempDir dir;
    const std::string path = dir.file("empty.hdf5");
    std::ofstream{path};
    CHECK(read_ic_error(path).find("empty.hdf5: is empty") != std::string::npos);
  }

  TEST_CASE("text file") {
    const TempDir dir;
    const std::string path = dir.file("text.hdf5");
    std::ofstream{path} << "BoxSize: 1\n";
    CHECK(read_ic_error(path).find("text.hdf5: is not an HDF5 file") != std::string::npos);
  }

  TEST_CASE("truncated file") {
    const TempDir dir;
    const std::string full = dir.file("full.hdf5"), cut = dir.file("cut.hdf5");
    write_ic(valid_ic(), full);
    std::filesystem::copy_file(full, cut);
    std::filesystem::resize_file(cut, std::filesystem::file_size(full) / 2);
    CHECK(read_ic_error(cut).find("cut.hdf5: HDF5 file is truncated or corrupt") !=
          std::string::npos);
  }

  // A header may declare any shape (the fuzzer found one of 8e14 elements in an 8 kB file): the
  // reader must refuse it before allocating. A chunked dataset never written stays that small.
  TEST_CASE("a dataset declaring more elements than the file holds") {
    const TempDir dir;
    const std::string path = dir.file("huge.hdf5");
    write_ic(valid_ic(), path);
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(H5Ldelete(file, "/PartType0/Masses", H5P_DEFAULT) >= 0);
    const hsize_t dims[1] = {hsize_t{1} << 40}, chunk[1] = {1024};
    const hid_t space = H5Screate_simple(1, dims, nullptr);
    const hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(plist, 1, chunk);
    const hid_t dataset = H5Dcreate2(file, "/PartType0/Masses", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                                     plist, H5P_DEFAULT);
    REQUIRE(dataset >= 0);
    H5Dclose(dataset);
    H5Pclose(plist);
    H5Sclose(space);
    H5Fclose(file);
    CHECK(std::filesystem::file_size(path) < 100000);
    const std::string message = read_ic_error(path);
    CHECK(message.find("huge.hdf5: /PartType0/Masses: declares 1099511627776 elements, more than") !=
          std::string::npos);
  }
}

TEST_SUITE("read_ic bad input: structure") {
  TEST_CASE("missing /Header") {
    auto ic = valid_ic();
    ic.header_group = false;
    expect_input_error(ic, "no_header", {"/Header: missing group"});
  }

  TEST_CASE("missing /PartType0") {
    auto ic = valid_ic();
    ic.gas_group = false;
    expect_input_error(ic, "no_gas", {"/PartType0: missing group"});
  }

  TEST_CASE("missing required datasets") {
    for (const std::string name : {"Coordinates", "Velocities", "Masses", "SmoothingLength",
                                   "InternalEnergy", "ParticleIDs"}) {
      SUBCASE(name.c_str()) {
        auto ic = valid_ic();
        ic.gas.erase(name);
        expect_input_error(ic, "no_" + name, {"/PartType0/" + name + ": missing dataset"});
      }
    }
  }

  TEST_CASE("missing required attributes") {
    for (const std::string name : {"BoxSize", "NumPart_Total"}) {
      SUBCASE(name.c_str()) {
        auto ic = valid_ic();
        ic.header.erase(name);
        expect_input_error(ic, "no_" + name, {"/Header/" + name + ": missing attribute"});
      }
    }
  }

  TEST_CASE("wrong shape: Coordinates N x 2") {
    auto ic = valid_ic();
    ic.gas["Coordinates"] = {std::vector<double>(16, 0.5), {8, 2}};
    expect_input_error(ic, "coords_n2",
                       {"/PartType0/Coordinates", "shape (8, 2), expected (8, 3)"});
  }

  TEST_CASE("wrong shape: Masses N x 1") {
    auto ic = valid_ic();
    ic.gas["Masses"].dims = {8, 1};
    expect_input_error(ic, "masses_n1", {"/PartType0/Masses", "shape (8, 1), expected (8,)"});
  }

  TEST_CASE("wrong type: string dataset") {
    auto ic = valid_ic();
    ic.gas["InternalEnergy"].text = "hot";
    expect_input_error(ic, "string_u", {"/PartType0/InternalEnergy", "has string type"});
  }

  TEST_CASE("wrong type: floating-point IDs") {
    auto ic = valid_ic();
    ic.gas["ParticleIDs"].type = H5T_IEEE_F64LE;
    expect_input_error(ic, "float_ids",
                       {"/PartType0/ParticleIDs", "has floating-point type, expected integers"});
  }

  // h5py's float16: a legal but hand-made layout, which HDF5 converts by its soft (bitwise) path;
  // the fuzzer reached memory errors in that path with corrupt layouts, so only standard ones pass.
  TEST_CASE("wrong type: half-precision internal energy") {
    const hid_t half = H5Tcopy(H5T_IEEE_F32LE);
    REQUIRE(H5Tset_fields(half, 15, 10, 5, 0, 10) >= 0);
    REQUIRE(H5Tset_precision(half, 16) >= 0);
    REQUIRE(H5Tset_size(half, 2) >= 0);
    REQUIRE(H5Tset_ebias(half, 15) >= 0);
    auto ic = valid_ic();
    ic.gas["InternalEnergy"].type = half;
    expect_input_error(ic, "half_u",
                       {"/PartType0/InternalEnergy", "non-standard 2-byte floating-point layout"});
    H5Tclose(half);
  }

  TEST_CASE("wrong type: string attribute") {
    auto ic = valid_ic();
    ic.header["BoxSize"].text = "one";
    expect_input_error(ic, "string_box", {"/Header/BoxSize", "has string type"});
  }

  TEST_CASE("wrong shape: ParticleIDs rank 2") {
    auto ic = valid_ic();
    ic.gas["ParticleIDs"].dims = {4, 2};
    expect_input_error(ic, "ids_rank2", {"/PartType0/ParticleIDs", "shape (4, 2), expected (8,)"});
  }

  TEST_CASE("N mismatch: header says more particles") {
    auto ic = valid_ic();
    ic.header["NumPart_Total"].values[0] = 9;
    ic.header["NumPart_ThisFile"].values[0] = 9;
    expect_input_error(ic, "n_header",
                       {"/PartType0/", "has 8 particles but /Header/NumPart_Total has 9"});
  }

  TEST_CASE("N mismatch: one dataset shorter") {
    auto ic = valid_ic();
    ic.gas["Masses"] = {std::vector<double>(7, 0.125), {7}};
    expect_input_error(ic, "n_masses",
                       {"/PartType0/Masses", "has 7 particles but /Header/NumPart_Total has 8"});
  }

  TEST_CASE("N mismatch: NumPart_ThisFile") {
    auto ic = valid_ic();
    ic.header["NumPart_ThisFile"].values[0] = 4;
    expect_input_error(ic, "n_this_file", {"/Header/NumPart_ThisFile", "4", "8"});
  }

  TEST_CASE("high word is combined with NumPart_Total (Gadget-2 name)") {
    auto ic = valid_ic();
    ic.header.erase("NumPart_Total_HighWord");
    ic.header.erase("NumPart_ThisFile");
    ic.header["NumPart_Total_HW"] = {{1, 0, 0, 0, 0, 0}, {6}, H5T_STD_U32LE};
    expect_input_error(ic, "high_word", {"/Header/NumPart_Total has 4294967304"});
  }

  TEST_CASE("NumPart_Total with 5 entries") {
    auto ic = valid_ic();
    ic.header["NumPart_Total"] = {{8, 0, 0, 0, 0}, {5}};
    expect_input_error(ic, "numpart5", {"/Header/NumPart_Total", "has 5 entries, expected 6 or 7"});
  }

  TEST_CASE("NumFilesPerSnapshot 2") {
    auto ic = valid_ic();
    ic.header["NumFilesPerSnapshot"].values[0] = 2;
    expect_input_error(ic, "two_files", {"/Header/NumFilesPerSnapshot", "is 2", "must be 1"});
  }

  TEST_CASE("zero particles") {
    auto ic = valid_ic();
    ic.header["NumPart_Total"].values[0] = 0;
    expect_input_error(ic, "zero_n", {"/Header/NumPart_Total", "no gas particles"});
  }
}

TEST_SUITE("read_ic bad input: values") {
  TEST_CASE("NaN in coordinates") {
    auto ic = valid_ic();
    ic.x(3, 1) = kNaN;
    expect_input_error(ic, "nan_x",
                       {"/PartType0/Coordinates", "particle 3 (ID 4)", "component y = nan"});
  }

  TEST_CASE("inf in velocities") {
    auto ic = valid_ic();
    ic.v(6, 2) = -kInf;
    expect_input_error(ic, "inf_v",
                       {"/PartType0/Velocities", "particle 6 (ID 7)", "component z = -inf"});
  }

  TEST_CASE("NaN in u") {
    auto ic = valid_ic();
    ic.value("InternalEnergy", 2) = kNaN;
    expect_input_error(ic, "nan_u",
                       {"/PartType0/InternalEnergy", "particle 2 (ID 3)", "internal energy nan"});
  }

  TEST_CASE("inf in h") {
    auto ic = valid_ic();
    ic.value("SmoothingLength", 1) = kInf;
    expect_input_error(ic, "inf_h",
                       {"/PartType0/SmoothingLength", "particle 1 (ID 2)", "must be finite"});
  }

  TEST_CASE("NaN in masses") {
    auto ic = valid_ic();
    ic.value("Masses", 0) = kNaN;
    expect_input_error(ic, "nan_m", {"/PartType0/Masses", "particle 0 (ID 1)", "mass nan"});
  }

  TEST_CASE("zero mass") {
    auto ic = valid_ic();
    ic.value("Masses", 5) = 0;
    expect_input_error(ic, "zero_m",
                       {"/PartType0/Masses", "particle 5 (ID 6) has mass 0 (must be > 0)"});
  }

  TEST_CASE("negative mass") {
    auto ic = valid_ic();
    ic.value("Masses", 7) = -1;
    expect_input_error(ic, "negative_m",
                       {"/PartType0/Masses", "particle 7 (ID 8) has mass -1 (must be > 0)"});
  }

  TEST_CASE("zero h") {
    auto ic = valid_ic();
    ic.value("SmoothingLength", 4) = 0;
    expect_input_error(ic, "zero_h",
                       {"/PartType0/SmoothingLength", "particle 4 (ID 5) has smoothing length 0"});
  }

  TEST_CASE("negative u") {
    auto ic = valid_ic();
    ic.value("InternalEnergy", 3) = -2;
    expect_input_error(ic, "negative_u",
                       {"/PartType0/InternalEnergy", "particle 3 (ID 4) has internal energy -2"});
  }

  TEST_CASE("negative entropy (Flag_Entropy_ICs)") {
    auto ic = valid_ic();
    ic.header["Flag_Entropy_ICs"] = {{1, 0, 0, 0, 0, 0}, {6}, H5T_STD_U32LE};
    ic.value("InternalEnergy", 3) = -2;
    expect_input_error(ic, "negative_a",
                       {"/PartType0/InternalEnergy", "particle 3 (ID 4) has entropy -2"});
  }

  TEST_CASE("outside the box: x == BoxSize") {
    auto ic = valid_ic();
    ic.x(5, 0) = 1.0;
    expect_input_error(ic, "outside_hi",
                       {"/PartType0/Coordinates", "particle 5 (ID 6) has x = 1, outside [0, 1)"});
  }

  TEST_CASE("outside the box: negative y") {
    auto ic = valid_ic();
    ic.header["BoxSize"].values = {1, 2, 1};
    ic.x(2, 1) = -0.1;
    expect_input_error(
        ic, "outside_lo",
        {"/PartType0/Coordinates", "particle 2 (ID 3) has y = -0.1, outside [0, 2)"});
  }

  TEST_CASE("duplicate IDs") {
    auto ic = valid_ic();
    ic.value("ParticleIDs", 6) = 3;
    expect_input_error(ic, "duplicate_ids",
                       {"/PartType0/ParticleIDs", "particles 2 and 6 both have ID 3"});
  }

  TEST_CASE("negative ID") {
    auto ic = valid_ic();
    ic.gas["ParticleIDs"].type = H5T_STD_I64LE;
    ic.value("ParticleIDs", 4) = -5;
    expect_input_error(ic, "negative_id",
                       {"/PartType0/ParticleIDs", "particle 4 has ID -5 (must be >= 0)"});
  }

  TEST_CASE("unsigned ID above 2^63 - 1") {
    auto ic = valid_ic();
    ic.value("ParticleIDs", 1) = 1.5e19;
    expect_input_error(ic, "huge_id",
                       {"/PartType0/ParticleIDs", "at index 1 exceeds the signed 64-bit range"});
  }

  TEST_CASE("Dimension 4") {
    auto ic = valid_ic();
    ic.header["Dimension"].values[0] = 4;
    expect_input_error(ic, "dimension4", {"/Header/Dimension", "is 4 (must be 1, 2 or 3)"});
  }

  TEST_CASE("Dimension 2 with varying z") {
    auto ic = valid_ic();
    ic.header["Dimension"].values[0] = 2;
    expect_input_error(ic, "dimension2",
                       {"/PartType0/Coordinates", "particle 4 (ID 5) has z = 0.75",
                        "particle 0 has z = 0.25", "/Header/Dimension is 2"});
  }

  TEST_CASE("Dimension 1 with varying y") {
    auto ic = valid_ic();
    ic.header["Dimension"].values[0] = 1;
    expect_input_error(ic, "dimension1",
                       {"/PartType0/Coordinates", "particle 2 (ID 3) has y = 0.75"});
  }

  TEST_CASE("BoxSize negative") {
    auto ic = valid_ic();
    ic.header["BoxSize"].values = {1, -1, 1};
    expect_input_error(ic, "box_negative", {"/Header/BoxSize", "component y is -1"});
  }

  TEST_CASE("BoxSize scalar zero") {
    auto ic = valid_ic();
    ic.header["BoxSize"] = {{0}, {}};
    expect_input_error(ic, "box_zero", {"/Header/BoxSize", "is 0 (must be finite and > 0)"});
  }

  TEST_CASE("BoxSize NaN") {
    auto ic = valid_ic();
    ic.header["BoxSize"].values[2] = kNaN;
    expect_input_error(ic, "box_nan", {"/Header/BoxSize", "component z is nan"});
  }

  TEST_CASE("Masses absent and MassTable[0] zero") {
    auto ic = valid_ic();
    ic.gas.erase("Masses");
    expect_input_error(ic, "no_mass", {"/PartType0/Masses", "MassTable[0] is not > 0"});
  }
}
