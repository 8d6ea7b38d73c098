# Sedov-Taylor blast wave, 3D, periodic unit box, E = 1 into a cold gas (P0 = 1e-6), Gadget-2 scheme, to t = 0.05.
# IC:  tools/ics/make_sedov.py --dim 3 --res 32 -o sedov_3d.hdf5   (res^3 particles; res 64 = 262k as SWIFT's)
# Run: build/tools/sphtask tools/scenes/sedov_3d.yml -P InitialConditions:file_name=sedov_3d.hdf5 -o out
# Score: tools/score.py sedov out/snapshot_0001.hdf5 (exact Sedov-Taylor, tools/exact/sedov.py:
#        L1 of rho, P, v_r; peak and front radius against R_shock; energy).
# Reference: SWIFT's Gadget-2 SPH, 262k particles at t = 0.05: density peak 4% short of R_shock.

InitialConditions:
  file_name: sedov_3d.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 0.05
  dt_max: 1e-2                  # as SWIFT's reference run (its used_parameters.yml)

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
