#include "thread_check.hpp"

#include <sphtask/engine.hpp>

#include <fmt/format.h>
#include <pthread.h>
#include <sys/resource.h>

#include <condition_variable>
#include <cstring>
#include <mutex>
#include <vector>

namespace sphtask::detail {

namespace {
// oneTBB's worker stack on 64-bit machines (src/tbb/scheduler_common.h: ThreadStackSize).
constexpr std::size_t tbb_stack_bytes = std::size_t{4} << 20;

struct Gate {
  std::mutex m;
  std::condition_variable cv;
  bool open = false;
};

void* wait_at(void* arg) {
  Gate& g = *static_cast<Gate*>(arg);
  std::unique_lock lock(g.m);
  g.cv.wait(lock, [&] { return g.open; });
  return nullptr;
}

// A resource limit as text: "none", or its value (bytes as MiB).
std::string limit_of(int resource, bool bytes) {
  rlimit r{};
  if (getrlimit(resource, &r) != 0 || r.rlim_cur == RLIM_INFINITY) return "none";
  return bytes ? fmt::format("{:.0f} MiB", static_cast<double>(r.rlim_cur) / 1048576.0)
               : fmt::format("{}", static_cast<unsigned long long>(r.rlim_cur));
}
}  // namespace

void check_threads_can_start(int threads) {
  if (threads <= 1) return;
  Gate gate;
  std::vector<pthread_t> started;
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, tbb_stack_bytes);
  int error = 0;
  for (int k = 1; k < threads && error == 0; ++k) {
    pthread_t t;
    error = pthread_create(&t, &attr, wait_at, &gate);
    if (error == 0) started.push_back(t);
  }
  pthread_attr_destroy(&attr);
  {
    std::lock_guard lock(gate.m);
    gate.open = true;
  }
  gate.cv.notify_all();
  for (pthread_t t : started) pthread_join(t, nullptr);
  if (error != 0)
    throw input_error(fmt::format(
        "Scheduler:threads = {}: this process cannot start {} threads of {} MiB stack (pthread_create: {} after {}; "
        "address space limit {}, process limit {}): ask for fewer threads",
        threads, threads, tbb_stack_bytes >> 20, std::strerror(error), started.size() + 1, limit_of(RLIMIT_AS, true),
        limit_of(RLIMIT_NPROC, false)));
}

}  // namespace sphtask::detail
