#include "snapshot.hpp"

#include "io/error.hpp"
#include "io/snapshot_writer.hpp"
#include "particle_setup.hpp"

namespace sphtask::detail {

void write_snapshot(const std::string& path, const SnapshotState& s) {
  const std::size_t n = s.solver.size();
  std::vector<io::FieldView> fields;
  for (tasks::OutputField& f : s.solver.snapshot_fields()) {
    const auto& u = f.units;
    fields.push_back({std::move(f.name), std::move(f.description), {u[0], u[1], u[2], u[3], u[4]}, f.components,
                      f.columns, f.integers, n, std::move(f.fill)});
  }
  io::SnapshotHeader h;
  h.dimension = s.dimension;
  h.box = s.box;
  h.time = s.time;
  h.periodic = s.scene.config.initial_conditions.periodic;
  h.n = n;
  h.code_version = std::string(version());
  h.compression = s.scene.plan.compression;
  const Config::InternalUnitSystem& u = s.scene.config.units;
  h.units = {u.UnitMass_in_cgs, u.UnitLength_in_cgs, u.UnitLength_in_cgs / u.UnitVelocity_in_cgs, u.UnitCurrent_in_cgs,
             u.UnitTemp_in_cgs};
  for (tasks::SchemeAttribute& a : s.solver.describe()) h.hydro_scheme.push_back({std::move(a.name), a.number, std::move(a.text)});
  for (auto& [key, value] : parameter_values(s.scene)) h.parameters.push_back({key, 0, value});
  try {
    io::write_snapshot(path, h, fields);
  } catch (const io::OutputError& e) {
    throw output_error(e.what());
  }
}

}  // namespace sphtask::detail
