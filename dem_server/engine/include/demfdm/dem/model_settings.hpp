#pragma once
#include <cstdint>

#include "demfdm/dem/contact_features.hpp"

namespace demfdm::dem {

struct ModelSettings {
  double gravity_x = 0.0, gravity_y = 0.0;  // (m/s^2)
  double thickness = 1.0;                   // out-of-plane thickness of the disks and walls (m)
  double local_damping = 0.7;               // PFC local damping coefficient alpha (0: off)
  double skin = 0.0;                        // neighbour-list skin (m); 0: 0.2 x mean radius at the first build
  double timestep = 0.0;                    // fixed step (s); 0: automatic, safety_factor x critical
  double safety_factor = 0.8;
  bool force_timestep = false;              // accept a fixed step above the critical one
  bool spatial_sort = true;                 // reorder balls by cell at each rebuild (memory locality)
  ContactFeatures features;
  double max_overlap_ratio = 0.1;           // overlap / smaller radius above which the run is unstable
  std::uint32_t stability_check_interval = 100;  // cycles between the energy-growth and motion-frequency checks
                                                 // (0: neither; the frequency needs at least 11)
  double energy_growth_tolerance = 0.05;    // growth of kinetic + strain energy beyond the external work between
                                            // two checks, relative to the energy at the first
};

}  // namespace demfdm::dem
