#pragma once
// Whether this process can start the worker threads an engine's arena will want: oneTBB starts
// them lazily, deep inside a step, and a failure there (pthread_create under a memory or process
// limit) ends the process; this finds it before anything runs.
namespace sphtask::detail {

// Starts threads - 1 threads with oneTBB's worker stack size, then lets them end. Throws
// input_error naming the setting and the limit when that fails.
void check_threads_can_start(int threads);

}  // namespace sphtask::detail
