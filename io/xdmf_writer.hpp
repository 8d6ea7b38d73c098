#pragma once
// The XDMF description of a run's snapshots (SWIFT writes one too): BASENAME.xmf beside them, a
// temporal collection with one grid per snapshot (its time, the particles as a polyvertex
// topology, Coordinates as geometry, every other PartType0 dataset as a scalar or vector
// attribute), so ParaView and VisIt open the whole run as a time series. The XML is made from
// the snapshot files themselves: their datasets' shapes and types, referenced by file name
// (relative: the directory may move).
#include <string>
#include <vector>

namespace sphtask::io {

// Writes xmf_path (atomically) for the given snapshots, oldest first. Throws InputError for a
// snapshot it cannot read and OutputError for a file it cannot write.
void write_xdmf(const std::string& xmf_path, const std::vector<std::string>& snapshot_paths);

}  // namespace sphtask::io
