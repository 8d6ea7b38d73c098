# Sod shock tube, 3D (box 1 x 1/8 x 1/8, periodic), IAD scheme, to t = 0.1.
# IC:  tools/ics/make_sod.py --dim 3 --res 16 -o sod_3d.hdf5      (res 16: 18,432 particles; res 20 is SWIFT's IC)
# Run: build/tools/sphtask tools/scenes/sod_3d_iad.yml -P InitialConditions:file_name=sod_3d.hdf5 -o out
# Score: tools/score.py sod out/snapshot_0001.hdf5 (exact Riemann solution, 0.25 <= x <= 0.75).
# Reference: SWIFT's Gadget-2 SPH, 18k particles: L1 rho 0.0255.
# IAD scheme (SPH:scheme iad): Wendland C4 kernel, eta 1.5 (152 neighbours), Cullen-Dehnen switch,
# alpha in [0, 2], decay length 0.05, conduction 0.
# Why eta 1.5: the error here is the noise between the fronts more than their width, and more neighbours
# damp it (res 16, mean |rho - exact| over 0.25-0.75 further than 2 H from the rarefaction's head, the
# contact and the shock: 0.0170 at eta 1.4, 0.0073 at 1.5; within 2 H: 0.0129, 0.0109). L1 rho at res 16 /
# 32 (wall time at 32, 2 threads): eta 1.4 (the other scenes' 124 neighbours) 0.0150 / 0.0130 (86 s); eta
# 1.5 0.0092 / 0.0078 (66 s: the same 52 steps update every particle, fewer between them: 15.0 M updates
# against 25.4 M); eta 1.6 0.0067 / - ; eta 1.3 0.024 / - ; Wendland C2 at eta 1.4 / 1.5 / 1.6: 0.0170 /
# 0.0154, 0.0105 / 0.0095, 0.0083 / -.
# (The wall times above were measured before the IAD force loop ran a pair per SIMD lane; the same
# runs take 0.7-0.8 of them since.)

InitialConditions:
  file_name: sod_3d.hdf5        # placeholder: give -P InitialConditions:file_name=...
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
