# Saitoh & Makino (2013) square test, 2D, periodic unit box (rho 4 square in rho 1, P = 2.5, v = 0: a
# static contact discontinuity; any pressure blip and rounding of the corners is error), Gadget-2 scheme, to t = 1.
# IC:  tools/ics/make_square.py --res 64 -o square.hdf5   (7 res^2 / 16 particles, equal masses)
# Run: build/tools/sphtask tools/scenes/square.yml -P InitialConditions:file_name=square.hdf5 -o out
# Score: tools/score.py square out/snapshot_0001.hdf5 (relative L1 of P; dense particles outside; corner gap).
# Reference: SWIFT's Gadget-2 SPH, 64 at t = 1: relative L1 P 0.036.

InitialConditions:
  file_name: square.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 1.0

Snapshots:
  output_dir: output
  delta_time: 0                 # initial and final state only

SPH:
  kernel: cubic_spline
  resolution_eta: 1.2348
  CFL_condition: 0.1
  viscosity: balsara
  viscosity_alpha: 0.8
  conduction_alpha: 0
