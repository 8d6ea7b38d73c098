# Noh implosion, 3D, periodic box of side 2 (unit inflow towards the centre, P0 = 1e-6), Gadget-2 scheme, to t = 0.6.
# IC:  tools/ics/make_noh.py --dim 3 --res 16 --box 2 -o noh_3d.hdf5   ((2 res)^3 particles; --box 2 keeps
#      the exact solution valid to t = 0.6 < L / (gamma + 1) = 0.75)
# Run: build/tools/sphtask tools/scenes/noh_3d.yml -P InitialConditions:file_name=noh_3d.hdf5 -o out
# Score: tools/score.py noh out/snapshot_0001.hdf5 (exact Noh: L1 rho, plateau 64, centre: wall heating).
# Reference: no SWIFT 3D figure here; see noh_2d.yml.

InitialConditions:
  file_name: noh_3d.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 0.6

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
