# Sod shock tube, 2D (box 1 x 1/8, periodic), IAD scheme, to t = 0.1.
# IC:  tools/ics/make_sod.py --dim 2 --res 32 -o sod_2d.hdf5      (res 32: 4,608 particles)
# Run: build/tools/sphtask tools/scenes/sod_2d_iad.yml -P InitialConditions:file_name=sod_2d.hdf5 -o out
# Score: tools/score.py sod out/snapshot_0001.hdf5 (exact Riemann solution, 0.25 <= x <= 0.75).
# Reference: no published SWIFT 2D figure; compare with sod_1d.yml / sod_3d.yml.
# IAD scheme (SPH:scheme iad): Wendland C4 kernel, eta 1.5 (33 neighbours), Cullen-Dehnen switch,
# alpha in [0, 2], decay length 0.05, conduction 0.
# Why eta 1.5 (as sod_3d_iad.yml): L1 rho at res 32 / 64 (wall time at 64, 2 threads): eta 1.4 0.0064 /
# 0.0049 (4.9 s, 6.6 M updates); eta 1.5 0.0049 / 0.0036 (3.5 s, 4.0 M); eta 1.6 0.0051 / 0.0034 (3.7 s).
# (The wall times above were measured before the IAD force loop ran a pair per SIMD lane; the same
# runs take 0.7-0.8 of them since.)

InitialConditions:
  file_name: sod_2d.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 0.1

Snapshots:
  output_dir: output
  delta_time: 0                 # initial and final state only

SPH:
  scheme: iad                     # IAD gradients, reconstructed viscosity (tasks/schemes/iad)
  kernel: wendland_c4
  resolution_eta: 1.5             # above
  CFL_condition: 0.1
  viscosity: cullen_dehnen        # Cullen & Dehnen (2010) switch on the IAD velocity gradient
  viscosity_alpha_min: 0
  viscosity_alpha_max: 2
  viscosity_decay_length: 0.05    # alpha decays at the rate l c / h (l: this)
  conduction_alpha: 0
