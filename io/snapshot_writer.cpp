#include "io/snapshot_writer.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <utility>

#include "io/durable_file.hpp"
#include "io/error.hpp"
#include "io/hdf5_write.hpp"

namespace sphtask::io {
namespace {

using detail::create_group;
using detail::write_attribute;
using detail::write_scalar;

// Singular names older readers (yt 4.1) look for, linked to SWIFT's plural datasets.
constexpr std::pair<const char*, const char*> kSingularLinks[] = {
    {"SmoothingLength", "SmoothingLengths"},
    {"Density", "Densities"},
    {"InternalEnergy", "InternalEnergies"},
    {"Entropy", "Entropies"},
    {"Pressure", "Pressures"}};

// Why `f` cannot be written with n particles, or "" when it can.
std::string field_problem(const FieldView& f, std::size_t n) {
  if (f.name.empty()) return "has no name";
  if (f.n != n) return fmt::format("has {} values but the header says n = {}", f.n, n);
  if (f.ids != nullptr) return "";
  if (f.ncomp != 1 && f.ncomp != 3) return fmt::format("has ncomp = {} (must be 1 or 3)", f.ncomp);
  if (f.compute) return "";
  for (int k = 0; k < f.ncomp; ++k)
    if (f.n > 0 && f.comp[k] == nullptr)
      return fmt::format("has a null pointer for component {}", k);
  return "";
}

// SWIFT's RunName comes from the MetaData:run_name parameter, with the same default.
std::string run_name(const SnapshotHeader& header) {
  for (const Attribute& a : header.parameters)
    if (a.name == "MetaData:run_name" && a.is_text()) return a.text;
  return fmt::format("Untitled {} simulation", header.code);
}

void write_header(hid_t file, const SnapshotHeader& header) {
  const h5::Group g = create_group(file, "Header");
  const hid_t loc = g.get();
  write_attribute(loc, "BoxSize", std::span<const double>(header.box));
  write_scalar(loc, "Time", header.time);
  write_scalar<std::int32_t>(loc, "Dimension", header.dimension);
  // Six particle types as in Gadget; only type 0 (gas) is used.
  std::array<std::int64_t, 6> this_file{};
  std::array<std::uint32_t, 6> low{}, high{};
  this_file[0] = static_cast<std::int64_t>(header.n);
  low[0] = static_cast<std::uint32_t>(header.n & 0xffffffffu);
  high[0] = static_cast<std::uint32_t>(static_cast<std::uint64_t>(header.n) >> 32);
  write_attribute(loc, "NumPart_ThisFile", std::span<const std::int64_t>(this_file));
  write_attribute(loc, "NumPart_Total", std::span<const std::uint32_t>(low));
  write_attribute(loc, "NumPart_Total_HighWord", std::span<const std::uint32_t>(high));
  write_attribute(loc, "MassTable", std::span<const double>(std::array<double, 6>{}));
  write_attribute(loc, "Flag_Entropy_ICs",
                  std::span<const std::uint32_t>(std::array<std::uint32_t, 6>{}));
  write_scalar<std::int32_t>(loc, "NumFilesPerSnapshot", 1);
  // Header/Code names the file's layout, SWIFT's, which is how readers such as yt.load recognise
  // it (yt's SWIFT frontend tests exactly this); /Code names the program that wrote the file.
  write_attribute(loc, "Code", std::string("SWIFT"));
  write_attribute(loc, "RunName", run_name(header));
}

// Snapshot values are in code units; these say what one code unit is in cgs.
void write_units(hid_t file, const char* name, const std::array<double, 5>& units) {
  const h5::Group g = create_group(file, name);
  const char* names[5] = {"Unit mass in cgs (U_M)", "Unit length in cgs (U_L)", "Unit time in cgs (U_t)",
                          "Unit current in cgs (U_I)", "Unit temperature in cgs (U_T)"};
  for (int k = 0; k < 5; ++k) write_scalar(g.get(), names[k], units[k]);
}

// A dataset's value times this is in cgs: U_M^a U_L^b U_t^c U_I^d U_T^e for its exponents.
double cgs_factor(const UnitExponents& e, const std::array<double, 5>& u) {
  return std::pow(u[0], e.mass) * std::pow(u[1], e.length) * std::pow(u[2], e.time) * std::pow(u[3], e.current) *
         std::pow(u[4], e.temperature);
}

void write_attributes(hid_t file, const char* name, const std::vector<Attribute>& attributes) {
  const h5::Group g = create_group(file, name);
  for (const Attribute& a : attributes) {
    if (a.is_text())
      write_attribute(g.get(), a.name, a.text);
    else
      write_scalar(g.get(), a.name, a.number);
  }
}

// The groups yt's SWIFT frontend opens unconditionally.
void write_run_groups(hid_t file, const SnapshotHeader& header) {
  {
    const h5::Group g = create_group(file, "RuntimePars");
    write_scalar<std::int32_t>(g.get(), "PeriodicBoundariesOn", header.periodic ? 1 : 0);
  }
  {
    const h5::Group g = create_group(file, "Policy");
    write_scalar<std::int32_t>(g.get(), "cosmological integration", 0);
  }
  create_group(file, "SubgridScheme");
  const h5::Group g = create_group(file, "Code");
  write_attribute(g.get(), "Code", header.code);
  write_attribute(g.get(), "Code Version", header.code_version);
}

void write_field(hid_t group, const FieldView& f, int deflate, const std::array<double, 5>& units) {
  h5::Dataset d;
  if (f.ids != nullptr) {
    d = detail::write_dataset(group, f.name, f.ids, f.n, deflate);
  } else if (f.compute) {
    d = detail::write_dataset_chunked(group, f.name, f.n, f.ncomp, f.compute, deflate);
  } else if (f.ncomp == 1) {
    d = detail::write_dataset(group, f.name, f.comp[0], f.n, 1, deflate);
  } else {
    // HDF5 wants n x 3 row-major; we hold components: interleave a chunk at a time.
    d = detail::write_dataset_chunked(group, f.name, f.n, 3, [&](std::size_t first, std::size_t count, double* out) {
      for (std::size_t i = 0; i < count; ++i)
        for (int k = 0; k < 3; ++k) out[3 * i + k] = f.comp[k][first + i];
    }, deflate);
  }
  const hid_t loc = d.get();
  write_scalar(loc, "U_M exponent", f.units.mass);
  write_scalar(loc, "U_L exponent", f.units.length);
  write_scalar(loc, "U_t exponent", f.units.time);
  write_scalar(loc, "U_I exponent", f.units.current);
  write_scalar(loc, "U_T exponent", f.units.temperature);
  write_scalar(loc, "h-scale exponent", 0.0f);  // no cosmology: no h or a factors
  write_scalar(loc, "a-scale exponent", 0.0f);
  // SWIFT's names; without cosmology the two factors are the same.
  const double factor = cgs_factor(f.units, units);
  write_scalar(loc, "Conversion factor to CGS (not including cosmological corrections)", factor);
  write_scalar(loc, "Conversion factor to physical CGS (including cosmological corrections)", factor);
  write_attribute(loc, "Description", f.description);
}

void write_particles(hid_t file, const std::vector<FieldView>& fields, int deflate,
                     const std::array<double, 5>& units) {
  const h5::Group g = create_group(file, "PartType0");
  auto has = [&](const char* name) {
    for (const FieldView& f : fields)
      if (f.name == name) return true;
    return false;
  };
  for (const FieldView& f : fields) write_field(g.get(), f, deflate, units);
  for (const auto& [singular, plural] : kSingularLinks)
    if (has(plural) && !has(singular))
      detail::create_soft_link(g.get(), fmt::format("/PartType0/{}", plural), singular);
  detail::create_soft_link(file, "/PartType0", "GasParticles");
}

void write_file(const std::string& name, const SnapshotHeader& header,
                const std::vector<FieldView>& fields) {
  errno = 0;
  h5::File file(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  if (!file)
    throw OutputError(
        fmt::format("cannot create {} ({})", name, errno ? std::strerror(errno) : "HDF5 error"));
  const hid_t f = file.get();
  write_header(f, header);
  write_units(f, "Units", header.units);
  write_units(f, "InternalCodeUnits", header.units);
  write_attributes(f, "HydroScheme", header.hydro_scheme);
  write_attributes(f, "Parameters", header.parameters);
  write_run_groups(f, header);
  write_particles(f, fields, header.compression, header.units);
  // Closing flushes the metadata: a full disk may only show here.
  if (file.close() < 0) throw OutputError(fmt::format("cannot close {} (disk full?)", name));
}

}  // namespace

void write_snapshot(const std::string& path, const SnapshotHeader& header,
                    const std::vector<FieldView>& fields) {
  h5::silence_errors();
  for (const FieldView& f : fields)
    if (const std::string problem = field_problem(f, header.n); !problem.empty())
      throw OutputError(fmt::format("{}: field \"{}\" {}", path, f.name, problem));
  // The datasets' bytes and a margin for the metadata (~25 KB measured): a full disk is found
  // before writing.
  std::uint64_t bytes = 64 << 10;
  for (const FieldView& f : fields) bytes += static_cast<std::uint64_t>(f.n) * static_cast<std::uint64_t>(f.ncomp) * 8;
  require_space(path, bytes);
  const std::string tmp = path + ".tmp";
  try {
    write_file(tmp, header, fields);
  } catch (const std::exception& e) {  // OutputError, or bad_alloc for the row buffer
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw OutputError(fmt::format("{}: {}", path, e.what()));
  }
  commit_file(tmp, path);
  // HDF5 keeps the blocks it freed on free lists of its own (1.7 MB after a 64^3 snapshot),
  // which would stay resident through the run.
  H5garbage_collect();
}

}  // namespace sphtask::io
