// Block ownership and halos (domain.hpp).
#include "tasks/comm/domain.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#if SPHTASK_METIS
#include <metis.h>
#endif

namespace sphtask::tasks {

namespace {
// Contiguous runs of blocks, each near total/parts in weight (blocks are numbered block-major).
std::vector<int> contiguous_runs(const std::vector<double>& weights, int parts) {
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  std::vector<int> owner(weights.size());
  double before = 0;
  for (std::size_t b = 0; b < weights.size(); ++b) {
    owner[b] = std::min(parts - 1, static_cast<int>(std::floor((before + 0.5 * weights[b]) / total * parts)));
    before += weights[b];
  }
  return owner;
}
}  // namespace

bool partitioned_by_metis() { return SPHTASK_METIS != 0; }

std::vector<int> partition_blocks(const std::vector<std::vector<int>>& neighbours, const std::vector<double>& weights,
                                  int parts) {
  const std::size_t n = weights.size();
  if (parts <= 1 || n == 0) return std::vector<int>(n, 0);
  if (static_cast<std::size_t>(parts) >= n) {
    std::vector<int> owner(n);
    std::iota(owner.begin(), owner.end(), 0);
    return owner;
  }
#if SPHTASK_METIS
  // CSR adjacency without self edges; an edge weighs the particles of its two blocks (the pair
  // tasks across it), a block its particles (both at least 1: METIS wants positive integers).
  std::vector<idx_t> xadj{0}, adjncy, adjwgt, vwgt;
  for (std::size_t b = 0; b < n; ++b) {
    vwgt.push_back(static_cast<idx_t>(std::max(1.0, std::round(weights[b]))));
    for (int c : neighbours[b])
      if (c != static_cast<int>(b)) {
        adjncy.push_back(c);
        adjwgt.push_back(static_cast<idx_t>(std::max(1.0, std::round(weights[b] + weights[c]))));
      }
    xadj.push_back(static_cast<idx_t>(adjncy.size()));
  }
  idx_t nv = static_cast<idx_t>(n), ncon = 1, np = parts, cut = 0;
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 1;  // the same partition on every run
  std::vector<idx_t> part(n);
  // METIS may leave a part empty on a small graph of unequal weights (125 blocks over 7 ranks):
  // then the runs of blocks (empty only where one block outweighs two ranks' shares).
  if (METIS_PartGraphKway(&nv, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr, adjwgt.data(), &np, nullptr,
                          nullptr, options, &cut, part.data()) == METIS_OK) {
    std::vector<int> owner(part.begin(), part.end()), count(parts, 0);
    for (int o : owner) ++count[o];
    if (std::find(count.begin(), count.end(), 0) == count.end()) return owner;
  }
#else
  (void)neighbours;
#endif
  return contiguous_runs(weights, parts);
}

Domain make_domain(std::vector<int> owner, const std::vector<std::vector<int>>& neighbours, int rank, int ranks) {
  Domain d;
  d.rank = rank;
  d.ranks = ranks;
  const std::size_t n = owner.size();
  d.owner = std::move(owner);
  d.mine.assign(n, 0);
  d.kept.assign(n, 0);
  d.owned.assign(ranks, {});
  d.send.assign(ranks, {});
  d.recv.assign(ranks, {});
  for (std::size_t b = 0; b < n; ++b) {
    d.owned[d.owner[b]].push_back(static_cast<int>(b));
    if (d.owner[b] == rank) d.mine[b] = d.kept[b] = 1;
  }
  // Rank q keeps block b when q owns b or a block next to it; b is in q's halo when q keeps it and
  // does not own it. Send lists and receive lists are both in block order, so both sides pack and
  // unpack alike.
  d.keepers.assign(n, {});
  for (std::size_t b = 0; b < n; ++b) {
    std::vector<int>& k = d.keepers[b];
    k.push_back(d.owner[b]);
    for (int c : neighbours[b]) k.push_back(d.owner[c]);
    std::sort(k.begin(), k.end());
    k.erase(std::unique(k.begin(), k.end()), k.end());
    for (int q : k) {
      if (q == d.owner[b]) continue;
      if (d.owner[b] == rank) d.send[q].push_back(static_cast<int>(b));
      if (q == rank) {
        d.recv[d.owner[b]].push_back(static_cast<int>(b));
        d.kept[b] = 1;
        ++d.halo_blocks;
      }
    }
  }
  return d;
}

}  // namespace sphtask::tasks
