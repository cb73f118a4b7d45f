// Throughput of the FDM cycle in zone-steps per second (items = zones x cycles), and the cost of each
// optional feature on versus off on the same grid.
#include <benchmark/benchmark.h>

#include <cmath>

#include "demfdm/fdm/boundary_conditions.hpp"
#include "demfdm/fdm/grid_generation.hpp"
#include "demfdm/fdm/initial_stress.hpp"
#include "demfdm/fdm/measurement.hpp"
#include "demfdm/fdm/solver.hpp"

namespace {

using namespace demfdm::fdm;

enum class Material { elastic, mohr_coulomb_strong, mohr_coulomb_yielding, cam_clay_undrained };

struct Options {
  Material material = Material::elastic;
  bool gravity = false;
  bool pore_fluid = false;
  bool large_strain = false;
  bool histories = false;
};

// A square block of side 10 m with n x n zones, fixed base, smooth sides, the top centre third pushed down
// (a footing), so that the yielding variant has a growing plastic zone under the footing.
FdmModel make_block(std::int32_t n, const Options& o) {
  FdmModel m = make_model(make_rectangular_grid(graded_lines(0.0, 10.0, n, 1.0), graded_lines(0.0, 10.0, n, 1.0)));
  const auto zones = all_zones(m);
  switch (o.material) {
    case Material::elastic:
      assign_elastic(m, zones, {1.0e7, 3.0e6}, 1800.0);
      break;
    case Material::mohr_coulomb_strong:
      assign_mohr_coulomb(m, zones, {1.0e7, 3.0e6, 1.0e9, 0.5, 0.0, 1.0e9}, 1800.0);
      break;
    case Material::mohr_coulomb_yielding:
      assign_mohr_coulomb(m, zones, {1.0e7, 3.0e6, 2.0e3, 0.0, 0.0, 0.0}, 1800.0);
      break;
    case Material::cam_clay_undrained:
      // Normally consolidated at 100 kPa: every sub-triangle yields from the first cycle on.
      assign_cam_clay(m, zones, {0.2, 0.04, 0.9, 0.3, 1.0}, 1700.0);
      set_pore_fluid(m, zones, 4.0e9);
      set_zone_stress(m, zones, -1.0e5, -1.0e5, -1.0e5, 0.0);
      set_cam_clay_state(m, zones, 1.0, 0.0, 1.2);
      break;
  }
  if (o.pore_fluid) set_pore_fluid(m, zones, 1.0e8);
  if (o.gravity) {
    m.settings.gravity_y = -9.81;
    set_gravity_stress(m, zones, 10.0, 0.0, 0.6);
  }
  if (o.large_strain) m.settings.strain_mode = StrainMode::large;
  fix_nodes(m, nodes_at_y(m.grid, 0.0), fixity::both);
  fix_nodes(m, nodes_at_x(m.grid, 0.0), fixity::x);
  fix_nodes(m, nodes_at_x(m.grid, 10.0), fixity::x);
  const auto footing = nodes_where(m.grid, [](double x, double y) { return y > 10.0 - 1e-9 && x > 3.3 && x < 6.7; });
  prescribe_velocity(m, footing, fixity::y, 0.0, -1.0e-5);
  return m;
}

void run(benchmark::State& state, const Options& o) {
  const auto n = static_cast<std::int32_t>(state.range(0));
  FdmModel m = make_block(n, o);
  HistoryRecorder history(10);
  if (o.histories) {
    history.add("ratio", [](const FdmModel& model) { return model.nodes.uy[model.nodes.uy.size() / 2]; });
    history.add("uy_top", [](const FdmModel& model) { return model.nodes.uy.back(); });
    history.add("sxx0", [](const FdmModel& model) { return model.zones.sxx[0]; });
  }
  step_cycles(m, 200);  // warm up: masses computed, plastic zone started
  for (auto _ : state) {
    step(m);
    if (o.histories) history.maybe_record(m);
  }
  state.SetItemsProcessed(state.iterations() * m.grid.zone_count());
  state.counters["zones"] = m.grid.zone_count();
  int plastic = 0;
  for (auto f : m.zones.plastic) plastic += (f & 3) != 0;
  state.counters["yielding_now"] = plastic;
}

void BM_elastic(benchmark::State& s) { run(s, {}); }
void BM_mohr_coulomb_yielding(benchmark::State& s) { run(s, {.material = Material::mohr_coulomb_yielding}); }
void BM_mohr_coulomb_never_yielding(benchmark::State& s) { run(s, {.material = Material::mohr_coulomb_strong}); }
void BM_cam_clay_undrained(benchmark::State& s) { run(s, {.material = Material::cam_clay_undrained}); }
void BM_elastic_gravity(benchmark::State& s) { run(s, {.gravity = true}); }
void BM_elastic_pore_fluid(benchmark::State& s) { run(s, {.pore_fluid = true}); }
void BM_elastic_large_strain(benchmark::State& s) { run(s, {.large_strain = true}); }
void BM_elastic_histories(benchmark::State& s) { run(s, {.histories = true}); }

// What a cycle costs that does not scale with the zones (a 2 x 2 grid): the optional features run as separate
// loops chosen once per cycle, so this per-cycle constant bounds what a switched-off feature can cost.
void BM_fixed_cost_per_cycle(benchmark::State& s) { run(s, {}); }
BENCHMARK(BM_fixed_cost_per_cycle)->Arg(2)->Unit(benchmark::kMicrosecond);

// 45^2 = 2025, 142^2 = 20164, 447^2 = 199809 zones.
BENCHMARK(BM_elastic)->Arg(45)->Arg(142)->Arg(447)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_mohr_coulomb_yielding)->Arg(45)->Arg(142)->Arg(447)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_mohr_coulomb_never_yielding)->Arg(142)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_cam_clay_undrained)->Arg(142)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_elastic_gravity)->Arg(142)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_elastic_pore_fluid)->Arg(142)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_elastic_large_strain)->Arg(142)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_elastic_histories)->Arg(142)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
