# Noh implosion, 3D, periodic box of side 2 (unit inflow towards the centre, P0 = 1e-6), IAD scheme, to t = 0.6.
# IC:  tools/ics/make_noh.py --dim 3 --res 16 --box 2 -o noh_3d.hdf5   ((2 res)^3 particles; --box 2 keeps
#      the exact solution valid to t = 0.6 < L / (gamma + 1) = 0.75)
# Run: build/tools/sphtask tools/scenes/noh_3d_iad.yml -P InitialConditions:file_name=noh_3d.hdf5 -o out
# Score: tools/score.py noh out/snapshot_0001.hdf5 (exact Noh: L1 rho, plateau 64, centre: wall heating).
# Reference: no SWIFT 3D figure here; see noh_2d.yml.
# IAD scheme (SPH:scheme iad): Wendland C2 kernel, eta 1.4 (83 neighbours), Cullen-Dehnen switch,
# alpha in [0, 2], decay length 0.05, conduction 0.
# Why C2: the same error as the other scenes' Wendland C4 at eta 1.4 (124 neighbours) at 0.6 of the
# wall time. L1 rho at res 8 / 12 (wall time at 12, 2 threads): C4 1.4 14.49 / 16.74 (5.3 s); C2 1.4
# 14.54 / 16.73 (3.3 s); C2 1.5 14.11 / 16.72 (4.5 s); C2 1.6 13.63 / 16.70 (5.5 s, plateau 0.25 / 0.44
# of 64 against 0.31 / 0.51). Every kernel and eta tried stays above the Gadget-2 scheme (11.5 / 15.7) at
# these two resolutions, where the shock (r = 0.2) is 1.6 / 2.4 spacings out, within one kernel support
# of the centre. Resolved, the order turns: res 16 / 24 (32,768 / 110,592 particles), L1 rho 15.31 / 12.55
# (plateau 0.63 / 0.75 of 64; 9.2 / 27.1 s) against the Gadget-2 scheme's 17.36 / 15.95 (0.46 / 0.65;
# 3.5 / 13.0 s); C4 1.4 gives 15.29 / 12.56 (13.2 / 43.6 s), C2 1.5 15.74 / 13.14.
# (The wall times above were measured before the IAD force loop ran a pair per SIMD lane; the same
# runs take 0.7-0.8 of them since.)

InitialConditions:
  file_name: noh_3d.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 0.6

Snapshots:
  output_dir: output
  delta_time: 0                 # initial and final state only

SPH:
  scheme: iad                     # IAD gradients, reconstructed viscosity (tasks/schemes/iad)
  kernel: wendland_c2             # above
  resolution_eta: 1.4
  CFL_condition: 0.1
  viscosity: cullen_dehnen        # Cullen & Dehnen (2010) switch on the IAD velocity gradient
  viscosity_alpha_min: 0
  viscosity_alpha_max: 2
  viscosity_decay_length: 0.05    # alpha decays at the rate l c / h (l: this)
  conduction_alpha: 0
