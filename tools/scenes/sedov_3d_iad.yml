# Sedov-Taylor blast wave, 3D, periodic unit box, E = 1 into a cold gas (P0 = 1e-6), IAD scheme, to t = 0.05.
# IC:  tools/ics/make_sedov.py --dim 3 --res 32 -o sedov_3d.hdf5   (res^3 particles; res 64 = 262k as SWIFT's)
# Run: build/tools/sphtask tools/scenes/sedov_3d_iad.yml -P InitialConditions:file_name=sedov_3d.hdf5 -o out
# Score: tools/score.py sedov out/snapshot_0001.hdf5 (exact Sedov-Taylor, tools/exact/sedov.py:
#        L1 of rho, P, v_r; peak and front radius against R_shock; energy).
# Reference: SWIFT's Gadget-2 SPH, 262k particles at t = 0.05: density peak 4% short of R_shock.
# IAD scheme (SPH:scheme iad): Wendland C2 kernel, eta 1.4 (83 neighbours), Cullen-Dehnen switch, alpha in [0,
# 1.5], decay length 0.05, conduction 0.
# Res 24 / 32 / 40 / 48 as landed: L1 rho 0.122 / 0.108 / 0.110 / 0.110 (the Gadget-2 scheme: 0.116 / 0.118 /
# 0.120 / 0.121), E/E0 - 1 -0.9e-3 / -1.2e-3 / -2.0e-3 / -3.4e-3; density peak at 0.967 R_shock at res 32 (the
# Gadget-2 scheme: 0.922).
# Why alpha_max 1.5: with 2 (landed before), 0.109 / 0.113 / 0.122 / 0.118 (-1.0e-3 / -0.9e-3 / -2.8e-3 /
# -3.9e-3): better at res 24 only, where the shock is 8 spacings out. alpha_max 1.25: 0.117 / 0.111 / 0.101 /
# 0.103, but the peak at res 32 one bin further in (0.922); 1.0: 0.130 / 0.119 / 0.104. beta 2 / 4 (3 here) at
# res 32, alpha_max 2: 0.112 / 0.119; decay length 0.1 / 0.025: 0.117 / 0.114. Sedov 2D prefers 2 (res 64 /
# 128 with 1.5: 0.121 / 0.099 against 0.115 / 0.093).
# The energy error grows with N and is erratic in the Courant factor: at res 48, CFL 0.1 / 0.08 / 0.07 / 0.05
# give -3.4e-3 / -3.3e-3 / -0.9e-3 / -2.1e-3 (alpha_max 1.5; the 0.05 run with 2), and CFL 0.07 gives -2.4e-3 at
# res 40; the Gadget-2 scheme's is 1.7e-4 at res 48. A shared step gives -0.9e-3 at res 40 (1 bin: -2.0e-3)
# for 8 times the updates. At res 48 the loss is made in the first 17 steps (t < 5.5e-4: -2.5e-3 of the final
# -3.4e-3), while the deposit's few hot particles start the blast.
# Why C2 (at alpha_max 2): Wendland C4 at eta 1.4 (124 neighbours, landed before) gives 0.107 / 0.115 / 0.121
# (-1.9e-3 / -2.05e-3 / -2.3e-3) at 4.1 / 10.1 / 20.5 s. Its density peak at res 24 sits one bin further out
# (0.989 against 0.929 R_shock, bins of half a spacing), but its peak is lower (0.419 of 4 against 0.425) and
# the front at the same radius (1.085 R_shock), so that is the argmax changing bin, not the shell moving.
# Chosen before the shock blend and the reconstruction's weight (C4), L1 rho / energy error: decay 0.05: 0.136
# / 7.6e-6; decay 0.2: 0.140 / 2.5e-3.
# Why one bin: with C2, 3 bins (or 2) give E/E0 - 1 = -1.0e-3 / -1.2e-3 / -3.5e-3 at res 24 / 32 / 40
# (alpha_max 2; 1.5: res 32 / 40 -1.0e-3 / -3.4e-3), over the 3e-3 bound at res 40, for 0.64 of the updates.
# With C4 (the experiments below, all on C4), 3 bins lose 5.2e-3 at res 32, while density_energy loses 5.1e-4
# with the same bins; no fix is found (where it arises: below). Tried: the kernel's gradient in pairs with an
# inactive neighbour moves it to +1.2e-3, but that switch adds +5e-3 to +6e-3 in 2D (where the scheme loses
# 1e-3 with 3 bins), so it locates nothing and was not kept; drifting an inactive particle's C^-1 with its
# velocity gradient changes nothing (res 24: -4.65e-3 against -4.62e-3); alpha_max 1 gives -3.8e-3.
# Where it is (res 32, runs stopped at t_end = T): E/E0 - 1 is the same with 1 and 3 bins to T = 6e-4, and
# 3.2e-3 apart from T = 7e-4 on (-1.39e-3 against -4.03e-3 at 7e-4; -1.0e-3 against -4.0e-3 at 2.5e-3): the 8
# hottest particles, at the centre, hold 3.3e-3 less thermal energy, their 24 neighbours 1.1e-3 more kinetic
# energy. The shock blend is involved: without it (IAD gradients in every pair) the bins change E/E0 - 1 by
# less than 5e-4 (res 24: +2.5e-3 and +2.1e-3, but L1 rho 0.153); the pair's viscosity at the larger of the
# two alphas instead of their mean halves the loss (3 bins: res 24 -2.4e-3, res 32 -3.8e-3; L1 rho res 32
# 0.118). With 3 bins, a limiter that keeps a pair within one bin wherever its shock indicator is above 0.1,
# 0.5 or 0.9 gives the 1-bin figures, with only 6-7% fewer updates than one bin everywhere. An inactive
# particle's alpha is stale: letting it take the largest alpha of the active neighbours it met (before its
# next force) makes E/E0 - 1 the same with 1 and 3 bins, but larger: res 24 / 32 -3.1e-3 / -3.8e-3 with 1 bin,
# -3.2e-3 / -3.9e-3 with 3 (L1 rho 0.113 / 0.117), and the same with approaching pairs only.
# Other kernels, 1 bin, res 32 (L1 rho): C4 1.5 0.116, C4 1.6 0.114, C6 1.4 0.116 (-4.1e-3), quintic spline
# 1.2 / 1.3 0.120 / 0.118, C2 1.6 0.114 (-2.4e-3); C2 1.3 / 1.5, res 24 / 32: 0.112 / 0.118 and 0.118 / 0.116.
# (The wall times above were measured before the IAD force loop ran a pair per SIMD lane; the same runs take
# 0.7-0.8 of them since.)

InitialConditions:
  file_name: sedov_3d.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 0.05
  dt_max: 1e-2                  # as SWIFT's reference run (its used_parameters.yml)
  max_bin_difference: 1         # neighbours within one bin (res 40: 3 bins E/E0 - 1 = -3.4e-3, 1 bin -2.0e-3; above)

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
  viscosity_alpha_max: 1.5         # above
  viscosity_decay_length: 0.05    # alpha decays at the rate l c / h (l: this)
  conduction_alpha: 0
