# Gresho-Chan vortex, 2D, periodic unit box (a stationary vortex: any motion of the profile is error),
# modern scheme, to t = 1.
# IC:  tools/ics/make_gresho.py --res 64 -o gresho.hdf5   (res^2 particles on a square lattice)
# Run: build/tools/sphtask tools/scenes/gresho_modern.yml -P InitialConditions:file_name=gresho.hdf5 -o out
# Score: tools/score.py gresho out/snapshot_0001.hdf5 (L1 v_phi for r < 0.5; peak of binned v_phi, exact 1).
# Reference: SWIFT's Gadget-2 SPH, 64^2 at t = 1: L1 v_phi 0.19, peak 0.45.
# Modern variant: Morris & Monaghan (1997) viscosity switch, Wendland C2 kernel, eta 2.4 (~65 neighbours
# in 2D). Chosen from 64^2, t = 1 (2 threads): L1 v_phi / peak: eta 1.6 0.089 / 0.70, eta 2.0 0.061 / 0.81,
# eta 2.4 0.048 / 0.85; conduction_alpha 1 changes nothing (0.049), so it is off. Default scheme: 0.186 / 0.46.
# (Global time steps; with individual steps: eta 2.0 0.062, eta 2.4 0.050, default scheme 0.188.)

InitialConditions:
  file_name: gresho.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 1.0

Snapshots:
  output_dir: output
  delta_time: 0                 # initial and final state only

SPH:
  kernel: wendland_c2
  resolution_eta: 2.4
  CFL_condition: 0.1
  viscosity: morris_monaghan      # per-particle alpha in [alpha_min, alpha_max] (Morris & Monaghan 1997), times Balsara
  viscosity_alpha: 0.8
  viscosity_alpha_min: 0.1
  viscosity_alpha_max: 2
  viscosity_decay_length: 0.2
  conduction_alpha: 0             # measured: no help here
