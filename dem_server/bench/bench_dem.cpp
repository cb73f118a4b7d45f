// DEM cycle throughput on the shared settled packings, with the physics LAMMPS was timed with
// (shared bench README): kn = 1e6, normal damping -m_eff 3400 v_n, kt = 5e5, mu = 0.5, dt = 2.5e-5, skin 0.002,
// gravity, walls x = 0, x = W, y = 0. Items = particle-steps. The feature variants at 20k switch one optional
// part of the model on or off to show its cost.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <utility>
#include <vector>
#include <string>

#include "demfdm/dem/model.hpp"
#include "demfdm/dem/motion_frequency.hpp"
#include "demfdm/dem/random_stream.hpp"
#include "packing_file.hpp"

namespace demfdm::dem::bench {
namespace {

const Packing& packing(const std::string& name) {
  static std::map<std::string, Packing> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, read_packing(bench_data_dir() + "/" + name)).first;
  return it->second;
}

struct Variant {
  bool rotation = true, shear = true, rolling = false, viscous = true, energy = false, spatial_sort = true;
  bool shuffled = false;  // add the balls in a random order (the packing files are already spatially ordered)
  double local_damping = 0.0;
  bool stability_checks = true;  // the periodic checks (with gravity and no energy tracking: the motion frequency)
};

Model make_model(const Packing& p, int tiles, const Variant& v) {
  ModelSettings s;
  s.gravity_y = -9.81;
  s.local_damping = v.local_damping;
  s.skin = 0.002;
  s.timestep = 2.5e-5;
  s.spatial_sort = v.spatial_sort;
  s.features.rotation = v.rotation;
  s.features.shear = v.shear;
  s.features.rolling = v.rolling;
  s.features.viscous = v.viscous;
  s.features.energy = v.energy;
  if (!v.stability_checks) s.stability_check_interval = 0;
  BallMaterial ball;
  ball.density = 100.0;  // kg/m^2 with unit thickness: m = 100 pi r^2
  ball.kn = 2e6;         // in series: 1e6 per contact
  ball.ks = 1e6;         // in series: 5e5
  ball.friction = 0.5;
  ball.damping_rate_normal = 3400.0;
  ball.rolling_friction = 0.1;
  WallMaterial wall;
  wall.kn = 1e6;
  wall.ks = 5e5;
  wall.friction = 0.5;
  wall.damping_rate_normal = 3400.0;
  Model m(s, {ball}, {wall});
  const double width = p.width * tiles;
  const double top = 2.0 * p.height;
  m.add_wall("box", {0.0, 0.0, width, width}, {top, 0.0, 0.0, top}, {{0u, 1u}, {1u, 2u}, {2u, 3u}});
  std::vector<std::size_t> order(p.radius.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  if (v.shuffled) {
    RandomStream random(5);
    for (std::size_t i = order.size() - 1; i > 0; --i) {
      std::swap(order[i], order[static_cast<std::size_t>(random.uniform() * static_cast<double>(i + 1))]);
    }
  }
  for (int t = 0; t < tiles; ++t) {
    for (std::size_t i : order) {
      const std::uint32_t id = m.add_ball(p.x[i] + t * p.width, p.y[i], p.radius[i]);
      BallState& b = m.balls();
      b.vx[id] = p.vx[i];
      b.vy[id] = p.vy[i];
      b.omega[id] = p.omega[i];
    }
  }
  return m;
}

void run_bench(benchmark::State& state, const std::string& file, int tiles, const Variant& v, int warmup) {
  Model m = make_model(packing(file), tiles, v);
  m.run(static_cast<std::uint64_t>(warmup));
  const std::uint64_t builds = m.neighbours().build_count;
  for (auto _ : state) m.cycle();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(m.balls().size()));
  state.counters["balls"] = static_cast<double>(m.balls().size());
  state.counters["contacts_per_ball"] =
      static_cast<double>(m.last_cycle().ball_contacts) / static_cast<double>(m.balls().size());
  state.counters["pairs_per_ball"] =
      static_cast<double>(m.neighbours().first.size()) / static_cast<double>(m.balls().size());
  state.counters["rebuilds"] = static_cast<double>(m.neighbours().build_count - builds);
}

void BM_Pack5k(benchmark::State& s) { run_bench(s, "pack5k.txt.gz", 1, {}, 2000); }
void BM_Pack20k(benchmark::State& s) { run_bench(s, "pack20k.txt.gz", 1, {}, 2000); }
void BM_Pack100k(benchmark::State& s) { run_bench(s, "pack20k.txt.gz", 5, {}, 2000); }
void BM_Pack20k_Reference(benchmark::State& s) { run_bench(s, "pack20k.txt.gz", 1, {}, 500); }
void BM_Pack20k_NoRotation(benchmark::State& s) { run_bench(s, "pack20k.txt.gz", 1, {.rotation = false}, 500); }
void BM_Pack20k_NoShearHistory(benchmark::State& s) { run_bench(s, "pack20k.txt.gz", 1, {.shear = false}, 500); }
void BM_Pack20k_Rolling(benchmark::State& s) { run_bench(s, "pack20k.txt.gz", 1, {.rolling = true}, 500); }
void BM_Pack20k_NoViscous(benchmark::State& s) { run_bench(s, "pack20k.txt.gz", 1, {.viscous = false}, 500); }
void BM_Pack20k_Energy(benchmark::State& s) { run_bench(s, "pack20k.txt.gz", 1, {.energy = true}, 500); }
void BM_Pack20k_LocalDamping(benchmark::State& s) { run_bench(s, "pack20k.txt.gz", 1, {.local_damping = 0.7}, 500); }
void BM_Pack20k_Shuffled(benchmark::State& s) { run_bench(s, "pack20k.txt.gz", 1, {.shuffled = true}, 500); }
void BM_Pack20k_ShuffledNoSpatialSort(benchmark::State& s) {
  run_bench(s, "pack20k.txt.gz", 1, {.spatial_sort = false, .shuffled = true}, 500);
}
void BM_Pack20k_NoStabilityChecks(benchmark::State& s) {
  run_bench(s, "pack20k.txt.gz", 1, {.stability_checks = false}, 500);
}

// The motion-frequency detector's sampling pass alone over the 20k packing; a check interval of N cycles runs it
// 11 times (and one evaluation pass) per N cycles: share = 11 x this / (N x BM_Pack20k_Reference).
void BM_MotionFrequencySample20k(benchmark::State& s) {
  Model m = make_model(packing("pack20k.txt.gz"), 1, {});
  m.run(500);
  MotionFrequencyWindow w;
  for (auto _ : s) {
    if (w.samples > 10) w.clear();
    sample_motion_frequency(m.balls(), true, w);
    benchmark::DoNotOptimize(w.change.data());
  }
  s.SetItemsProcessed(static_cast<std::int64_t>(s.iterations()) * static_cast<std::int64_t>(m.balls().size()));
}

// What a cycle costs that does not scale with the balls: a few of the 20k packing's lowest balls in the same box
// and model. The feature variants are dispatched once per cycle to a compile-time instantiation, so a feature
// that is off runs the same loops as a build without it; this per-cycle constant (dispatch, list check, wall
// update) bounds what the switch itself can cost (scripts/bench_features).
void BM_FixedCostPerCycle(benchmark::State& s) {
  const Packing& full = packing("pack20k.txt.gz");
  std::vector<std::size_t> order(full.radius.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::partial_sort(order.begin(), order.begin() + 8, order.end(),
                    [&](std::size_t a, std::size_t b) { return full.y[a] < full.y[b]; });
  Packing few;
  few.width = full.width;
  few.height = full.height;
  for (std::size_t k = 0; k < 8; ++k) {
    const std::size_t i = order[k];
    few.radius.push_back(full.radius[i]);
    few.x.push_back(full.x[i]);
    few.y.push_back(full.y[i]);
    few.vx.push_back(0.0);
    few.vy.push_back(0.0);
    few.omega.push_back(0.0);
    few.mass.push_back(full.mass[i]);
  }
  Model m = make_model(few, 1, {});
  m.run(500);
  for (auto _ : s) m.cycle();
  s.counters["balls"] = static_cast<double>(m.balls().size());
}

BENCHMARK(BM_Pack5k)->Iterations(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pack20k)->Iterations(10000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pack100k)->Iterations(2000)->Unit(benchmark::kMillisecond);
// The variants run like the reference (500 warm-up steps, 3000 timed): compare them with it.
BENCHMARK(BM_Pack20k_Reference)->Iterations(3000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pack20k_NoRotation)->Iterations(3000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pack20k_NoShearHistory)->Iterations(3000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pack20k_Rolling)->Iterations(3000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pack20k_NoViscous)->Iterations(3000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pack20k_Energy)->Iterations(3000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pack20k_LocalDamping)->Iterations(3000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pack20k_Shuffled)->Iterations(3000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pack20k_ShuffledNoSpatialSort)->Iterations(3000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Pack20k_NoStabilityChecks)->Iterations(3000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MotionFrequencySample20k)->Iterations(20000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FixedCostPerCycle)->Iterations(200000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace demfdm::dem::bench

BENCHMARK_MAIN();
