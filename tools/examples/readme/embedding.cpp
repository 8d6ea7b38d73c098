// The README's embedding snippet, built with the project so that the README cannot drift from the
// public API: tests/cli/readme_blocks.py checks that the README's C++ block is this file's
// #include lines followed by the lines between the two markers, verbatim. Built, not run (it
// reads an ic.hdf5 of the user's).
#include <cstdio>
#include <sphtask/engine.hpp>

int main() {
  // README: from here
sphtask::Config config;                 // SWIFT's parameter names and defaults
config.scheduler.threads = 4;           // each engine has its own task arena
auto engine = sphtask::Engine::from_file("ic.hdf5", config);   // or Engine::from_arrays(...)
engine.run_until(0.2, [](const sphtask::StepInfo& s) { std::printf("%g %g\n", s.time, s.dt); });
sphtask::FieldView rho = engine.field("rho");   // valid until the next step; match particles by ids()
engine.write_snapshot("out.hdf5");
  // README: to here
  return rho.size > 0 ? 0 : 1;
}
