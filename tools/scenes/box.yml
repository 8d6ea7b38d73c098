# Uniform periodic box with a smooth shock-free flow, 3D, for performance (particle-updates per second),
# Gadget-2 scheme, 20 steps.
# IC:  tools/ics/make_box.py --dim 3 --n 48 --flow smooth -o box.hdf5   (n^3 particles; n 63: 250k)
# Run: build/tools/sphtask tools/scenes/box.yml -P InitialConditions:file_name=box.hdf5 -t 2 -o out
#      (the summary line "done: ... particle-updates/s on K threads" is the figure)
# Reference: none; compare thread counts (results are bitwise identical for any -t).

InitialConditions:
  file_name: box.hdf5        # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 1.0              # not reached: max_steps stops the run
  max_steps: 20

Snapshots:
  output_dir: output
  delta_time: 0              # initial and final state only

SPH:
  kernel: cubic_spline
  resolution_eta: 1.2348
  CFL_condition: 0.1
  viscosity: balsara
  viscosity_alpha: 0.8
  conduction_alpha: 0
