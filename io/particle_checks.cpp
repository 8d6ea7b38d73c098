#include "io/particle_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "io/hdf5_read.hpp"

namespace sphtask::io::detail {
namespace {
constexpr std::array<char, 3> kAxis = {'x', 'y', 'z'};
}

std::string ParticleChecks::particle(std::size_t i) const {
  return fmt::format("particle {} (ID {})", first_ + i, ids_[i]);
}

void ParticleChecks::fail(const std::string& dataset, const std::string& problem) const {
  fail_input(path_, dataset, problem);
}

void ParticleChecks::ids_valid(const std::string& dataset) const {
  for (std::size_t i = 0; i < ids_.size(); ++i)
    if (ids_[i] < 0) fail(dataset, fmt::format("particle {} has ID {} (must be >= 0)", first_ + i, ids_[i]));

  // Sorting (ID, index) pairs finds duplicates in O(N log N) without a hash table of N entries;
  // report the pair whose later particle comes first in the file.
  std::vector<std::pair<std::int64_t, std::size_t>> sorted(ids_.size());
  for (std::size_t i = 0; i < ids_.size(); ++i) sorted[i] = {ids_[i], i};
  std::sort(sorted.begin(), sorted.end());
  std::size_t first = 0, second = ids_.size();
  for (std::size_t k = 1; k < sorted.size(); ++k) {
    if (sorted[k].first == sorted[k - 1].first && sorted[k].second < second) {
      first = sorted[k - 1].second;
      second = sorted[k].second;
    }
  }
  if (second < ids_.size())
    fail(dataset, fmt::format("particles {} and {} both have ID {}", first_ + first, first_ + second, ids_[second]));
}

void ParticleChecks::finite(const std::string& dataset,
                            const std::array<std::vector<double>, 3>& x) const {
  for (std::size_t i = 0; i < ids_.size(); ++i)
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(x[d][i]))
        fail(dataset, fmt::format("{} has component {} = {} (must be finite)", particle(i),
                                  kAxis[d], x[d][i]));
}

void ParticleChecks::positive(const std::string& dataset, const std::vector<double>& values,
                              std::string_view quantity) const {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]))
      fail(dataset, fmt::format("{} has {} {} (must be finite)", particle(i), quantity, values[i]));
    if (values[i] <= 0)
      fail(dataset, fmt::format("{} has {} {} (must be > 0)", particle(i), quantity, values[i]));
  }
}

void ParticleChecks::inside_box(const std::string& dataset,
                                const std::array<std::vector<double>, 3>& x,
                                const std::array<double, 3>& box, int dimension) const {
  for (std::size_t i = 0; i < ids_.size(); ++i)
    for (int d = 0; d < dimension; ++d)
      if (!(x[d][i] >= 0 && x[d][i] < box[d]))
        fail(dataset, fmt::format("{} has {} = {}, outside [0, {}) (/Header/BoxSize)", particle(i),
                                  kAxis[d], x[d][i], box[d]));
}

void ParticleChecks::flat(const std::string& dataset, const std::array<std::vector<double>, 3>& x,
                          int dimension) const {
  for (int d = dimension; d < 3; ++d)
    for (std::size_t i = 1; i < ids_.size(); ++i)
      if (x[d][i] != x[d][0])
        fail(dataset,
             fmt::format("{} has {} = {} but particle 0 has {} = {} (/Header/Dimension is {}, "
                         "so {} must be the same for all particles)",
                         particle(i), kAxis[d], x[d][i], kAxis[d], x[d][0], dimension, kAxis[d]));
}

}  // namespace sphtask::io::detail
