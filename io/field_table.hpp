#pragma once
// A plain field table: what io/ reads and writes. io/ knows no particle store and no TBB;
// the engine describes its arrays with these views.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace sphtask::io {

// Exponents of the base units (mass, length, time, current, temperature), SWIFT's
// "U_M exponent" ... "U_T exponent" attributes.
struct UnitExponents {
  float mass = 0, length = 0, time = 0, current = 0, temperature = 0;
};

// One dataset of /PartType0: either up to three double components (each a separate
// contiguous array of n values; written as an n x ncomp dataset, or n when ncomp == 1),
// or values computed while writing (compute), or one array of 64-bit integer IDs.
struct FieldView {
  std::string name;         // dataset name, e.g. "Coordinates"
  std::string description;  // "Description" attribute
  UnitExponents units;
  int ncomp = 1;                                   // 1 or 3
  std::array<const double*, 3> comp{};             // component arrays (double fields)
  const std::int64_t* ids = nullptr;               // integer field (ParticleIDs) instead of comp
  std::size_t n = 0;
  // Instead of comp: fills out with rows [first, first + count) (count * ncomp values, row-major),
  // so derived fields are written a chunk at a time without a copy of n values.
  std::function<void(std::size_t first, std::size_t count, double* out)> compute = nullptr;
};

// A named scalar attribute for /HydroScheme, /Parameters and similar groups.
struct Attribute {
  std::string name;
  double number = 0;
  std::string text;  // when non-empty the attribute is written as a string
  bool is_text() const { return !text.empty(); }
};

}  // namespace sphtask::io
