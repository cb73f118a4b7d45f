#pragma once
#include <vector>

#include "demfdm/dem/ball_state.hpp"
#include "demfdm/dem/contact_parameters.hpp"
#include "demfdm/dem/neighbour_list.hpp"
#include "demfdm/dem/wall_state.hpp"

namespace demfdm::dem {

// PFC2D-style critical time step (PFC2D manual, "time step determination"): each ball is a mass on springs,
//   dt_crit = min over balls of min( sqrt(m / K_t), sqrt(I / K_r) ),
//   K_t = sum (kn + ks), K_r = sum ks r^2,
// summed over every potential contact in the neighbour list (pairs within the skin and ball–segment candidates),
// which is more conservative than counting only touching pairs and does not jump as contacts open and close.
// A ball with no candidate is assigned one contact with its own material. The caller multiplies by a safety
// factor.
double critical_timestep(const BallState& balls, const NeighbourList& list, const PairParameterTable& table,
                         const WallSystem& walls, const std::vector<PairParameters>& wall_parameters,
                         bool rotation);

}  // namespace demfdm::dem
