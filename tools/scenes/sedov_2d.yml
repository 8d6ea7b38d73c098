# Sedov-Taylor blast wave, 2D, periodic unit box, E = 1 into a cold gas (P0 = 1e-6), Gadget-2 scheme, to t = 0.05.
# IC:  tools/ics/make_sedov.py --dim 2 --res 128 -o sedov_2d.hdf5   (res^2 particles, energy in a kernel of 2 spacings)
# Run: build/tools/sphtask tools/scenes/sedov_2d.yml -P InitialConditions:file_name=sedov_2d.hdf5 -o out
# Score: tools/score.py sedov out/snapshot_0001.hdf5 (exact Sedov-Taylor, tools/exact/sedov.py:
#        L1 of rho, P, v_r; peak and front radius against R_shock; energy).
# Reference: SWIFT's 3D figure (sedov_3d.yml): shock peak 4% short of R_shock at 262k particles.

InitialConditions:
  file_name: sedov_2d.hdf5        # placeholder: give -P InitialConditions:file_name=...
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
