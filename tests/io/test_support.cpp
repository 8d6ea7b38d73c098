#include "tests/io/test_support.hpp"

#include <doctest/doctest.h>
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>

#include "io/error.hpp"
#include "io/hdf5_handle.hpp"
#include "io/ic_reader.hpp"

namespace sphtask::test {
namespace fs = std::filesystem;

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  dir_ = fs::temp_directory_path() /
         ("sphtask_test_io_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  fs::remove_all(dir_);
  fs::create_directories(dir_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  fs::remove_all(dir_, ignored);
}

TestIc valid_ic() {
  constexpr std::size_t n = 8;
  TestIc ic;
  ic.header["BoxSize"] = {{1, 1, 1}, {3}};
  ic.header["NumPart_Total"] = {{n, 0, 0, 0, 0, 0}, {6}, H5T_STD_U32LE};
  ic.header["NumPart_Total_HighWord"] = {{0, 0, 0, 0, 0, 0}, {6}, H5T_STD_U32LE};
  ic.header["NumPart_ThisFile"] = {{n, 0, 0, 0, 0, 0}, {6}, H5T_STD_U64LE};
  ic.header["MassTable"] = {{0, 0, 0, 0, 0, 0}, {6}};
  ic.header["NumFilesPerSnapshot"] = {{1}, {}, H5T_STD_I32LE};
  ic.header["Flag_Entropy_ICs"] = {{0}, {}, H5T_STD_I32LE};
  ic.header["Dimension"] = {{3}, {}, H5T_STD_I32LE};
  ic.header["Time"] = {{0}, {}};

  Values x{{}, {n, 3}}, v{{}, {n, 3}}, m{{}, {n}}, h{{}, {n}}, u{{}, {n}},
      id{{}, {n}, H5T_STD_U64LE};
  for (std::size_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) x.values.push_back(0.25 + 0.5 * ((i >> d) & 1));
    v.values.insert(v.values.end(), {0.1 * i, -0.2, 0.3});
    m.values.push_back(1.0 / n);
    h.values.push_back(0.6);
    u.values.push_back(1 + 0.25 * i);
    id.values.push_back(i + 1);
  }
  ic.gas = {{"Coordinates", x},     {"Velocities", v},     {"Masses", m},
            {"SmoothingLength", h}, {"InternalEnergy", u}, {"ParticleIDs", id}};
  return ic;
}

namespace {

io::h5::Dataspace space_of(const Values& values) {
  if (values.dims.empty()) return io::h5::Dataspace(H5Screate(H5S_SCALAR));
  return io::h5::Dataspace(
      H5Screate_simple(static_cast<int>(values.dims.size()), values.dims.data(), nullptr));
}

std::size_t count_of(const Values& values) {
  std::size_t count = 1;
  for (hsize_t d : values.dims) count *= d;
  return count;
}

// The buffer and memory type for `values`; `strings` keeps the text copies alive.
std::pair<io::h5::Type, const void*> memory_of(const Values& values, std::string& strings) {
  if (values.text.empty()) return {io::h5::Type(H5Tcopy(H5T_NATIVE_DOUBLE)), values.values.data()};
  for (std::size_t k = 0; k < count_of(values); ++k) strings += values.text;
  return {io::h5::string_type(values.text.size()), strings.data()};
}

void write_attribute(hid_t group, const std::string& name, const Values& values) {
  std::string strings;
  auto [memory, buffer] = memory_of(values, strings);
  const hid_t file_type = values.text.empty() ? values.type : memory.get();
  const io::h5::Dataspace space = space_of(values);
  const io::h5::Attribute a(
      H5Acreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT));
  REQUIRE(a);
  REQUIRE(H5Awrite(a.get(), memory.get(), buffer) >= 0);
}

void write_dataset(hid_t group, const std::string& name, const Values& values) {
  std::string strings;
  auto [memory, buffer] = memory_of(values, strings);
  const hid_t file_type = values.text.empty() ? values.type : memory.get();
  const io::h5::Dataspace space = space_of(values);
  const io::h5::Dataset d(H5Dcreate2(group, name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                     H5P_DEFAULT, H5P_DEFAULT));
  REQUIRE(d);
  if (count_of(values) > 0)
    REQUIRE(H5Dwrite(d.get(), memory.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer) >= 0);
}

// Restores stderr and returns what was written to it meanwhile.
class StderrCapture {
 public:
  StderrCapture() : file_(std::tmpfile()) {
    std::fflush(stderr);
    saved_ = ::dup(2);
    ::dup2(::fileno(file_), 2);
  }
  std::string finish() {
    std::fflush(stderr);
    ::dup2(saved_, 2);
    ::close(saved_);
    std::string text;
    std::rewind(file_);
    for (int c; (c = std::fgetc(file_)) != EOF;) text += static_cast<char>(c);
    std::fclose(file_);
    return text;
  }

 private:
  std::FILE* file_;
  int saved_ = -1;
};

}  // namespace

void write_ic(const TestIc& ic, const std::string& path) {
  const io::h5::File file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  REQUIRE(file);
  if (ic.header_group) {
    const io::h5::Group g(H5Gcreate2(file.get(), "Header", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    for (const auto& [name, values] : ic.header) write_attribute(g.get(), name, values);
  }
  if (ic.gas_group) {
    const io::h5::Group g(
        H5Gcreate2(file.get(), "PartType0", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    for (const auto& [name, values] : ic.gas) write_dataset(g.get(), name, values);
  }
}

std::string read_ic_error(const std::string& path) {
  StderrCapture capture;
  std::string message;
  bool input_error = false;
  try {
    io::read_ic(path);
  } catch (const io::InputError& e) {
    input_error = true;
    message = e.what();
  } catch (...) {
  }
  const std::string noise = capture.finish();
  INFO("message: ", message);
  CHECK_MESSAGE(input_error, "read_ic did not throw InputError");
  CHECK(message.find('\n') == std::string::npos);
  CHECK_MESSAGE(noise.empty(), "stderr: ", noise);
  return message;
}

void expect_input_error(const TestIc& ic, const std::string& name,
                        std::initializer_list<std::string> parts) {
  const TempDir dir;
  const std::string path = dir.file(name + ".hdf5");
  write_ic(ic, path);
  const std::string message = read_ic_error(path);
  INFO("message: ", message);
  CHECK(message.find(name + ".hdf5") != std::string::npos);
  for (const std::string& part : parts)
    CHECK_MESSAGE(message.find(part) != std::string::npos, "missing: ", part);
}

std::string swift_data_dir() { return SPHTASK_TEST_DATA "/swift-sod3d"; }

}  // namespace sphtask::test
