# Sod shock tube, 3D (box 1 x 1/8 x 1/8, periodic), Gadget-2 scheme (Balsara viscosity, cubic spline), to t = 0.1.
# IC:  tools/ics/make_sod.py --dim 3 --res 16 -o sod_3d.hdf5      (res 16: 18,432 particles; res 20 is SWIFT's IC)
# Run: build/tools/sphtask tools/scenes/sod_3d.yml -P InitialConditions:file_name=sod_3d.hdf5 -o out
# Score: tools/score.py sod out/snapshot_0001.hdf5 (exact Riemann solution, 0.25 <= x <= 0.75).
# Reference: SWIFT's Gadget-2 SPH, 18k particles: L1 rho 0.0255.

InitialConditions:
  file_name: sod_3d.hdf5        # placeholder: give -P InitialConditions:file_name=...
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
