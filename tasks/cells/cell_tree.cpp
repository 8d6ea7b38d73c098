#include "tasks/cells/cell_tree.hpp"

#include <array>
#include <cstddef>

namespace sphtask::tasks {

namespace {

// Node k's particles, stably bucketed by their digit at this depth, become its non-empty children.
template <int D>
void split_node(std::size_t k, int depth, std::uint64_t* path, std::uint32_t* order, std::vector<TreeNode>& nodes,
                std::vector<std::uint64_t>& path_tmp, std::vector<std::uint32_t>& order_tmp) {
  constexpr int S = 1 << D;
  const std::uint32_t b = nodes[k].begin, e = nodes[k].end;
  const int shift = D * (max_tree_depth<D> - 1 - depth);
  auto digit = [&](std::uint64_t p) { return static_cast<int>((p >> shift) & (S - 1)); };
  std::array<std::uint32_t, S + 1> start{};
  for (std::uint32_t i = b; i < e; ++i) ++start[digit(path[i]) + 1];
  for (int s = 0; s < S; ++s) start[s + 1] += start[s];
  std::array<std::uint32_t, S> next;
  for (int s = 0; s < S; ++s) next[s] = start[s];
  path_tmp.resize(e - b);
  order_tmp.resize(e - b);
  for (std::uint32_t i = b; i < e; ++i) {
    const std::uint32_t to = next[digit(path[i])]++;
    path_tmp[to] = path[i];
    order_tmp[to] = order[i];
  }
  for (std::uint32_t i = b; i < e; ++i) {
    path[i] = path_tmp[i - b];
    order[i] = order_tmp[i - b];
  }
  const auto first = static_cast<std::uint32_t>(nodes.size());
  for (int s = 0; s < S; ++s)
    if (start[s] < start[s + 1]) nodes.push_back({b + start[s], b + start[s + 1], 0, 0});
  nodes[k].first_child = first;
  nodes[k].children = static_cast<std::uint32_t>(nodes.size()) - first;
  for (std::size_t c = first; c < nodes.size() && c < first + nodes[k].children; ++c)
    if (nodes[c].size() > leaf_particles<D> && depth + 1 < max_tree_depth<D>)
      split_node<D>(c, depth + 1, path, order, nodes, path_tmp, order_tmp);
}

}  // namespace

template <int D>
void build_cell_tree(std::uint32_t begin, std::uint32_t end, std::uint64_t* path, std::uint32_t* order,
                     std::vector<TreeNode>& nodes, std::vector<std::uint64_t>& path_tmp,
                     std::vector<std::uint32_t>& order_tmp) {
  const std::size_t root = nodes.size();
  nodes.push_back({begin, end, 0, 0});
  if (end - begin > leaf_particles<D>) split_node<D>(root, 0, path, order, nodes, path_tmp, order_tmp);
}

template void build_cell_tree<1>(std::uint32_t, std::uint32_t, std::uint64_t*, std::uint32_t*, std::vector<TreeNode>&,
                                 std::vector<std::uint64_t>&, std::vector<std::uint32_t>&);
template void build_cell_tree<2>(std::uint32_t, std::uint32_t, std::uint64_t*, std::uint32_t*, std::vector<TreeNode>&,
                                 std::vector<std::uint64_t>&, std::vector<std::uint32_t>&);
template void build_cell_tree<3>(std::uint32_t, std::uint32_t, std::uint64_t*, std::uint32_t*, std::vector<TreeNode>&,
                                 std::vector<std::uint64_t>&, std::vector<std::uint32_t>&);

}  // namespace sphtask::tasks
