#pragma once
#include <cstdint>

#include "demfdm/common/scenario_table.hpp"
#include "demfdm/dem/contact_parameters.hpp"
#include "demfdm/dem/gradation.hpp"
#include "demfdm/dem/model_settings.hpp"
#include "demfdm/dem_config/scene_kind.hpp"

namespace demfdm::dem_config {

// The parts of a [dem] scenario table every DEM scene shares, standalone and coupled: model settings, one ball
// and one wall material, the gradation, the seed and output intervals.
//
//   [dem]                 seed, gravity = [gx, gy], thickness (standalone only: a coupled run's is
//                         cell.thickness, which the interface carries), local_damping, timestep (0: automatic),
//                         safety_factor, force_timestep, density_scaling (1-1e4: inertial mass x f,
//                         weight unchanged; quasi-static scenes only), max_overlap_ratio, rotation, rolling_resistance,
//                         viscous_damping, energy_tracking, skin (0: automatic)
//   [dem.ball]            density, kn, ks, friction, damping_ratio_normal, damping_ratio_shear,
//                         damping_rate_normal, rolling_friction
//   [dem.wall]            kn, ks, friction, damping_ratio_normal, damping_ratio_shear, damping_rate_normal,
//                         rolling_friction
//   [dem.gradation]       radius_min, radius_max (uniform), or sieve_size = [d...] (m) with
//                         sieve_passing = [% by mass...] from 0 to 100
//   [dem.output]          history_interval; standalone only: snapshot_interval, checkpoint_interval (cycles; a
//                         coupled run's snapshots and checkpoints are the [coupling] table's)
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

// Reads the table (scenario.table("dem")) for a scene of the given kind; throws ScenarioError naming file, key,
// value and what is allowed, also for a key of the other kind's.
DemSceneCommon read_dem_common(const ScenarioTable& dem, SceneKind kind);

}  // namespace demfdm::dem_config
