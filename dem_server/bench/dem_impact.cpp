// dem_impact: one normal impact of two disks, or of a disk on a fixed wall, run with the DEM engine at a chosen
// time step, measured against the closed forms of VERIFICATION.md (2D analogues of Chung & Ooi 2011): contact
// duration and coefficient of restitution, without damping, with viscous normal damping (ratio beta) or with
// local non-viscous damping (alpha). The knob is the time step as a fraction of the exact contact duration, so
// scripts/bench_accuracy can put the engine's error against its run time. Prints one JSON object on stdout.
//
//   dem_impact --steps-per-contact 50 --pair wall --damping local --alpha 0.3
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "demfdm/core/exit_codes.hpp"
#include "demfdm/dem/contact_closed_forms.hpp"
#include "demfdm/dem/model.hpp"

namespace {

using demfdm::dem::BallMaterial;
using demfdm::dem::BallState;
using demfdm::dem::Model;
using demfdm::dem::ModelSettings;
using demfdm::dem::WallMaterial;

constexpr double kPi = std::numbers::pi;
constexpr double kRadius = 0.01;     // m
constexpr double kDensity = 1000.0;  // kg/m^3, unit thickness
constexpr double kStiffness = 1e6;   // N/m, of the contact (two equal balls in series give it)
constexpr double kApproachSpeed = 1.0;

struct ImpactCase {
  bool with_wall = false;
  double beta = 0.0;   // viscous normal damping ratio
  double alpha = 0.0;  // local damping
};

double exact_duration(const ImpactCase& c, double omega) {
  return demfdm::dem::impact_contact_duration(omega, c.beta, c.alpha);
}
double exact_restitution(const ImpactCase& c) { return demfdm::dem::impact_restitution(c.beta, c.alpha); }

Model make_model(const ImpactCase& c) {
  ModelSettings s;
  s.local_damping = c.alpha;
  s.stability_check_interval = 0;
  s.features.viscous = c.beta > 0.0;
  BallMaterial ball;
  ball.density = kDensity;
  if (c.with_wall) {
    WallMaterial wall;
    wall.kn = kStiffness;
    wall.ks = kStiffness;
    wall.friction = 0.0;
    wall.damping_ratio_normal = c.beta;
    Model m(s, {ball}, {wall});
    m.add_wall("floor", {-1.0, 1.0}, {0.0, 0.0}, {{0u, 1u}});
    return m;
  }
  ball.kn = 2.0 * kStiffness;
  ball.ks = 2.0 * kStiffness;
  ball.friction = 0.0;
  ball.damping_ratio_normal = c.beta;
  return Model(s, {ball}, {});
}

double overlap_now(const Model& m, bool with_wall) {
  const BallState& b = m.balls();
  if (with_wall) return b.radius[0] - b.y[0];
  return b.radius[0] + b.radius[1] - std::hypot(b.x[1] - b.x[0], b.y[1] - b.y[0]);
}

struct ImpactResult {
  double t_start = -1.0, t_end = -1.0;  // s: the overlap's zero crossings, interpolated between cycles
  double restitution = 0.0;             // -(relative normal velocity after) / (before)
  long long cycles = 0;
  double seconds = 0.0;                 // wall time of the model set-up and the impact
};

ImpactResult run_impact(const ImpactCase& c, double dt, long long max_cycles) {
  ImpactResult out;
  const auto start = std::chrono::steady_clock::now();
  Model m = make_model(c);
  // Start 0.3 steps apart so the first overlap falls inside a step, not on it.
  if (c.with_wall) {
    m.add_ball(0.0, kRadius + 0.3 * kApproachSpeed * dt, kRadius);
    m.balls().vy[0] = -kApproachSpeed;
  } else {
    m.add_ball(-kRadius - 0.3 * kApproachSpeed * dt, 0.0, kRadius);
    m.add_ball(kRadius + 0.3 * kApproachSpeed * dt, 0.0, kRadius);
    m.balls().vx[0] = 0.5 * kApproachSpeed;
    m.balls().vx[1] = -0.5 * kApproachSpeed;
  }
  double previous = overlap_now(m, c.with_wall);
  for (; out.cycles < max_cycles && out.t_end < 0.0; ++out.cycles) {
    m.cycle(dt);
    const double now = overlap_now(m, c.with_wall);
    const double t = m.time();
    if (previous <= 0.0 && now > 0.0 && out.t_start < 0.0) out.t_start = t - dt * now / (now - previous);
    if (previous > 0.0 && now <= 0.0 && out.t_start >= 0.0) out.t_end = t - dt * now / (now - previous);
    previous = now;
  }
  const BallState& b = m.balls();
  out.restitution = c.with_wall ? b.vy[0] / kApproachSpeed
                                : (b.vx[m.index_of(1)] - b.vx[m.index_of(0)]) / kApproachSpeed;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"One DEM normal impact at a chosen time step against its closed-form duration and restitution"};
  double steps_per_contact = 50.0;
  std::string pair = "wall";
  std::string damping = "none";
  double beta = 0.3, alpha = 0.3;
  int repeat = 5;
  app.add_option("--steps-per-contact", steps_per_contact, "time step = exact contact duration / this")
      ->check(CLI::Range(2.0, 1.0e7));
  app.add_option("--pair", pair, "disk on a fixed wall or two disks")->check(CLI::IsMember({"wall", "disks"}));
  app.add_option("--damping", damping, "none, viscous (ratio --beta) or local (--alpha)")
      ->check(CLI::IsMember({"none", "viscous", "local"}));
  app.add_option("--beta", beta, "viscous normal damping ratio")->check(CLI::Range(0.0, 0.95));
  app.add_option("--alpha", alpha, "local damping coefficient")->check(CLI::Range(0.0, 0.95));
  app.add_option("--repeat", repeat, "repetitions; the fastest is reported")->check(CLI::Range(1, 1000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return e.get_exit_code() == 0 ? demfdm::kExitSuccess : demfdm::kExitUsageError;
  }

  ImpactCase c;
  c.with_wall = pair == "wall";
  if (damping == "viscous") c.beta = beta;
  if (damping == "local") c.alpha = alpha;

  const double mass = kDensity * kPi * kRadius * kRadius;
  const double mstar = c.with_wall ? mass : 0.5 * mass;
  const double omega = std::sqrt(kStiffness / mstar);
  const double tc = exact_duration(c, omega);
  const double dt = tc / steps_per_contact;

  // The fastest of a few repetitions: one impact takes microseconds, so a single timing is mostly noise.
  const long long max_cycles = static_cast<long long>(10.0 * steps_per_contact) + 1000;  // ten contact durations
  ImpactResult best;
  for (int r = 0; r < repeat; ++r) {
    const ImpactResult now = run_impact(c, dt, max_cycles);
    if (now.t_end < 0.0) {
      std::fprintf(stderr, "error: the contact did not open again within %lld cycles\n", now.cycles);
      return demfdm::kExitRuntimeFailure;
    }
    if (r == 0 || now.seconds < best.seconds) best = now;
  }
  std::printf("%s\n", fmt::format(R"({{"pair": "{}", "damping": "{}", "steps_per_contact": {}, "omega_dt": {}, )"
                                  R"("cycles": {}, "wall_time_s": {}, "duration_error": {}, "restitution_error": {}}})",
                                  pair, damping, steps_per_contact, omega * dt, best.cycles, best.seconds,
                                  (best.t_end - best.t_start) / tc - 1.0,
                                  best.restitution / exact_restitution(c) - 1.0)
                          .c_str());
  return demfdm::kExitSuccess;
}
