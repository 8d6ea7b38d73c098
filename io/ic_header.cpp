#include "io/ic_header.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>

namespace sphtask::io::detail {
namespace {

const std::string kHeader = "/Header";

std::string object(const std::string& name) { return kHeader + "/" + name; }

// Gadget-2 writes 6 particle types, SWIFT 7; scalars may be stored as 1-element arrays.
template <class T>
void require_count(const InputFile& in, const std::string& name, const std::vector<T>& values,
                   std::initializer_list<std::size_t> allowed, const char* expected) {
  if (std::find(allowed.begin(), allowed.end(), values.size()) == allowed.end())
    in.fail(object(name), fmt::format("has {} entries, expected {}", values.size(), expected));
}

template <class T>
std::vector<T> required(const InputFile& in, const std::string& name,
                        const std::optional<std::vector<T>>& values) {
  if (!values) in.fail(object(name), "missing attribute");
  return *values;
}

// A scalar attribute (or a 1-element array) or `fallback` when absent.
double scalar(const InputFile& in, const std::string& name, double fallback) {
  const auto values = read_attribute(in, kHeader, name);
  if (!values) return fallback;
  require_count(in, name, *values, {1}, "1");
  if (!std::isfinite((*values)[0]))
    in.fail(object(name), fmt::format("is {} (must be finite)", (*values)[0]));
  return (*values)[0];
}

std::array<double, 3> box_size(const InputFile& in) {
  const auto values = required(in, "BoxSize", read_attribute(in, kHeader, "BoxSize"));
  require_count(in, "BoxSize", values, {1, 3}, "1 or 3");
  std::array<double, 3> box{};
  for (int d = 0; d < 3; ++d) {
    box[d] = values.size() == 1 ? values[0] : values[d];
    if (std::isfinite(box[d]) && box[d] > 0) continue;
    const std::string which = values.size() == 1 ? "is" : fmt::format("component {} is", "xyz"[d]);
    in.fail(object("BoxSize"), fmt::format("{} {} (must be finite and > 0)", which, box[d]));
  }
  return box;
}

// NumPart_Total[0] combined with the high word (SWIFT's NumPart_Total_HighWord or Gadget-2's
// NumPart_Total_HW), checked against NumPart_ThisFile; `others` gets the count of the other types.
std::size_t gas_count(const InputFile& in, std::uint64_t& others) {
  const auto total =
      required(in, "NumPart_Total", read_int_attribute(in, kHeader, "NumPart_Total"));
  require_count(in, "NumPart_Total", total, {6, 7}, "6 or 7");
  std::vector<std::int64_t> words(total.size(), 0);
  for (const std::string name : {"NumPart_Total_HighWord", "NumPart_Total_HW"}) {
    if (const auto w = read_int_attribute(in, kHeader, name)) {
      require_count(in, name, *w, {6, 7}, "6 or 7");
      for (std::size_t k = 0; k < std::min(w->size(), words.size()); ++k) words[k] = (*w)[k];
      break;
    }
  }
  const std::int64_t high = words[0];
  others = 0;
  for (std::size_t k = 1; k < total.size(); ++k)
    if (total[k] > 0 || words[k] > 0)
      others += (static_cast<std::uint64_t>(std::max<std::int64_t>(words[k], 0)) << 32) |
                static_cast<std::uint64_t>(std::max<std::int64_t>(total[k], 0));
  if (total[0] < 0 || high < 0)
    in.fail(object("NumPart_Total"),
            fmt::format("negative gas particle count ({}, high word {})", total[0], high));
  const std::uint64_t n =
      (static_cast<std::uint64_t>(high) << 32) | static_cast<std::uint64_t>(total[0]);
  if (n == 0) in.fail(object("NumPart_Total"), "no gas particles (type 0)");

  if (const auto this_file = read_int_attribute(in, kHeader, "NumPart_ThisFile")) {
    require_count(in, "NumPart_ThisFile", *this_file, {6, 7}, "6 or 7");
    if (static_cast<std::uint64_t>((*this_file)[0]) != n)
      in.fail(object("NumPart_ThisFile"),
              fmt::format("has {} gas particles but NumPart_Total has {}", (*this_file)[0], n));
  }
  return n;
}

}  // namespace

IcHeader read_ic_header(const InputFile& in) {
  require_group(in, kHeader);
  IcHeader h;

  const double files = scalar(in, "NumFilesPerSnapshot", 1);
  if (files != 1)
    in.fail(object("NumFilesPerSnapshot"),
            fmt::format("is {}: snapshots split over several files are not supported (must be 1)",
                        files));

  const double dimension = scalar(in, "Dimension", 3);
  if (dimension != 1 && dimension != 2 && dimension != 3)
    in.fail(object("Dimension"), fmt::format("is {} (must be 1, 2 or 3)", dimension));
  h.dimension = static_cast<int>(dimension);

  h.box = box_size(in);
  h.n = gas_count(in, h.others);
  h.time = scalar(in, "Time", 0);

  if (const auto flag = read_attribute(in, kHeader, "Flag_Entropy_ICs")) {
    if (flag->empty()) in.fail(object("Flag_Entropy_ICs"), "is empty");
    h.entropy_given = (*flag)[0] != 0;
  }
  if (const auto table = read_attribute(in, kHeader, "MassTable")) {
    require_count(in, "MassTable", *table, {6, 7}, "6 or 7");
    h.mass_table = (*table)[0];
  }
  return h;
}

}  // namespace sphtask::io::detail
