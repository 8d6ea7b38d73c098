# Sod shock tube, 1D, IAD scheme, to t = 0.1.
# IC:  tools/ics/make_sod.py --dim 1 --res 64 -o sod_1d.hdf5      (res 64: 576 particles, periodic [0, 1])
# Run: build/tools/sphtask tools/scenes/sod_1d_iad.yml -P InitialConditions:file_name=sod_1d.hdf5 -o out
# Score: tools/score.py sod out/snapshot_0001.hdf5 (exact Riemann solution, 0.25 <= x <= 0.75).
# Reference: SWIFT's Gadget-2 SPH, 576 particles: L1 rho 0.0028.
# IAD scheme (SPH:scheme iad): cubic spline kernel at eta 1.2348 (the Gadget-2 scheme's, ~4.5 neighbours),
# Cullen-Dehnen switch, alpha in [0, 2], decay length 0.05, conduction 0. (1D: the Wendland kernels are
# 2D and 3D only; in 1D the moment "matrix" is a number, and needs no more neighbours to be well conditioned.)
# L1 rho at res 64 / 128: 0.0027 / 0.0014 (the Gadget-2 scheme 0.0030 / 0.0015). Tried: the quintic
# spline at eta 1.4, 0.0031 / 0.0017 (before); at eta 1.0, 1.1, 1.2, 1.7: 0.0052 / 0.0044, 0.0033 / 0.0019,
# 0.0029 / 0.0016, 0.0045 / 0.0029; the cubic spline at eta 1.1 and 1.4: 0.0031 / 0.0016, 0.0039 / 0.0028;
# conduction 0.5 or 1: 0.0034 / 0.0018-0.0019; alpha_max 1: 0.0031 / 0.0017; decay length 0.2: 0.0032 / 0.0021.

InitialConditions:
  file_name: sod_1d.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 0.1

Snapshots:
  output_dir: output
  delta_time: 0                 # initial and final state only

SPH:
  scheme: iad                     # IAD gradients, reconstructed viscosity (tasks/schemes/iad)
  kernel: cubic_spline
  resolution_eta: 1.2348
  CFL_condition: 0.1
  viscosity: cullen_dehnen        # Cullen & Dehnen (2010) switch on the IAD velocity gradient
  viscosity_alpha_min: 0
  viscosity_alpha_max: 2
  viscosity_decay_length: 0.05    # alpha decays at the rate l c / h (l: this)
  conduction_alpha: 0
