#pragma once
#include <cstdint>

#include "demfdm/common/scenario_table.hpp"
#include "demfdm/dem/contact_parameters.hpp"
#include "demfdm/dem/gradation.hpp"
#include "demfdm/dem/model_settings.hpp"

namespace demfdm::dem_server {

// The parts of a [dem] scenario table every DEM scene shares: model settings, one ball and one wall material,
// the gradation, the seed and output intervals. Also what the coupled server mode reads for its column.
//
//   [dem]                 seed, gravity = [gx, gy], thickness, local_damping, timestep (0: automatic),
//                         safety_factor, force_timestep, max_overlap_ratio, rotation, rolling_resistance,
//                         viscous_damping, energy_tracking, skin (0: automatic)
//   [dem.ball]            density, kn, ks, friction, damping_ratio_normal, damping_ratio_shear,
//                         damping_rate_normal, rolling_friction
//   [dem.wall]            kn, ks, friction, damping_ratio_normal, damping_ratio_shear, damping_rate_normal,
//                         rolling_friction
//   [dem.gradation]       radius_min, radius_max (uniform), or sieve_size = [d...] (m) with
//                         sieve_passing = [% by mass...] from 0 to 100
//   [dem.output]          snapshot_interval, history_interval, checkpoint_interval (cycles)
struct DemSceneCommon {
  dem::ModelSettings settings;
  dem::BallMaterial ball;
  dem::WallMaterial wall;
  dem::Gradation gradation;
  std::uint64_t seed = 1;
  std::uint64_t snapshot_interval = 5000;
  std::uint64_t history_interval = 100;
  std::uint64_t checkpoint_interval = 0;  // cycles of the loading phase between restart files (0: only at the end)
};

// Reads the table (normally scenario.table("dem")); throws ScenarioError naming file, key, value and what is
// allowed.
DemSceneCommon read_dem_common(const ScenarioTable& dem);

}  // namespace demfdm::dem_server
