// A sampling profiler to preload into a run (tools/hot_spots starts it; nothing links it): every
// 1/HZ of the process's CPU time (ITIMER_PROF; the kernel's tick bounds the rate) the signal lands
// on the running thread, whose program counter is kept. At exit the counters and the process's
// memory map are written to $SPHTASK_SAMPLER_OUT.{txt,maps} for the tool to resolve with addr2line.
// For machines where perf cannot run (virtual machines without PMU access).
#include <signal.h>
#include <sys/time.h>
#include <ucontext.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

constexpr int max_samples = 1 << 22;  // 32 MiB: over 4 hours of one thread's CPU at 250 Hz
std::uintptr_t samples[max_samples];
std::atomic<int> taken{0};

std::uintptr_t program_counter(const ucontext_t& uc) {
#if defined(__x86_64__)
  return static_cast<std::uintptr_t>(uc.uc_mcontext.gregs[REG_RIP]);
#elif defined(__aarch64__)
  return static_cast<std::uintptr_t>(uc.uc_mcontext.pc);
#else
#error "hot_spots' sampler knows the program counter of x86-64 and AArch64 only"
#endif
}

// Async-signal-safe: an atomic increment and a store.
void on_tick(int, siginfo_t*, void* context) {
  const int k = taken.fetch_add(1, std::memory_order_relaxed);
  if (k < max_samples) samples[k] = program_counter(*static_cast<const ucontext_t*>(context));
}

void set_timer(long interval_us) {
  const itimerval it{{0, interval_us}, {0, interval_us}};
  setitimer(ITIMER_PROF, &it, nullptr);
}

__attribute__((constructor)) void start() {
  struct sigaction sa;
  std::memset(&sa, 0, sizeof sa);
  sa.sa_sigaction = on_tick;
  sa.sa_flags = SA_SIGINFO | SA_RESTART;
  sigaction(SIGPROF, &sa, nullptr);
  const char* hz = std::getenv("SPHTASK_SAMPLER_HZ");
  const long rate = hz ? std::atol(hz) : 1000;
  set_timer(rate > 0 && rate <= 1000000 ? 1000000 / rate : 1000);
}

bool copy_file(const char* from, const char* to) {
  std::FILE* in = std::fopen(from, "r");
  if (!in) return false;
  std::FILE* out = std::fopen(to, "w");
  bool ok = out != nullptr;
  char buf[1 << 14];
  for (std::size_t n; ok && (n = std::fread(buf, 1, sizeof buf, in)) > 0;) ok = std::fwrite(buf, 1, n, out) == n;
  std::fclose(in);
  if (out) ok = std::fclose(out) == 0 && ok;
  return ok;
}

__attribute__((destructor)) void stop() {
  set_timer(0);
  const char* base = std::getenv("SPHTASK_SAMPLER_OUT");
  if (!base) return;
  char path[4096];
  std::snprintf(path, sizeof path, "%s.maps", base);
  if (!copy_file("/proc/self/maps", path)) return;
  std::snprintf(path, sizeof path, "%s.txt", base);
  std::FILE* f = std::fopen(path, "w");
  if (!f) return;
  const int n = std::min(taken.load(), max_samples);
  std::fprintf(f, "# samples %d taken %d\n", n, taken.load());
  for (int k = 0; k < n; ++k) std::fprintf(f, "%zx\n", static_cast<std::size_t>(samples[k]));
  std::fclose(f);
}

}  // namespace
