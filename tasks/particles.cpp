#include "tasks/particles.hpp"

#include <tbb/parallel_for_each.h>

namespace sphtask::tasks {

void Particles::resize(std::size_t n) {
  for_each_field([n](const FieldInfo&, std::span<Column* const> cols) {
    for (Column* c : cols) c->assign(n, 0.0);
  });
  id.assign(n, 0);
}

namespace {
template <class T> void gather(std::vector<T>& col, std::span<const std::uint32_t> order, std::vector<T>& scratch) {
  scratch.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = col[order[k]];
  col.swap(scratch);
}
}  // namespace

void Particles::permute(std::span<const std::uint32_t> order) {
  std::vector<Column*> columns;
  for_each_field([&](const FieldInfo&, std::span<Column* const> cols) {
    for (Column* c : cols) columns.push_back(c);
  });
  // Columns are independent: permute them in parallel, one scratch buffer per task.
  tbb::parallel_for_each(columns.begin(), columns.end(), [&](Column* c) {
    Column scratch;
    gather(*c, order, scratch);
  });
  std::vector<std::int64_t> scratch;
  gather(id, order, scratch);
}

std::size_t Particles::bytes() const {
  std::size_t b = id.capacity() * sizeof(std::int64_t);
  for_each_field([&](const FieldInfo&, std::span<const Column* const> cols) {
    for (const Column* c : cols) b += c->capacity() * sizeof(double);
  });
  return b;
}

}  // namespace sphtask::tasks
