# Sod shock tube, 1D, Gadget-2 scheme (Balsara viscosity, cubic spline), to t = 0.1.
# IC:  tools/ics/make_sod.py --dim 1 --res 64 -o sod_1d.hdf5      (res 64: 576 particles, periodic [0, 1])
# Run: build/tools/sphtask tools/scenes/sod_1d.yml -P InitialConditions:file_name=sod_1d.hdf5 -o out
# Score: tools/score.py sod out/snapshot_0001.hdf5 (exact Riemann solution, 0.25 <= x <= 0.75).
# Reference: SWIFT's Gadget-2 SPH, 576 particles: L1 rho 0.0028.

InitialConditions:
  file_name: sod_1d.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 0.1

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
