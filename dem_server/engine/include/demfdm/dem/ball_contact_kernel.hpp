#pragma once
#include <cstdint>

#include "demfdm/dem/ball_state.hpp"
#include "demfdm/dem/contact_features.hpp"
#include "demfdm/dem/contact_history.hpp"
#include "demfdm/dem/contact_parameters.hpp"
#include "demfdm/dem/neighbour_list.hpp"

namespace demfdm::dem {

struct ContactPassResult {
  double friction_dissipation = 0.0;  // this cycle (J), energy tracking only
  double viscous_dissipation = 0.0;
  double wall_work = 0.0;             // wall kernel only
  double worst_overlap_ratio = 0.0;   // overlap / smaller radius, largest over contacts
  std::uint32_t worst_first = 0, worst_second = 0;  // ball indices (wall kernel: second = feature)
  std::uint32_t contact_count = 0;
  double normal_force_sum = 0.0;      // sum of |contact force| (for the unbalanced-force ratio)
};

// Linear contact law over all neighbour pairs (PFC2D linear model):
//   Fn = kn * overlap  (+ c_n * approach speed when viscous),
//   Fs <- Fs - ks * (relative tangential velocity) * dt, |Fs| <= mu * kn * overlap,
//   rolling (rrlinear): Mr <- Mr - kr * (relative spin) * dt, kr = ks Rbar^2, |Mr| <= mu_r Rbar kn overlap,
// relative velocities from v(t - dt/2). Adds forces and moments to balls.fx/fy/moment; updates history.
void ball_contact_forces(BallState& balls, const NeighbourList& list, BallPairHistory& history,
                         const PairParameterTable& table, double dt, const ContactFeatures& features,
                         ContactPassResult& result);

}  // namespace demfdm::dem
