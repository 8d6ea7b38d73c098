#pragma once
// Reading SWIFT / Gadget "type 3" HDF5 initial conditions and snapshots (PartType0 only).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace sphtask::io {

struct InitialConditions {
  std::string path;
  int dimension = 3;                      // Header/Dimension (default 3)
  std::array<double, 3> box{};            // Header/BoxSize (scalar means a cube)
  double time = 0;                        // Header/Time (default 0)
  bool entropy_given = false;             // Header/Flag_Entropy_ICs: u[] holds A instead of u
  std::size_t n = 0;                      // particles here: the file's, or one rank's share of them
  std::size_t first = 0, total = 0;       // the share: the file's particles first .. first + n - 1 of total
  std::uint64_t other_particles = 0;      // of types 1-5 (not gas): counted, not read
  // Components are separate arrays: x[0] has the n x coordinates, and so on. For
  // dimension < 3 the unused components are read too (and must be the same for all
  // particles, see read_ic).
  std::array<std::vector<double>, 3> x, v;
  std::vector<double> m;                  // Masses, or Header/MassTable[0] when Masses is absent
  std::vector<double> h;                  // SmoothingLength(s), SWIFT's convention (H = gamma_K h)
  std::vector<double> u;                  // InternalEnergy / InternalEnergies (or Entropies)
  std::vector<std::int64_t> id;           // ParticleIDs
};

// Reads /Header and /PartType0 of `path`, accepting the singular IC names (SmoothingLength,
// InternalEnergy) and the plural snapshot names (SmoothingLengths, InternalEnergies), and
// validates everything. Throws InputError with one line naming file, dataset and particle
// for: missing/unreadable/non-HDF5 file, missing group/dataset/attribute, wrong shapes or
// types, N mismatch between header and datasets, NumFilesPerSnapshot > 1, zero particles,
// NaN/inf anywhere, m <= 0, h <= 0, u <= 0, particles outside [0, BoxSize), duplicate IDs,
// Dimension not in {1,2,3} or inconsistent with the coordinates (an unused coordinate
// component that differs between particles), negative IDs. All particles at one point is
// not an error here.
//
// Across MPI ranks each reads its share (part of parts): the header and the shapes whole, and of
// every particle dataset the rows [total part / parts, total (part + 1) / parts), by hyperslab.
// The value checks then cover the share (duplicate IDs between shares are the caller's to find).
InitialConditions read_ic(const std::string& path, int part = 0, int parts = 1);

// Fails as read_ic does for two particles (places first < second in the file) with one ID, for a
// pair that ranks reading shares found between them.
[[noreturn]] void fail_repeated_id(const InitialConditions& ic, std::uint64_t first, std::uint64_t second,
                                   std::int64_t id);

// Names the value checks use in their messages: the datasets of a file, or the API's array names.
struct FieldNames {
  std::string ids, coordinates, velocities, masses, smoothing_lengths, internal_energies;
};
inline const FieldNames array_field_names{"id", "position", "velocity", "mass", "smoothing_length",
                                          "internal_energy"};

// The checks read_ic applies to the values (everything but the file's structure): Dimension and
// BoxSize, IDs >= 0 and distinct, finite coordinates and velocities, flat unused coordinate
// components, particles inside the box, finite and positive m, h and u. Array lengths must
// already be ic.n. Throws InputError naming ic.path, the field and the particle.
void validate(const InitialConditions& ic, const FieldNames& names);

// Reads one dataset as doubles (an n x k dataset comes back row-major, n*k values).
// For tests and tools that compare against other codes' snapshots.
std::vector<double> read_dataset(const std::string& path, const std::string& dataset);
std::vector<std::int64_t> read_int_dataset(const std::string& path, const std::string& dataset);

}  // namespace sphtask::io
