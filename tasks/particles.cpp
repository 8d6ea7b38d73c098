#include "tasks/particles.hpp"

#include <type_traits>

namespace sphtask::tasks {

void Particles::resize(std::size_t n) {
  for_each_field([n](const FieldInfo& info, std::span<Column* const> cols) {
    for (Column* c : cols) info.optional ? c->clear() : c->assign(n, 0.0);
  });
  for_each_integer_field([n](std::string_view, auto& col) { col.assign(n, 0); });
}

void Particles::allocate_missing(std::size_t n) {
  for_each_field([n](const FieldInfo& info, std::span<Column* const> cols) {
    for (Column* c : cols)
      if (!info.optional && c->size() != n) c->assign(n, 0.0);
  });
  for_each_integer_field([n](std::string_view, auto& col) {
    if (col.size() != n) col.assign(n, 0);
  });
}

void Particles::allocate_optional(std::string_view name, double value) {
  for_each_field([&](const FieldInfo& info, std::span<Column* const> cols) {
    if (info.optional && info.name == name) cols[0]->assign(size(), value);
  });
}

namespace {
template <class T> void gather(std::vector<T>& col, std::span<const std::uint32_t> order, std::vector<T>& scratch) {
  if (col.empty()) return;  // an optional field this scheme does not use
  scratch.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = col[order[k]];
  col.swap(scratch);
}
}  // namespace

void Particles::permute(std::span<const std::uint32_t> order) {
  // Serial: a few ms per 10^5 particles, only on the steps that re-sort.
  Column scratch;
  for_each_field([&](const FieldInfo&, std::span<Column* const> cols) {
    for (Column* c : cols) gather(*c, order, scratch);
  });
  for_each_integer_field([&](std::string_view, auto& col) {
    std::remove_reference_t<decltype(col)> scratch_int;
    gather(col, order, scratch_int);
  });
}

std::size_t Particles::bytes() const {
  std::size_t b = 0;
  for_each_integer_field([&](std::string_view, const auto& col) { b += col.capacity() * sizeof(col[0]); });
  for_each_field([&](const FieldInfo&, std::span<const Column* const> cols) {
    for (const Column* c : cols) b += c->capacity() * sizeof(double);
  });
  return b;
}

}  // namespace sphtask::tasks
