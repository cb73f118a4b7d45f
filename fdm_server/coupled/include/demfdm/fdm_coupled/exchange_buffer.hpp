#pragma once
#include <cstdint>
#include <istream>
#include <ostream>

#include "demfdm/fdm_coupled/nodal_loads.hpp"

namespace demfdm::fdm_coupled {

// The DEM's replies between their arrival and the cycle they act in. Serial, the reply to cycle n acts in
// cycle n + 1; concurrent (SPEC.md, concurrent_exchange), the FDM computes cycle n + 1 while the DEM computes
// cycle n, so the reply to n acts in n + 2 and is split again on the geometry at the start of that cycle. The
// last two replies are kept at index cycle % 2, so a checkpoint or snapshot, which waits for the outstanding
// reply, changes nothing.
class ExchangeBuffer {
 public:
  // 1 serial, 2 concurrent: cycles between a reply's cycle and the cycle it acts in.
  void set_lag(std::uint64_t lag) { lag_ = lag; }
  std::uint64_t lag() const { return lag_; }
  bool concurrent() const { return lag_ == 2; }

  // Where the reply to `cycle` is kept.
  NodalLoads& slot(std::uint64_t cycle) { return loads_[cycle % 2]; }
  // The reply that acts in `cycle`, or nullptr when none has (the first cycles, or a reply not yet come).
  NodalLoads* due(std::uint64_t cycle);

  // Checkpoint state. The nodal loads of the reply to `cycle`; `load_count` is the interface's load node count
  // and `limit` bounds every array read.
  void save_loads(std::ostream& out, std::uint64_t cycle) const;
  void load_loads(std::istream& in, std::uint64_t cycle, std::size_t load_count, std::uint64_t limit);
  // Concurrent mode: the replies to `cycle` - 1 and `cycle` themselves (both still to act). `segment_count` and
  // `node_count` are the interface's.
  void save_replies(std::ostream& out, std::uint64_t cycle) const;
  void load_replies(std::istream& in, std::uint64_t cycle, std::size_t segment_count, std::size_t node_count);

 private:
  NodalLoads loads_[2];
  std::uint64_t lag_ = 1;
};

}  // namespace demfdm::fdm_coupled
