#pragma once
// Per-particle checks on fields read from an input file. Each throws InputError naming the
// file, the dataset and the first offending particle by index and ID.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace sphtask::io::detail {

class ParticleChecks {
 public:
  // ids: of the particles first, first + 1, ... of the file (messages name them so).
  ParticleChecks(const std::string& path, const std::vector<std::int64_t>& ids, std::size_t first = 0)
      : path_(path), ids_(ids), first_(first) {}

  // IDs >= 0 and all different.
  void ids_valid(const std::string& dataset) const;
  // Every component of every particle is finite.
  void finite(const std::string& dataset, const std::array<std::vector<double>, 3>& x) const;
  // Finite and > 0; `quantity` names the values in the message ("mass").
  void positive(const std::string& dataset, const std::vector<double>& values,
                std::string_view quantity) const;
  // For d < dimension: 0 <= x[d] < box[d].
  void inside_box(const std::string& dataset, const std::array<std::vector<double>, 3>& x,
                  const std::array<double, 3>& box, int dimension) const;
  // For d >= dimension: x[d] is the same for all particles (a line or a plane).
  void flat(const std::string& dataset, const std::array<std::vector<double>, 3>& x,
            int dimension) const;

 private:
  std::string particle(std::size_t i) const;  // "particle 17 (ID 18)"
  [[noreturn]] void fail(const std::string& dataset, const std::string& problem) const;

  const std::string& path_;
  const std::vector<std::int64_t>& ids_;
  std::size_t first_;
};

}  // namespace sphtask::io::detail
