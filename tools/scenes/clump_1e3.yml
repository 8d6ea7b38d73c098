# A cold dense clump (density contrast 1000) at rest in pressure equilibrium (P = 1) with a hot ambient
# gas, 3D, periodic unit box, Gadget-2 scheme, every particle active every step (global time step): the
# exact solution is the initial state. The hard case for a uniform cell grid (one region 1000 x denser).
# IC:  tools/ics/make_clump.py --dim 3 --n 32 --contrast 1000 -o clump_1e3.hdf5   (103,823 particles,
#      71,111 in the clump of radius 0.0803; n 12: 5.5k, n 20: 25k)
# Run: build/tools/sphtask tools/scenes/clump_1e3.yml -P InitialConditions:file_name=clump_1e3.hdf5 -t 2 -o out
# Score: tools/score.py clump out/snapshot_0000.hdf5 out/snapshot_0001.hdf5 (L1 of P - 1, r.m.s. velocity
#        over the ambient sound speed, share of the clump's particles still inside its initial radius).
# Reference: SWIFT's Gadget-2 SPH (this machine, scalar build, 2 threads), n 32: 0.23 s per step.

InitialConditions:
  file_name: clump_1e3.hdf5     # placeholder: give -P InitialConditions:file_name=...
  periodic: 1

TimeIntegration:
  time_end: 0.03                # 16, 26, 42 steps at n 12, 16, 20 (dt 1.95e-3 at n 12, 7.8e-4 at n 20)
  global_time_step: 1           # every particle active each step: the report's figure is time per full step

Snapshots:
  output_dir: output
  delta_time: 0                 # initial and final state only

SPH:
  kernel: cubic_spline
  resolution_eta: 1.2348
  CFL_condition: 0.1
  viscosity: balsara
  viscosity_alpha: 0.8
  conduction_alpha: 0
