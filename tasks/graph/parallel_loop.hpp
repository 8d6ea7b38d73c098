#pragma once
// A loop over [0, n) spread over the current arena's threads, for the host-side work between two
// fires (the re-sort, derived fields; parallel_pieces below for work inside a node). Its
// iterations must be independent, each writing only its own data, so the result is the same for
// any thread count. Iterations must not allocate: a worker's allocations grow its own malloc
// arena, which keeps the memory (Sedov 3D 64^3 peaked at 570 instead of 486 bytes per particle
// when the re-sort's workers allocated their scratch columns).
// Under TSan the loop states the edges oneTBB's uninstrumented scheduler creates
// (tsan_annotations.hpp): the host's writes before the loop happen before every iteration, and
// every iteration before the host goes on.
#include <cstddef>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "tasks/graph/tsan_annotations.hpp"

namespace sphtask::tasks {

// Chunks of `grain` iterations (simple_partitioner: the auto partitioner's bookkeeping is
// invisible to TSan and reads as races).
template <class F> void parallel_loop(std::size_t n, std::size_t grain, const F& f) {
  char before = 0, after = 0;
  happens_before(&before);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, grain), [&](const tbb::blocked_range<std::size_t>& r) {
    happens_after(&before);
    for (std::size_t i = r.begin(); i < r.end(); ++i) f(i);
    happens_before(&after);
  }, tbb::simple_partitioner{});
  happens_after(&after);
}

// The same from inside a node's body (its pieces, one an iteration), isolated: a thread waiting
// for the pieces runs only pieces, not another node that would hold this one up.
template <class F> void parallel_pieces(std::size_t n, const F& f) {
  tbb::this_task_arena::isolate([&] { parallel_loop(n, 1, f); });
}

}  // namespace sphtask::tasks
