#pragma once
// A checkpoint's typed arrays (CheckpointArray, hydro_solver.hpp) from values and back: the type
// of each array follows from the C++ type saved, and restoring checks it, so a checkpoint holds
// no struct bytes and a damaged or foreign array is refused by name.
#include <fmt/format.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "tasks/solver/hydro_solver.hpp"

namespace sphtask::tasks {

// 3: the limiter's wake flag holds a bin; 4: cell trees; 5: typed arrays (no struct bytes);
// 6: a woken step keeps its start and ends at ti_end_woken (the slots lose "opened")
inline constexpr std::uint32_t checkpoint_format = 6;

// The element type of T as a checkpoint array stores it (CheckpointArray: numpy's kind and size).
template <class T> constexpr std::pair<char, std::uint8_t> element_type() {
  if constexpr (std::is_same_v<T, bool>) return {'u', 1};
  else if constexpr (std::is_same_v<T, char>) return {'s', 1};
  else if constexpr (std::is_floating_point_v<T>) {
    static_assert(sizeof(T) == 8, "checkpoints hold float64");
    return {'f', 8};
  } else {
    static_assert(std::is_integral_v<T> && (sizeof(T) == 1 || sizeof(T) == 4 || sizeof(T) == 8));
    return {std::is_signed_v<T> ? 'i' : 'u', static_cast<std::uint8_t>(sizeof(T))};
  }
}

template <class T> void put(Checkpoint& out, const std::string& name, const T* data, std::size_t n) {
  const auto [kind, size] = element_type<T>();
  const auto* b = reinterpret_cast<const std::byte*>(data);
  out[name] = CheckpointArray{kind, size, {b, b + n * sizeof(T)}};
}
template <class T> void put(Checkpoint& out, const std::string& name, const std::vector<T>& v) {
  put(out, name, v.data(), v.size());
}
template <class T> void put_value(Checkpoint& out, const std::string& name, const T& v) { put(out, name, &v, 1); }
inline void put_text(Checkpoint& out, const std::string& name, const std::string& text) {
  put(out, name, text.data(), text.size());
}

// Throws std::invalid_argument naming the array unless it is there with T's type.
inline const CheckpointArray& array_of(const Checkpoint& s, const std::string& name,
                                       std::pair<char, std::uint8_t> type) {
  const auto it = s.find(name);
  if (it == s.end()) throw std::invalid_argument("checkpoint: missing " + name);
  const CheckpointArray& a = it->second;
  if (a.kind != type.first || a.size != type.second || a.bytes.size() % a.size != 0)
    throw std::invalid_argument(fmt::format("checkpoint: {} holds '{}{}' values, expected '{}{}' (damaged?)", name,
                                            a.kind, a.size, type.first, type.second));
  return a;
}

template <class T> void restore_from(std::vector<T>& out, const Checkpoint& s, const std::string& name) {
  const CheckpointArray& a = array_of(s, name, element_type<T>());
  out.resize(a.bytes.size() / sizeof(T));
  if (!out.empty()) std::memcpy(out.data(), a.bytes.data(), a.bytes.size());  // empty: data() may be null
}

// One value (an array of one element).
template <class T> T value_of(const Checkpoint& s, const std::string& name) {
  std::vector<T> v;
  restore_from(v, s, name);
  if (v.size() != 1)
    throw std::invalid_argument(fmt::format("checkpoint: {} holds {} values, expected one", name, v.size()));
  return v[0];
}

inline std::string text_of(const Checkpoint& s, const std::string& name) {
  std::vector<char> v;
  restore_from(v, s, name);
  return {v.begin(), v.end()};
}

// Throws std::invalid_argument unless the checkpoint has this build's format.
inline void check_checkpoint_format(const Checkpoint& s) {
  const auto it = s.find("solver/format");
  if (it == s.end())
    throw std::invalid_argument(fmt::format(
        "checkpoint: written by an older sphtask (no format version); this build reads format {}", checkpoint_format));
  // Formats up to 4 kept every array as bytes: their version is a uint32 in four bytes.
  const CheckpointArray& f = it->second;
  std::uint32_t format = 0;
  if (f.kind == 'u' && (f.size == 4 || f.size == 1) && f.bytes.size() == 4) std::memcpy(&format, f.bytes.data(), 4);
  if (format != checkpoint_format)
    throw std::invalid_argument(
        fmt::format("checkpoint: format {}, but this build reads format {}", format, checkpoint_format));
}

}  // namespace sphtask::tasks
