#include <sphtask/engine.hpp>

#include <tbb/global_control.h>

#include <algorithm>

namespace sphtask {

struct ThreadAllowance::Impl {
  explicit Impl(int n) : control(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(std::max(1, n))) {}
  tbb::global_control control;
};

ThreadAllowance::ThreadAllowance(int n) : impl_(std::make_unique<Impl>(n)) {}

ThreadAllowance::~ThreadAllowance() = default;

}  // namespace sphtask
