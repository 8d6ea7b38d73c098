# Saitoh & Makino (2013) square test, 2D, periodic unit box (rho 4 square in rho 1, P = 2.5, v = 0: a
# static contact discontinuity; any pressure blip and rounding of the corners is error), IAD scheme, to t = 1.
# IC:  tools/ics/make_square.py --res 128 -o square.hdf5   (7 res^2 / 16 particles, equal masses; the outer
#      lattice is res/2 across: res 128 is SWIFT's "64^2", 7,168 particles)
# Run: build/tools/sphtask tools/scenes/square_iad.yml -P InitialConditions:file_name=square.hdf5 -o out
# Score: tools/score.py square out/snapshot_0001.hdf5 (relative L1 of P and of rho against the initial step;
#        dense particles outside; corner gap).
# Reference: SWIFT's Gadget-2 SPH, 64^2 (res 128 here) at t = 1: relative L1 P 0.036; SPHENIX 0.025.
# IAD scheme (SPH:scheme iad): quintic spline, eta 1.2 (21 neighbours), Cullen-Dehnen switch, alpha in [0, 2],
# decay length 0.05, conduction 1 (SPHENIX's largest alpha_D).
# A contact in pressure equilibrium: conduction smooths the u jump that the smoothed density turns into a
# pressure blip, and, since its signal velocity sqrt(|P_i - P_j| / rho) is not zero where P is noisy, it also
# leaks heat into the dense gas all along, which then expands (with Wendland C4 and conduction 4 the square's
# thermal energy is up 39% at t = 1). So L1 P falls and the density's shape (L1 rho) rises with conduction.
# Res 64 / 128 / 256, L1 P / L1 rho / corner gap (dense spacings): this file 0.031 / 0.190 / 2.7, 0.020 /
# 0.134 / 5.4, 0.015 / 0.094 / 9.2; the Gadget-2 scheme (square.yml) 0.063 / 0.164 / 4.9, 0.037 / 0.144 /
# 9.2, 0.021 / 0.102 / 14.4. At SWIFT's N (res 128) and above it is below the Gadget-2 scheme on all three
# and below SPHENIX's L1 P; at res 64 (a 32 x 32 square) it loses L1 rho.
# Tried, res 128 (L1 P / L1 rho / corner gap): Wendland C4 at eta 1.4 with conduction 1 / 2 / 4: 0.024 / 0.145
# / 6.6, 0.020 / 0.159 / 4.3, 0.016 / 0.186 / 2.5 (conduction 4 was this file's before); eta 1.3 with 2: 0.019
# / 0.154 / 5.5; the quintic at 1.2 with 1.5 / 2 / 3: 0.018 / 0.144 / 3.0, 0.017 / 0.154 / 5.0, 0.015 / 0.169 /
# 4.2. At res 64 (Wendland C4, eta 1.4, conduction 4 unless named; L1 P / L1 rho): the signal velocity linear in
# the jump, |P_i - P_j| / sqrt(rho P_mean), 0.035 / 0.206 (conduction 8: 0.028 / 0.211; 16 blows up, the
# time step not seeing conduction); conduction driven by the pressure jump, (P_i - P_j) / ((gamma - 1) rho)
# in place of u_i - u_j, which is zero at a contact in equilibrium: 0.049 / 0.204, or with the sound speed
# as signal velocity, conduction 1 / 2: 0.020 / 0.198, 0.019 / 0.217; a floor eps on |P_i - P_j| / P_mean
# of 0.03 / 0.1 / 0.3: 0.029 / 0.208, 0.049 / 0.187, 0.062 / 0.210; conduction on only until t = 0.1 / 0.3:
# 0.067 / 0.185, 0.037 / 0.194 (the blip comes back: conduction is needed throughout); the viscosity
# without reconstruction, alpha_min 0.1-0.3: within 4%; the cubic spline at eta 1.2348 with 2 / 4: 0.0245 /
# 0.215, 0.019 / 0.253; Wendland C2 with 4: 0.018 / 0.272.

InitialConditions:
  file_name: square.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 1.0

Snapshots:
  output_dir: output
  delta_time: 0                 # initial and final state only

SPH:
  scheme: iad                     # IAD gradients, reconstructed viscosity (tasks/schemes/iad)
  kernel: quintic_spline
  resolution_eta: 1.2
  CFL_condition: 0.1
  viscosity: cullen_dehnen        # Cullen & Dehnen (2010) switch on the IAD velocity gradient
  viscosity_alpha_min: 0
  viscosity_alpha_max: 2
  viscosity_decay_length: 0.05    # alpha decays at the rate l c / h (l: this)
  conduction_alpha: 1
