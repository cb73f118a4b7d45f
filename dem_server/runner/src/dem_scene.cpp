#include "demfdm/dem_server/dem_scene.hpp"

#include <fmt/format.h>

namespace demfdm::dem_server {

namespace {
const RealRange kPositive = RealRange::positive();
const RealRange kNonNegative = RealRange::non_negative();
}  // namespace

DemSceneCommon read_dem_common(const ScenarioTable& dem) {
  DemSceneCommon out;
  dem::ModelSettings& s = out.settings;
  out.seed = static_cast<std::uint64_t>(dem.integer("seed", 1, IntegerRange::non_negative()));
  const std::vector<double> gravity =
      dem.real_array("gravity", {0.0, -9.81}, ArraySize::exactly(2), RealRange::closed(-1000.0, 1000.0));
  s.gravity_x = gravity[0];
  s.gravity_y = gravity[1];
  s.thickness = dem.real("thickness", 1.0, kPositive);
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
  out.ball.kn = ball.real("kn", kPositive);
  out.ball.ks = ball.real("ks", kNonNegative);
  out.ball.friction = ball.real("friction", 0.5, kNonNegative);
  out.ball.damping_ratio_normal = ball.real("damping_ratio_normal", 0.0, RealRange::closed_open(0.0, 1.0));
  out.ball.damping_ratio_shear = ball.real("damping_ratio_shear", 0.0, RealRange::closed_open(0.0, 1.0));
  out.ball.damping_rate_normal = ball.real("damping_rate_normal", 0.0, kNonNegative);
  out.ball.rolling_friction = ball.real("rolling_friction", 0.0, kNonNegative);

  const ScenarioTable wall = dem.table("wall");
  out.wall.kn = wall.real("kn", kPositive);
  out.wall.ks = wall.real("ks", kNonNegative);
  out.wall.friction = wall.real("friction", 0.0, kNonNegative);
  out.wall.damping_ratio_normal = wall.real("damping_ratio_normal", 0.0, RealRange::closed_open(0.0, 1.0));
  out.wall.damping_ratio_shear = wall.real("damping_ratio_shear", 0.0, RealRange::closed_open(0.0, 1.0));
  out.wall.damping_rate_normal = wall.real("damping_rate_normal", 0.0, kNonNegative);
  out.wall.rolling_friction = wall.real("rolling_friction", 0.0, kNonNegative);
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
    out.snapshot_interval =
        static_cast<std::uint64_t>(output->integer("snapshot_interval", 5000, IntegerRange::at_least(1)));
    out.history_interval =
        static_cast<std::uint64_t>(output->integer("history_interval", 100, IntegerRange::at_least(1)));
    out.checkpoint_interval =
        static_cast<std::uint64_t>(output->integer("checkpoint_interval", 0, IntegerRange::non_negative()));
  }
  return out;
}

}  // namespace demfdm::dem_server
