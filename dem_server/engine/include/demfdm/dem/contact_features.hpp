#pragma once

namespace demfdm::dem {

// Optional parts of the contact law and bookkeeping. The ball–ball kernel is instantiated for each combination
// (compile-time dispatch), so a feature a scene leaves off costs nothing in the inner loop.
struct ContactFeatures {
  bool rotation = true;  // spin enters the relative velocity and moments are applied
  bool shear = true;     // tangential spring with history and Coulomb slip
  bool rolling = false;  // rolling resistance (PFC rrlinear)
  bool viscous = false;  // viscous normal/shear dashpots
  bool energy = false;   // accumulate dissipation and work terms
};

}  // namespace demfdm::dem
