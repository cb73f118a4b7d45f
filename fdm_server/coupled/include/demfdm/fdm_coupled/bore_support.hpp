#pragma once
#include <cstdint>
#include <istream>
#include <ostream>
#include <vector>

#include "demfdm/fdm/model.hpp"

namespace demfdm::fdm_coupled {

// The bore held open while the column is placed in it, then released onto the column (issue 11 item 4).
// FLAC's way of excavating a boundary in a stressed ground: the gridpoints of the new face are fixed for a
// cycle, their reactions recorded, and the face freed with the reactions applied as forces, which are then
// reduced gradually ("relaxation" of the excavation forces: Itasca, FLAC manual, Problem Solving, excavation
// modelling). Here the reactions give way to the DEM column's wall loads over release_cycles coupled cycles:
//     f(c) = (1 - w) R + w f_dem,   w = min(1, (c - 1) / release_cycles)   (c = 1: the face held, w = 0)
// so the clay's K0 stress is handed to the column as the column stiffens under it, not at once, and the start
// does not ring. With release_cycles = 0 there is no support: the column meets the clay's stress in cycle 1.
class BoreSupport {
 public:
  BoreSupport() = default;
  // The face's grid nodes (the interface load nodes) and the release's length in cycles (>= 0).
  BoreSupport(std::vector<std::int32_t> nodes, std::int64_t release_cycles);

  bool active() const { return release_cycles_ > 0 && !nodes_.empty(); }
  // Cycle 1 (active only): fixes both components of the face nodes for that cycle (their fixity is kept).
  void hold(fdm::FdmModel& model);
  // After cycle 1's step: the reactions the fixity carried, and the face's own fixity back.
  void take_reactions(fdm::FdmModel& model);
  // True while the face is held (cycle 1) or the release is still under way.
  bool holding(std::uint64_t cycle) const { return active() && cycle == 1; }
  bool releasing(std::uint64_t cycle) const {
    return active() && cycle > 1 && static_cast<std::int64_t>(cycle) <= 1 + release_cycles_;
  }
  std::int64_t release_cycles() const { return release_cycles_; }
  // The nodal loads of cycle c during the release: (1 - w) R + w f_dem into out (N/m per node).
  void blend(std::uint64_t cycle, const std::vector<double>& fx, const std::vector<double>& fy,
             std::vector<double>& out_fx, std::vector<double>& out_fy) const;
  const std::vector<double>& reaction_x() const { return reaction_x_; }
  const std::vector<double>& reaction_y() const { return reaction_y_; }

  // Checkpoint state: the reactions (a run resumed in its release continues it).
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  std::vector<std::int32_t> nodes_;
  std::int64_t release_cycles_ = 0;
  std::vector<std::uint8_t> own_fixity_;
  std::vector<double> reaction_x_, reaction_y_;  // N/m: the force the support applies to each node
};

}  // namespace demfdm::fdm_coupled
