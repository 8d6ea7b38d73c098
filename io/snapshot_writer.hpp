#pragma once
// Writing snapshots in SWIFT's layout so swiftsimio- and yt-style readers work.
#include <array>
#include <string>
#include <vector>

#include "io/field_table.hpp"

namespace sphtask::io {

struct SnapshotHeader {
  int dimension = 3;
  std::array<double, 3> box{};
  double time = 0;
  bool periodic = true;
  std::size_t n = 0;
  std::string code = "sphtask";
  std::string code_version;
  int compression = 0;                  // deflate level of the datasets (with shuffle); 0: none
  // One code unit of mass, length, time, current and temperature in cgs (/Units).
  std::array<double, 5> units{1, 1, 1, 1, 1};
  std::vector<Attribute> hydro_scheme;  // /HydroScheme attributes
  std::vector<Attribute> parameters;    // /Parameters attributes ("Section:key")
};

// Writes /Header, /Units (cgs = 1), /HydroScheme, /Parameters, /RuntimePars
// (PeriodicBoundariesOn), /Policy, /SubgridScheme, /Code and /PartType0/<fields>, each dataset
// with the five unit-exponent attributes and a Description. Adds soft links with the singular
// names older readers (yt 4.1) expect: SmoothingLength -> SmoothingLengths,
// Density -> Densities, InternalEnergy -> InternalEnergies, Entropy -> Entropies,
// Pressure -> Pressures, and /GasParticles -> /PartType0. Header/RunName is the
// "MetaData:run_name" parameter when given (as in SWIFT), else "Untitled <code> simulation".
// The file is written as `path + ".tmp"`, synced and renamed to `path` when complete (its
// directory synced too); a disk without room for it is refused before writing; on any failure
// the temporary file is removed and OutputError is thrown.
void write_snapshot(const std::string& path, const SnapshotHeader& header,
                    const std::vector<FieldView>& fields);

}  // namespace sphtask::io
