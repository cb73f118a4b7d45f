#include "demfdm/dem_config/dem_scene_common.hpp"

#include <fmt/format.h>

#include "demfdm/dem_config/refused_key.hpp"

namespace demfdm::dem_config {

namespace {
const RealRange kPositive = RealRange::positive();
const RealRange kNonNegative = RealRange::non_negative();

// The contact keys [dem.ball] and [dem.wall] share (contact_parameters.hpp), into a BallMaterial or WallMaterial.
template <typename Material>
void read_contact_keys(const ScenarioTable& t, double default_friction, Material& m) {
  m.kn = t.real("kn", kPositive);
  m.ks = t.real("ks", kNonNegative);
  m.friction = t.real("friction", default_friction, kNonNegative);
  m.damping_ratio_normal = t.real("damping_ratio_normal", 0.0, RealRange::closed_open(0.0, 1.0));
  m.damping_ratio_shear = t.real("damping_ratio_shear", 0.0, RealRange::closed_open(0.0, 1.0));
  m.damping_rate_normal = t.real("damping_rate_normal", 0.0, kNonNegative);
  m.rolling_friction = t.real("rolling_friction", 0.0, kNonNegative);
}

}  // namespace

DemSceneCommon read_dem_common(const ScenarioTable& dem, SceneKind kind) {
  DemSceneCommon out;
  dem::ModelSettings& s = out.settings;
  out.seed = static_cast<std::uint64_t>(dem.integer("seed", 1, IntegerRange::non_negative()));
  const std::vector<double> gravity =
      dem.real_array("gravity", {0.0, -9.81}, ArraySize::exactly(2), RealRange::closed(-1000.0, 1000.0));
  s.gravity_x = gravity[0];
  s.gravity_y = gravity[1];
  if (kind == SceneKind::kStandalone) {
    s.thickness = dem.real("thickness", 1.0, kPositive);
  } else {
    refuse_key(dem, "thickness", "applies to standalone scenes only: a coupled cell's thickness is 'cell.thickness' "
                                 "(the interface carries it)");
  }
  s.local_damping = dem.real("local_damping", 0.7, RealRange::closed_open(0.0, 1.0));
  s.timestep = dem.real("timestep", 0.0, kNonNegative);
  s.force_timestep = dem.boolean("force_timestep", false);
  // Above 1 the automatic step exceeds the critical one: only with force_timestep (stability studies,
  // scripts/stability_map), where the instability detectors are expected to stop the run (exit 1).
  s.safety_factor = dem.real("safety_factor", 0.8, RealRange::open_closed(0.0, 10.0));
  if (s.safety_factor > 1.0 && !s.force_timestep) {
    throw dem.error("safety_factor", fmt::format("= {} steps beyond the critical time step; allowed 0 < value <= 1, "
                                                 "or up to 10 with 'dem.force_timestep' = true", s.safety_factor));
  }
  // Density scaling (model_settings.hpp): inertia the quasi-static scene does not need. 1e4 bounds the step's
  // growth to 100 x, beyond which no slowly loaded assembly stays quasi-static at a useful rate.
  s.density_scaling = dem.real("density_scaling", 1.0, RealRange::closed(1.0, 1.0e4));
  s.max_overlap_ratio = dem.real("max_overlap_ratio", 0.1, RealRange::open_closed(0.0, 1.0));
  s.skin = dem.real("skin", 0.0, kNonNegative);
  s.features.rotation = dem.boolean("rotation", true);
  s.features.rolling = dem.boolean("rolling_resistance", false);
  s.features.viscous = dem.boolean("viscous_damping", false);
  s.features.energy = dem.boolean("energy_tracking", false);
  if (s.features.rolling && !s.features.rotation) {
    throw dem.error("rolling_resistance", "= true needs 'dem.rotation' = true (rolling resistance acts on spins)");
  }

  const ScenarioTable ball = dem.table("ball");
  out.ball.density = ball.real("density", kPositive);
  read_contact_keys(ball, 0.5, out.ball);
  read_contact_keys(dem.table("wall"), 0.0, out.wall);
  const bool viscous_set = out.ball.damping_ratio_normal > 0.0 || out.ball.damping_ratio_shear > 0.0 ||
                           out.ball.damping_rate_normal > 0.0 || out.wall.damping_ratio_normal > 0.0 ||
                           out.wall.damping_ratio_shear > 0.0 || out.wall.damping_rate_normal > 0.0;
  if (viscous_set && !s.features.viscous) {
    throw dem.error("viscous_damping", "= false, but damping ratios or rates are set in [dem.ball] or [dem.wall]; "
                                       "set it to true or remove them");
  }

  const ScenarioTable g = dem.table("gradation");
  if (g.contains("sieve_size")) {
    const std::vector<double> size = g.real_array("sieve_size", ArraySize::between(2, 64), kPositive);
    const std::vector<double> passing =
        g.real_array("sieve_passing", ArraySize::between(2, 64), RealRange::closed(0.0, 100.0));
    if (passing.size() != size.size()) {
      throw g.error("sieve_passing", fmt::format("has {} values, 'sieve_size' has {}: they must pair up",
                                                 passing.size(), size.size()));
    }
    for (std::size_t k = 0; k < size.size(); ++k) out.gradation.sieve.emplace_back(size[k], passing[k]);
  } else {
    // Grains, not boulders: each radius checked on its own key before the pair is (radius_min = 1e308 is
    // radius_min's error).
    out.gradation.min_radius = g.real("radius_min", RealRange::open_closed(0.0, 1.0));
    out.gradation.max_radius = g.real("radius_max", RealRange::open_closed(0.0, 1.0));
  }
  try {
    dem::validate(out.gradation);
  } catch (const std::invalid_argument& e) {
    throw g.error(g.contains("sieve_size") ? "sieve_size" : "radius_max", e.what());
  }

  if (const auto output = dem.optional_table("output")) {
    out.history_interval =
        static_cast<std::uint64_t>(output->integer("history_interval", 100, IntegerRange::at_least(1)));
    if (kind == SceneKind::kStandalone) {
      out.snapshot_interval =
          static_cast<std::uint64_t>(output->integer("snapshot_interval", 5000, IntegerRange::at_least(1)));
      out.checkpoint_interval =
          static_cast<std::uint64_t>(output->integer("checkpoint_interval", 0, IntegerRange::non_negative()));
    } else {
      refuse_key(*output, "snapshot_interval", "applies to standalone scenes only: a coupled run saves snapshots at "
                                               "'coupling.snapshot_settlements'");
      refuse_key(*output, "checkpoint_interval", "applies to standalone scenes only: a coupled run's checkpoints "
                                                 "are 'coupling.checkpoint_interval'");
    }
  }
  return out;
}

}  // namespace demfdm::dem_config
