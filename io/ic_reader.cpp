#include "io/ic_reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <initializer_list>

#include "io/hdf5_read.hpp"
#include "io/ic_header.hpp"
#include "io/particle_checks.hpp"

namespace sphtask::io {
namespace {

using detail::InputFile;

const std::string kGas = "/PartType0";

std::string shape_text(const std::vector<hsize_t>& dims) {
  std::string text = "(";
  for (std::size_t k = 0; k < dims.size(); ++k) text += fmt::format("{}{}", k ? ", " : "", dims[k]);
  return text + (dims.size() == 1 ? ",)" : ")");
}

// An n-value (ncomp == 1) or n x 3 dataset; n must match the header.
void check_shape(const InputFile& in, const std::string& name, const std::vector<hsize_t>& dims,
                 std::size_t n, int ncomp) {
  const bool rows_only = ncomp == 1;
  if (dims.size() != (rows_only ? 1u : 2u) || (!rows_only && dims[1] != 3)) {
    const std::vector<hsize_t> expected =
        rows_only ? std::vector<hsize_t>{n} : std::vector<hsize_t>{n, 3};
    in.fail(name, fmt::format("has shape {}, expected {}", shape_text(dims), shape_text(expected)));
  }
  if (dims[0] != n)
    in.fail(name, fmt::format("has {} particles but /Header/NumPart_Total has {}", dims[0], n));
}

// The first of `names` present in /PartType0, as a full path; missing names the first.
std::string find_dataset(const InputFile& in, std::initializer_list<const char*> names) {
  for (const char* name : names)
    if (in.has(kGas + "/" + name)) return kGas + "/" + name;
  std::string others;
  for (auto it = names.begin() + 1; it != names.end(); ++it) others += fmt::format(" nor {}", *it);
  in.fail(kGas + "/" + *names.begin(), fmt::format("missing dataset (found{})", others));
}

std::vector<double> read_field(const InputFile& in, const std::string& name, std::size_t n, int ncomp,
                               std::optional<detail::Rows> rows) {
  detail::Array<double> a = detail::read_doubles(in, name, rows);
  check_shape(in, name, a.dims, n, ncomp);
  return std::move(a.values);
}

// n x 3 row-major -> three component arrays.
std::array<std::vector<double>, 3> split(const std::vector<double>& rows, std::size_t n) {
  std::array<std::vector<double>, 3> x;
  for (int d = 0; d < 3; ++d) {
    x[d].resize(n);
    for (std::size_t i = 0; i < n; ++i) x[d][i] = rows[3 * i + d];
  }
  return x;
}

}  // namespace

InitialConditions read_ic(const std::string& path, int part, int parts) {
  h5::silence_errors();
  const InputFile in = detail::open_input(path);
  const detail::IcHeader header = detail::read_ic_header(in);
  detail::require_group(in, kGas);

  InitialConditions ic;
  ic.path = path;
  ic.dimension = header.dimension;
  ic.box = header.box;
  ic.time = header.time;
  ic.entropy_given = header.entropy_given;
  ic.total = header.n;
  ic.other_particles = header.others;
  const std::size_t n = ic.total;
  std::optional<detail::Rows> rows;
  if (parts > 1) {
    ic.first = n * static_cast<std::size_t>(part) / static_cast<std::size_t>(parts);
    rows = detail::Rows{ic.first, n * static_cast<std::size_t>(part + 1) / static_cast<std::size_t>(parts) - ic.first};
  }
  ic.n = rows ? rows->count : n;

  FieldNames names;
  names.ids = kGas + "/ParticleIDs";
  detail::Array<std::int64_t> id = detail::read_ints(in, names.ids, rows);
  check_shape(in, names.ids, id.dims, n, 1);
  ic.id = std::move(id.values);

  names.coordinates = kGas + "/Coordinates";
  ic.x = split(read_field(in, names.coordinates, n, 3, rows), ic.n);
  names.velocities = kGas + "/Velocities";
  ic.v = split(read_field(in, names.velocities, n, 3, rows), ic.n);

  names.masses = kGas + "/Masses";
  if (in.has(names.masses)) {
    ic.m = read_field(in, names.masses, n, 1, rows);
  } else if (std::isfinite(header.mass_table) && header.mass_table > 0) {
    ic.m.assign(ic.n, header.mass_table);  // Gadget's equal-mass shortcut
  } else {
    in.fail(names.masses, "missing dataset (and /Header/MassTable[0] is not > 0)");
  }

  names.smoothing_lengths = find_dataset(in, {"SmoothingLength", "SmoothingLengths"});
  ic.h = read_field(in, names.smoothing_lengths, n, 1, rows);
  // With Flag_Entropy_ICs the internal-energy dataset holds the entropy, as in Gadget.
  names.internal_energies = find_dataset(in, {"InternalEnergy", "InternalEnergies"});
  ic.u = read_field(in, names.internal_energies, n, 1, rows);

  validate(ic, names);
  return ic;
}

void fail_repeated_id(const InitialConditions& ic, std::uint64_t first, std::uint64_t second, std::int64_t id) {
  detail::fail_input(ic.path, kGas + "/ParticleIDs", fmt::format("particles {} and {} both have ID {}", first, second, id));
}

void validate(const InitialConditions& ic, const FieldNames& names) {
  if (ic.dimension < 1 || ic.dimension > 3)
    detail::fail_input(ic.path, "Dimension", fmt::format("is {} (must be 1, 2 or 3)", ic.dimension));
  for (int d = 0; d < ic.dimension; ++d)
    if (!(std::isfinite(ic.box[d]) && ic.box[d] > 0))
      detail::fail_input(ic.path, "BoxSize", fmt::format("component {} is {} (must be finite and > 0)", d, ic.box[d]));
  // IDs first: the other checks name particles by their ID.
  const detail::ParticleChecks check(ic.path, ic.id, ic.first);
  check.ids_valid(names.ids);
  check.finite(names.coordinates, ic.x);
  check.flat(names.coordinates, ic.x, ic.dimension);
  check.inside_box(names.coordinates, ic.x, ic.box, ic.dimension);
  check.finite(names.velocities, ic.v);
  check.positive(names.masses, ic.m, "mass");
  check.positive(names.smoothing_lengths, ic.h, "smoothing length");
  check.positive(names.internal_energies, ic.u, ic.entropy_given ? "entropy" : "internal energy");
}

std::vector<double> read_dataset(const std::string& path, const std::string& dataset) {
  h5::silence_errors();
  return detail::read_doubles(detail::open_input(path), dataset).values;
}

std::vector<std::int64_t> read_int_dataset(const std::string& path, const std::string& dataset) {
  h5::silence_errors();
  return detail::read_ints(detail::open_input(path), dataset).values;
}

}  // namespace sphtask::io
