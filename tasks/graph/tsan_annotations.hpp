#pragma once
// ThreadSanitizer cannot see the happens-before edges oneTBB's (uninstrumented) scheduler creates
// when a task spawned on one thread runs on another. Under TSan the task graph states its own
// edges with these calls, so TSan checks our node bodies against the graph's real ordering;
// in every other build they are empty.
#if defined(__SANITIZE_THREAD__)
#define SPHTASK_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define SPHTASK_TSAN 1
#endif
#endif

#ifdef SPHTASK_TSAN
#include <sanitizer/tsan_interface.h>
#endif

namespace sphtask::tasks {

inline void happens_before(void* sync) {
#ifdef SPHTASK_TSAN
  __tsan_release(sync);
#else
  (void)sync;
#endif
}

inline void happens_after(void* sync) {
#ifdef SPHTASK_TSAN
  __tsan_acquire(sync);
#else
  (void)sync;
#endif
}

}  // namespace sphtask::tasks
