# Kelvin-Helmholtz instability, 2D, periodic unit box (dense strip rho 2 moving at +0.5 in rho 1 at -0.5,
# P = 2.5, seeded k = 4 pi mode), Gadget-2 scheme, to t = 2 with snapshots every 0.05 (growth-rate fit).
# IC:  tools/ics/make_kh.py --res 64 -o kh.hdf5   (~0.75 res^2 particles, equal masses, seed amplitude 0.01)
# Run: build/tools/sphtask tools/scenes/kh.yml -P InitialConditions:file_name=kh.hdf5 -o out
# Score: tools/score.py kh out/snapshot_*.hdf5 (McNally et al. 2012 mode amplitude, growth rate fitted over
#        0.1 <= t <= 0.5 against linear theory sigma = 5.92).
# Reference: SWIFT's Gadget-2 SPH, 64^2-128^2: growth 0.75-1.8 against linear 5.9, no roll-up by t = 1.

InitialConditions:
  file_name: kh.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 2.0

Snapshots:
  output_dir: output
  delta_time: 0.05

SPH:
  kernel: cubic_spline
  resolution_eta: 1.2348
  CFL_condition: 0.1
  viscosity: balsara
  viscosity_alpha: 0.8
  conduction_alpha: 0
