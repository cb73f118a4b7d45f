#pragma once
#include <cstdint>
#include <vector>

#include "demfdm/dem/ball_state.hpp"
#include "demfdm/dem/neighbour_list.hpp"

namespace demfdm::dem {

// Ball–ball contact history, one entry per neighbour-list pair (flat arrays, same index as the pair).
// In 2D the shear force is stored as its component along the contact tangent t = (-n_y, n_x); re-reading it in
// the current frame is exactly PFC2D's rotation of the stored shear force vector with the contact plane.
struct BallPairHistory {
  std::vector<double> shear_force;     // on the second ball, along t (N)
  std::vector<double> rolling_moment;  // on the second ball (N m)
};

// Ball–wall contacts of the last cycle, ordered by ball index. `feature` says what the ball touches:
// 2 s for the interior of segment s, 2 v + 1 for wall node v.
struct WallContactList {
  std::vector<std::uint32_t> ball, feature;
  std::vector<double> shear_force, rolling_moment;
  std::vector<double> normal_force, overlap, point_x, point_y, normal_x, normal_y;  // for output (normal: wall -> ball)

  // Applies `f` to every column in declaration order (const or not): resizing, compaction and the checkpoint
  // go through here, so a new column is listed here once more and nowhere else.
  template <typename List, typename F>
  static void for_each_column(List& list, F&& f) {
    f(list.ball);
    f(list.feature);
    f(list.shear_force);
    f(list.rolling_moment);
    f(list.normal_force);
    f(list.overlap);
    f(list.point_x);
    f(list.point_y);
    f(list.normal_x);
    f(list.normal_y);
  }

  void resize(std::size_t n) {
    for_each_column(*this, [n](auto& column) { column.resize(n); });
  }
  // Keeps the entries whose keep[c] is non-zero, in their order.
  void keep_entries(const std::vector<char>& keep);
  std::size_t size() const { return ball.size(); }
};

// Snapshot of the non-zero ball–ball histories keyed by permanent ids, taken before a rebuild.
struct HistoryByIds {
  std::vector<std::uint64_t> key;  // (min id << 32) | max id, sorted
  std::vector<double> shear_force, rolling_moment;
};

HistoryByIds collect_history(const BallState& balls, const NeighbourList& list, const BallPairHistory& history);

// After a rebuild: gives each new pair the history it had under the old list (zero for new pairs).
// Sort-merge on the id keys: O(P log P), deterministic.
void restore_history(const BallState& balls, const NeighbourList& list, const HistoryByIds& saved,
                     BallPairHistory& history);

}  // namespace demfdm::dem
