#pragma once
#include <cstdint>
#include <vector>

#include "demfdm/protocol/messages.hpp"

namespace demfdm::fdm_coupled {

// One DEM reply as loads on the clay's interface nodes (per metre out of plane), kept until the cycle it acts in.
struct NodalLoads {
  bool valid = false;
  std::uint64_t cycle = 0;  // the cycle (from the start of the run) the reply answered
  std::vector<double> fx, fy;  // per load node (InterfaceMap::load_nodes)
  std::vector<std::int32_t> stiffness_nodes;
  std::vector<double> stiffness_values;
  protocol::CycleForces reply;  // concurrent mode: the reply itself, split again when it acts
};

}  // namespace demfdm::fdm_coupled
