# Sedov-Taylor blast wave, 3D, periodic unit box, E = 1 into a cold gas (P0 = 1e-6), IAD scheme, to t = 0.05.
# IC:  tools/ics/make_sedov.py --dim 3 --res 32 -o sedov_3d.hdf5   (res^3 particles; res 64 = 262k as SWIFT's)
# Run: build/tools/sphtask tools/scenes/sedov_3d_iad.yml -P InitialConditions:file_name=sedov_3d.hdf5 -o out
# Score: tools/score.py sedov out/snapshot_0001.hdf5 (exact Sedov-Taylor, tools/exact/sedov.py:
#        L1 of rho, P, v_r; peak and front radius against R_shock; energy).
# Reference: SWIFT's Gadget-2 SPH, 262k particles at t = 0.05: density peak 4% short of R_shock.
# IAD scheme (SPH:scheme iad): Wendland C4 kernel, eta 1.4 (30 neighbours in 2D, 124 in 3D), Cullen-Dehnen switch,
# alpha in [0, 2], decay length 0.05, conduction 0.
# Res 32 as landed: L1 rho 0.115, density peak at 0.967 R_shock, E/E0 - 1 = -2.05e-3 (the Gadget-2 scheme: 0.118,
# 0.922). Chosen before the shock blend and the reconstruction's weight, L1 rho / energy error: decay 0.05:
# 0.136 / 7.6e-6; decay 0.2: 0.140 / 2.5e-3.
# Why one bin: with 3 bins this scheme loses 5.2e-3 of the energy on Sedov 3D res 32, while density_energy
# loses 5.1e-4 with the same bins; the cause is not found. Tried: the kernel's gradient in pairs with an
# inactive neighbour moves it to +1.2e-3, but that switch adds +5e-3 to +6e-3 in 2D (where the scheme loses
# 1e-3 with 3 bins), so it locates nothing and was not kept; drifting an inactive particle's C^-1 with its
# velocity gradient changes nothing (res 24: -4.65e-3 against -4.62e-3); alpha_max 1 gives -3.8e-3.

InitialConditions:
  file_name: sedov_3d.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 0.05
  dt_max: 1e-2                  # as SWIFT's reference run (its used_parameters.yml)
  max_bin_difference: 1         # neighbours within one bin (res 32: 3 bins E/E0 - 1 = -5.2e-3, 1 bin -2.05e-3; above)

Snapshots:
  output_dir: output
  delta_time: 0                 # initial and final state only

SPH:
  scheme: iad                     # IAD gradients, reconstructed viscosity (tasks/schemes/iad)
  kernel: wendland_c4
  resolution_eta: 1.4
  CFL_condition: 0.1
  viscosity: cullen_dehnen        # Cullen & Dehnen (2010) switch on the IAD velocity gradient
  viscosity_alpha_min: 0
  viscosity_alpha_max: 2
  viscosity_decay_length: 0.05    # alpha decays at the rate l c / h (l: this)
  conduction_alpha: 0
