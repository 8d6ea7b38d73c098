# Saitoh & Makino (2013) square test, 2D, periodic unit box (rho 4 square in rho 1, P = 2.5, v = 0: a
# static contact discontinuity; any pressure blip and rounding of the corners is error), modern scheme, to t = 1.
# IC:  tools/ics/make_square.py --res 64 -o square.hdf5   (7 res^2 / 16 particles, equal masses)
# Run: build/tools/sphtask tools/scenes/square_modern.yml -P InitialConditions:file_name=square.hdf5 -o out
# Score: tools/score.py square out/snapshot_0001.hdf5 (relative L1 of P; dense particles outside; corner gap).
# Reference: SWIFT's Gadget-2 SPH, 64 at t = 1: relative L1 P 0.036.
# Modern variant: Morris & Monaghan (1997) viscosity switch, Wendland C2 kernel, eta 1.6 (~29 neighbours
# in 2D), artificial conduction alpha 1. Chosen from res 64, t = 1: L1_P_rel with conduction 1 / 0:
# eta 1.6 0.025 / 0.083, eta 2.0 0.028 / 0.091, eta 2.4 0.033 / 0.108 (res 128: eta 1.6 0.021, 2.0 0.023);
# the corner gap is smallest at eta 1.6 too. Default scheme: 0.063 (res 64), 0.038 (res 128).
# (Global time steps; with individual steps, res 64: eta 1.6 0.025, eta 2.0 0.028, default scheme 0.063.)

InitialConditions:
  file_name: square.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 1.0

Snapshots:
  output_dir: output
  delta_time: 0                 # initial and final state only

SPH:
  kernel: wendland_c2
  resolution_eta: 1.6
  CFL_condition: 0.1
  viscosity: morris_monaghan      # per-particle alpha in [alpha_min, alpha_max] (Morris & Monaghan 1997), times Balsara
  viscosity_alpha: 0.8
  viscosity_alpha_min: 0.1
  viscosity_alpha_max: 2
  viscosity_decay_length: 0.2
  conduction_alpha: 1             # artificial conduction of u across contacts
