#pragma once
// Shared helpers of the io/ tests: temporary directories, a small IC written with the HDF5 C
// API that a test can break in one way, and a checked call of read_ic that must fail.
#include <hdf5.h>

#include <filesystem>
#include <initializer_list>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace sphtask::test {

// A fresh directory under the system temp dir, removed with everything in it.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

// One attribute or dataset: the values (HDF5 converts them to `type`) and the shape; or,
// when `text` is set, strings of that text in the same shape.
struct Values {
  Values() = default;
  Values(std::vector<double> v, std::vector<hsize_t> d, hid_t t = H5T_IEEE_F64LE)
      : values(std::move(v)), dims(std::move(d)), type(t) {}

  std::vector<double> values;
  std::vector<hsize_t> dims;  // empty: scalar
  hid_t type = H5T_IEEE_F64LE;
  std::string text;
};

// /Header attributes and /PartType0 datasets of a test IC, by name.
struct TestIc {
  bool header_group = true;
  bool gas_group = true;
  std::map<std::string, Values> header;
  std::map<std::string, Values> gas;

  double& x(std::size_t i, int d) { return gas.at("Coordinates").values.at(3 * i + d); }
  double& v(std::size_t i, int d) { return gas.at("Velocities").values.at(3 * i + d); }
  double& value(const std::string& dataset, std::size_t i) { return gas.at(dataset).values.at(i); }
};

// 8 particles on a 2x2x2 lattice (particle i at ((i&1), (i>>1&1), (i>>2&1)) * 0.5 + 0.25) in
// a unit box, v = (0.1 i, -0.2, 0.3), m = 1/8, h = 0.6, u = 1 + i/4, IDs i + 1; SWIFT's IC
// names and types (BoxSize 3-vector, NumPart_* 6 entries, Dimension 3).
TestIc valid_ic();
void write_ic(const TestIc& ic, const std::string& path);

// read_ic(path) must throw InputError with a one-line message and print nothing to stderr;
// returns the message.
std::string read_ic_error(const std::string& path);

// Writes `ic` as <name>.hdf5 in a fresh temp dir and checks that read_ic fails with a message
// that contains the file name and every one of `parts`.
void expect_input_error(const TestIc& ic, const std::string& name,
                        std::initializer_list<std::string> parts);

// The SWIFT reference data directory (tests/data/swift-sod3d).
std::string swift_data_dir();

}  // namespace sphtask::test
