# Gresho-Chan vortex, 2D, periodic unit box (a stationary vortex: any motion of the profile is error),
# Gadget-2 scheme, to t = 1.
# IC:  tools/ics/make_gresho.py --res 64 -o gresho.hdf5   (res^2 particles on a square lattice)
# Run: build/tools/sphtask tools/scenes/gresho.yml -P InitialConditions:file_name=gresho.hdf5 -o out
# Score: tools/score.py gresho out/snapshot_0001.hdf5 (L1 v_phi for r < 0.5; peak of binned v_phi, exact 1).
# Reference: SWIFT's Gadget-2 SPH, 64^2 at t = 1: L1 v_phi 0.19, peak 0.45.

InitialConditions:
  file_name: gresho.hdf5        # placeholder: give -P InitialConditions:file_name=...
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
