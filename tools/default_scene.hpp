#pragma once
// The built-in scene `sphtask` runs without -i: a 3D Sod shock tube made in memory, the same
// lattice as tools/ics/make_sod.py --dim 3 and the shared SWIFT reference IC.
#include <sphtask/engine.hpp>

namespace sphtask::tools {

// Periodic box 1 x 1/8 x 1/8, rho 1 / P 1 for x < 0.5 and rho 0.125 / P 0.1 beyond, cubic
// lattices of spacing (1/8)/res and twice that, equal masses. res = 16 gives 18,432 particles.
ParticleArrays sod_tube_3d(int res, double gamma);

}  // namespace sphtask::tools
