# tests/cli: the sphtask command line, end to end (Python scripts run with the system /usr/bin/python3,
# which has numpy, h5py, scipy and yt). Each takes the sphtask binary as its first argument; exit 77
# means skipped (e.g. the shared SWIFT data is absent). Run them with `ctest -L cli`.
set(SPHTASK_CLI_PYTHON /usr/bin/python3)
if(SPHTASK_SANITIZE)
  set(SPHTASK_CLI_TIMEOUT 900)
else()
  set(SPHTASK_CLI_TIMEOUT 120)
endif()

# sphtask_cli_test(<name> <script> [args...])
function(sphtask_cli_test name script)
  add_test(NAME ${name}
           COMMAND ${SPHTASK_CLI_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:sphtask> ${ARGN})
  # Sanitizer builds run 5-10 times slower: their timeout keeps the same (3x or more) headroom.
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77 LABELS cli TIMEOUT ${SPHTASK_CLI_TIMEOUT}
                       ENVIRONMENT "SPHTASK_SANITIZER=${SPHTASK_SANITIZE}")
endfunction()

# Bad ICs and options: exit 2, one "sphtask: error:" line naming file, dataset and particle, no output.
sphtask_cli_test(cli_bad_input bad_input.py)
# Options as the README writes them: --snapshot-times a,b (and before a parameter file) = output_times.
sphtask_cli_test(cli_options options.py)
# README.md's C++ blocks are the files of tools/examples/readme/, which the build compiles.
sphtask_cli_test(cli_readme_blocks readme_blocks.py)
# tools/score.py and plot.py read gamma from the snapshot: a gamma 1.4 Sod scores as with --gamma 1.4.
sphtask_cli_test(cli_score_gamma score_gamma.py)
# timesteps.txt (every step) and statistics.txt (energy, momentum, mass on a schedule) beside the
# snapshots: against the summary lines, on schedule, appended identically by a restart; the plot tool.
sphtask_cli_test(cli_run_logs run_logs.py)
# BASENAME.xmf as a real reader (libXdmf 3, tests/xdmf) sees it: every snapshot's time, points and
# datasets, value for value against h5py, after a run and after its continuation.
sphtask_cli_test(cli_xdmf xdmf.py ${SPHTASK_XDMF_READER})
# --dry-run's predicted peak memory within 20% of the run's measured peak (skipped under sanitizers).
sphtask_cli_test(cli_dry_run_memory dry_run_memory.py)
# used_parameters.yml (yaml-cpp's emitter) as PyYAML reads it, and as sphtask's own parameter file.
sphtask_cli_test(cli_used_parameters used_parameters.py)
# InternalUnitSystem: /Units, each dataset's conversion factors, unchanged values; yt in kpc (3D and 2D).
sphtask_cli_test(cli_units units.py)
# The built-in Sod tube's snapshots: SWIFT datasets, units, Description, Time, no *.tmp; yt reads them.
sphtask_cli_test(cli_snapshot_yt snapshot_yt.py)
# t = 0 densities, smoothing lengths, pressures, energies vs SWIFT's snapshot of the same IC (1e-4).
sphtask_cli_test(cli_swift_t0 swift_t0.py)
# Sod at t = 0.1, 1D and 3D, two resolutions each: L1 bounds and convergence.
sphtask_cli_test(cli_sod_convergence sod_convergence.py)
# The second scheme through the same graph: density-energy SPH on the same tubes and bounds.
sphtask_cli_test(cli_sod_density_energy sod_convergence.py density_energy)
# tools/score.py clump on synthetic snapshots: equilibrium scores 0, a perturbed state does not; report's work: line.
sphtask_cli_test(cli_score_clump score_clump.py)
# Hard cases through tools/scenes/*.yml: Sedov 3D (energy, front radius), Noh 2D plateau, square, Gresho, KH growth.
sphtask_cli_test(cli_hard_cases hard_cases.py)
# The same cases with the IAD scheme (SPH:scheme iad), in three tests of their own: under ASan (CI on
# 4c0c03a) the shocks (Sedov, Noh) took 202 s, the flows (the square at res 128, Gresho) 435 s and KH
# 276 s of the 900-s timeout.
sphtask_cli_test(cli_hard_cases_iad_shocks hard_cases.py iad_shocks)
sphtask_cli_test(cli_hard_cases_iad_flows hard_cases.py iad_flows)
sphtask_cli_test(cli_hard_cases_iad_kh hard_cases.py iad_kh)
# Individual time steps on Sedov 3D: energy, front, saved updates; the limiter on against off.
sphtask_cli_test(cli_time_bins time_bins.py)
# --timeline / --dump-graph on a tiny Sod tube: one row per DOT node per step, t1 >= t0, threads in range,
# every edge's order respected; tools/plot_timeline's critical path <= the step's span, PNG written.
sphtask_cli_test(cli_timeline timeline.py)
# tools/scaling's predicted speedups: the list scheduler on hand-built DAGs (chain, independent nodes,
# diamond, priority), its bounds on a recorded timeline, --predict's table and errors, --predict-from-run.
sphtask_cli_test(cli_scaling_predict scaling_predict.py)
# Trying to break it (issue "Nothing lost, nothing silent"): tiny and huge h, clumps in large boxes,
# checkpoint schedules, file-size limits, threads that cannot start, damaged checkpoints, replaced
# results, two runs in one directory, restart semantics, output counts, fsync, input problems.
sphtask_cli_test(cli_reliability reliability.py)
# A full disk (a small tmpfs; skipped without root): exit 4, no temporary file, earlier files intact.
sphtask_cli_test(cli_full_disk full_disk.py)
# Restarts with real signals: exit code 5 and a checkpoint on SIGTERM, --restart bitwise equal, a second SIGINT ends at once.
sphtask_cli_test(cli_restart restart.py)
# tools/hot_spots on the built-in tube: samples against the run's CPU time, tables consistent,
# the neighbour loops on top; errors and the command's exit status.
sphtask_cli_test(cli_hot_spots hot_spots.py)
# Across MPI ranks: 1, 2 and 4 ranks (and 2 x 2 threads) give the same bits on a box with time bins,
# Sod 3D and Sedov 3D; restarts at 2 and 4 ranks; bad input on every rank or on one: exit 2, one line.
# (MPI builds only, and not under ThreadSanitizer, which would mostly report OpenMPI's own threads.)
if(SPHTASK_MPI AND NOT SPHTASK_SANITIZE STREQUAL "thread")
  sphtask_cli_test(cli_mpi_ranks mpi_ranks.py)
endif()
