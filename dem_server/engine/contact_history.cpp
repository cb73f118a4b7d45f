#include "demfdm/dem/contact_history.hpp"

#include <algorithm>
#include <numeric>

namespace demfdm::dem {

void WallContactList::keep_entries(const std::vector<char>& keep) {
  for_each_column(*this, [&keep](auto& column) {
    std::size_t kept = 0;
    for (std::size_t c = 0; c < column.size(); ++c) {
      if (keep[c]) column[kept++] = column[c];
    }
    column.resize(kept);
  });
}

namespace {
std::uint64_t pair_key(std::uint32_t id_a, std::uint32_t id_b) {
  const std::uint64_t lo = std::min(id_a, id_b), hi = std::max(id_a, id_b);
  return (lo << 32) | hi;
}
}  // namespace

HistoryByIds collect_history(const BallState& balls, const NeighbourList& list, const BallPairHistory& history) {
  HistoryByIds saved;
  std::vector<std::size_t> active;
  for (std::size_t p = 0; p < list.first.size(); ++p) {
    if (history.shear_force[p] != 0.0 || history.rolling_moment[p] != 0.0) active.push_back(p);
  }
  std::vector<std::uint64_t> keys(active.size());
  for (std::size_t k = 0; k < active.size(); ++k) {
    keys[k] = pair_key(balls.id[list.first[active[k]]], balls.id[list.second[active[k]]]);
  }
  std::vector<std::size_t> order(active.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  for (std::size_t k : order) {
    saved.key.push_back(keys[k]);
    saved.shear_force.push_back(history.shear_force[active[k]]);
    saved.rolling_moment.push_back(history.rolling_moment[active[k]]);
  }
  return saved;
}

void restore_history(const BallState& balls, const NeighbourList& list, const HistoryByIds& saved,
                     BallPairHistory& history) {
  const std::size_t n = list.first.size();
  history.shear_force.assign(n, 0.0);
  history.rolling_moment.assign(n, 0.0);
  if (saved.key.empty()) return;
  std::vector<std::uint64_t> keys(n);
  for (std::size_t p = 0; p < n; ++p) keys[p] = pair_key(balls.id[list.first[p]], balls.id[list.second[p]]);
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  std::size_t s = 0;
  for (std::uint32_t p : order) {
    while (s < saved.key.size() && saved.key[s] < keys[p]) ++s;
    if (s == saved.key.size()) break;
    if (saved.key[s] == keys[p]) {
      history.shear_force[p] = saved.shear_force[s];
      history.rolling_moment[p] = saved.rolling_moment[s];
    }
  }
}

}  // namespace demfdm::dem
