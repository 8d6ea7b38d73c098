# Kelvin-Helmholtz instability, 2D, periodic unit box (dense strip rho 2 moving at +0.5 in rho 1 at -0.5,
# P = 2.5, seeded k = 4 pi mode), modern scheme, to t = 2 with snapshots every 0.05 (growth-rate fit).
# IC:  tools/ics/make_kh.py --res 64 -o kh.hdf5   (~0.75 res^2 particles, equal masses, seed amplitude 0.01)
# Run: build/tools/sphtask tools/scenes/kh_modern.yml -P InitialConditions:file_name=kh.hdf5 -o out
# Score: tools/score.py kh out/snapshot_*.hdf5 (McNally et al. 2012 mode amplitude, growth rate fitted over
#        0.1 <= t <= 0.5 against linear theory sigma = 5.92).
# Reference: SWIFT's Gadget-2 SPH, 64^2-128^2: growth 0.75-1.8 against linear 5.9, no roll-up by t = 1.
# Modern variant: Morris & Monaghan (1997) viscosity switch, Wendland C2 kernel, eta 2.4 (~65 neighbours
# in 2D), artificial conduction alpha 1. Chosen from res 64 / 128 to t = 2, fitted sigma / 5.92 with
# conduction 1: eta 1.6 0.66 / -, eta 2.0 0.71 / 0.67, eta 2.4 0.74 / 0.78; without conduction
# 0.63-0.69 and the amplitude saturates at half the height. Default scheme: no growth (amplitude ~0.01).
# (Global time steps; with individual steps, res 64: eta 2.0 0.71, eta 2.4 0.74, default scheme 0.33.)

InitialConditions:
  file_name: kh.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 2.0

Snapshots:
  output_dir: output
  delta_time: 0.05

SPH:
  kernel: wendland_c2
  resolution_eta: 2.4
  CFL_condition: 0.1
  viscosity: morris_monaghan      # per-particle alpha in [alpha_min, alpha_max] (Morris & Monaghan 1997), times Balsara
  viscosity_alpha: 0.8
  viscosity_alpha_min: 0.1
  viscosity_alpha_max: 2
  viscosity_decay_length: 0.2
  conduction_alpha: 1             # artificial conduction of u across contacts
