#pragma once
// The XDMF description of a run's snapshots (SWIFT writes one too): BASENAME.xmf beside them, a
// temporal collection with one grid per snapshot (its time, the particles as a polyvertex
// topology, Coordinates as geometry, every other PartType0 dataset as a scalar or vector
// attribute), so ParaView and VisIt open the whole run as a time series. Each grid is made from
// its snapshot file: the datasets' shapes and types, referenced by file name (relative: the
// directory may move).
#include <string>
#include <vector>

namespace sphtask::io {

// One snapshot's grid (XML). Throws InputError for a snapshot it cannot read.
std::string xdmf_grid(const std::string& snapshot_path);

// Writes xmf_path (atomically) with these grids, oldest first. Throws OutputError.
void write_xdmf(const std::string& xmf_path, const std::vector<std::string>& grids);

}  // namespace sphtask::io
