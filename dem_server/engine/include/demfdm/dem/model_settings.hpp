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
  // Density scaling of quasi-static DEM practice (PFC: "density scaling"; Thornton 2000, Geotechnique 50: 43-53;
  // O'Sullivan 2011, Particulate Discrete Element Modelling, sec. 3.7): the grains' inertial mass and rotational
  // inertia are f times the true ones, so the critical step grows by sqrt(f), while gravity acts on the true mass
  // (the weight is unchanged) and the contact laws are unchanged. It preserves static and slowly loaded states
  // (inertial number with the scaled density below ~1e-3), NOT dynamics: a ball in free fall accelerates at g / f.
  // The ball arrays carry f from the moment a ball is added: set it before the first ball, not after.
  double density_scaling = 1.0;             // f >= 1 (1: off)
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
