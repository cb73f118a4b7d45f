// The interface map (interface_map.hpp) on the unit cell's mesh: protocol nodes and segments with the column on
// their left (SPEC.md 5.4), virtual nodes moved by the plate, loads split keeping the force, and the exchange
// buffer's lag.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <sstream>

#include "demfdm/common/scenario_table.hpp"
#include "demfdm/fdm_config/unit_cell_scene.hpp"
#include "demfdm/fdm_coupled/clay_unit_cell.hpp"
#include "demfdm/fdm_coupled/exchange_buffer.hpp"
#include "demfdm/fdm_coupled/interface_map.hpp"

namespace demfdm::fdm_coupled {
namespace {

fdm_config::UnitCellScene scene(double column_length) {
  const std::string text = "[cell]\ncell_radius = 0.15\ncolumn_radius = 0.03\nconversion = \"cell_radius\"\nheight = 0.2\ncolumn_length = " +
                           std::to_string(column_length) +
                           "\nthickness = 0.05\n[clay]\ngravity = 0.0\n[clay.mohr_coulomb]\nyoung = 3.0e6\n"
                           "poisson = 0.3\ncohesion = 1.0e4\n[clay.grid]\nzones_across = 4\nzones_along_column = 6\n"
                           "[loading]\ntarget_settlement = 0.001\nfooting_velocity = 0.05\n";
  return fdm_config::read_unit_cell_scene(ScenarioTable::from_string(text, "cell.toml"));
}

// z of (b - a) x (p - a): > 0 when p lies on the left of a -> b.
double left_of(const protocol::InterfaceDefinition& d, std::size_t j, double px, double py) {
  const auto a = d.segment_a[j], b = d.segment_b[j];
  return (d.node_x[b] - d.node_x[a]) * (py - d.node_y[a]) - (d.node_y[b] - d.node_y[a]) * (px - d.node_x[a]);
}

TEST(interface_map, the_column_lies_on_the_left_of_every_segment) {
  for (const double length : {0.12, 0.2}) {  // floating, end-bearing
    const auto s = scene(length);
    const ClayUnitCell cell = build_clay_unit_cell(s);
    const InterfaceMap map(cell.mesh, s.cell);
    const auto& d = map.definition();
    const double b = s.cell.plane_strain.column_half_width, h = s.cell.height;
    // Grid nodes first (every interface node of the mesh), then the plate's two and, end-bearing, the base corner.
    EXPECT_EQ(map.load_nodes().size(), cell.mesh.interface_nodes.size());
    EXPECT_EQ(d.node_count(), cell.mesh.interface_nodes.size() + (s.cell.end_bearing() ? 3u : 2u));
    EXPECT_EQ(d.thickness, 0.05);
    for (std::size_t j = 0; j < d.segment_count(); ++j) {
      EXPECT_GT(left_of(d, j, 0.5 * b, h - 0.5 * length), 0.0) << "segment " << j << ", column length " << length;
    }
    EXPECT_EQ(d.segment_boundary[map.plate_segment()], protocol::BoundaryKind::kLoadingPlate);
    // The column side runs bottom to top at x = b.
    const auto x = map.side_x(cell.model), y = map.side_y(cell.model);
    ASSERT_GE(y.size(), 2u);
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], b, 1e-12);
    for (std::size_t i = 1; i < y.size(); ++i) EXPECT_GT(y[i], y[i - 1]);
    EXPECT_NEAR(y.back(), h, 1e-12);
    EXPECT_NEAR(y.front(), h - length, 1e-12);
  }
}

TEST(interface_map, the_plate_nodes_move_with_the_footing_and_grid_nodes_with_the_grid) {
  const auto s = scene(0.12);
  ClayUnitCell cell = build_clay_unit_cell(s);
  InterfaceMap map(cell.mesh, s.cell);
  std::vector<double> vx, vy, x, y;
  const double v = 0.05, dt = 1.0e-3;
  map.velocities_and_move(cell.model, v, dt, vx, vy);
  map.positions(cell.model, x, y);
  const std::size_t plate_right = map.definition().segment_a[map.plate_segment()];
  EXPECT_EQ(vy[plate_right], -v);
  EXPECT_NEAR(y[plate_right], s.cell.height - v * dt, 1e-15);
  for (std::size_t i = 0; i < map.load_nodes().size(); ++i) {
    EXPECT_EQ(x[i], cell.model.nodes.x[map.load_nodes()[i]]);
    EXPECT_EQ(vy[i], cell.model.nodes.vy[map.load_nodes()[i]]);
  }
}

TEST(interface_map, split_loads_keep_the_segments_total_force_per_metre) {
  const auto s = scene(0.12);
  const ClayUnitCell cell = build_clay_unit_cell(s);
  const InterfaceMap map(cell.mesh, s.cell);
  protocol::CycleForces f;
  const std::size_t n = map.definition().segment_count();
  for (std::size_t j = 0; j < n; ++j) {
    f.fx.push_back(1.0 + 0.1 * static_cast<double>(j));
    f.fy.push_back(-2.0 + 0.3 * static_cast<double>(j));
    f.moment.push_back(0.01 * static_cast<double>(j));
  }
  f.has_stiffness = true;
  f.node_stiffness.assign(map.definition().node_count(), 1.0e5);
  NodalLoads loads;
  map.split_loads(cell.model, f, 512.0, loads);
  double sent_x = 0.0, sent_y = 0.0;
  for (auto j : map.grid_segments()) {
    sent_x += f.fx[j];
    sent_y += f.fy[j];
  }
  const double t = s.cell.thickness;
  EXPECT_NEAR(std::accumulate(loads.fx.begin(), loads.fx.end(), 0.0) * t, sent_x, 1e-12 * std::abs(sent_x));
  EXPECT_NEAR(std::accumulate(loads.fy.begin(), loads.fy.end(), 0.0) * t, sent_y, 1e-12 * std::abs(sent_y));
  // The stiffness reaches grid nodes only (not the virtual ones), scaled and per metre.
  ASSERT_EQ(loads.stiffness_nodes.size(), map.load_nodes().size());
  EXPECT_DOUBLE_EQ(loads.stiffness_values.front(), 512.0 * 1.0e5 / t);
}

TEST(exchange_buffer, a_reply_acts_one_cycle_later_serial_and_two_concurrent) {
  for (const std::uint64_t lag : {1u, 2u}) {
    ExchangeBuffer buffer;
    buffer.set_lag(lag);
    EXPECT_EQ(buffer.due(1), nullptr);
    NodalLoads& reply = buffer.slot(3);
    reply.valid = true;
    reply.cycle = 3;
    EXPECT_EQ(buffer.due(3 + lag), &reply) << lag;
    EXPECT_EQ(buffer.due(3 + lag + 2), nullptr) << "an old reply in the same slot does not act again";
    EXPECT_EQ(buffer.due(3 + (3 - lag)), nullptr);
  }
}

// INTERFACE_ACK's initial loads (SPEC.md 5.5) are the reply to cycle 0: they act in cycle 1, and with the
// concurrent exchange (the first reply due in cycle 3) in cycles 1 and 2.
TEST(exchange_buffer, the_initial_loads_act_until_the_first_reply_is_due) {
  for (const std::uint64_t lag : {1u, 2u}) {
    ExchangeBuffer buffer;
    buffer.set_lag(lag);
    NodalLoads& initial = buffer.slot(0);
    initial.valid = true;
    initial.cycle = 0;
    for (std::uint64_t c = 1; c <= lag; ++c) EXPECT_EQ(buffer.due(c), &initial) << lag << " " << c;
    EXPECT_EQ(buffer.due(lag + 2), nullptr) << "the initial loads do not act again in their slot's next turn";
  }
}

TEST(exchange_buffer, checkpoint_state_round_trips_and_refuses_another_interface) {
  ExchangeBuffer a;
  NodalLoads& l = a.slot(8);
  l.valid = true;
  l.cycle = 8;
  l.fx = {1.0, 2.0};
  l.fy = {3.0, 4.0};
  std::stringstream state;
  a.save_loads(state, 8);
  std::stringstream copy(state.str());
  ExchangeBuffer b;
  b.set_lag(1);
  b.load_loads(state, 8, 2, 100);
  ASSERT_NE(b.due(9), nullptr);
  EXPECT_EQ(b.due(9)->fy, l.fy);
  EXPECT_THROW(ExchangeBuffer().load_loads(copy, 8, 3, 100), std::runtime_error);
}

}  // namespace
}  // namespace demfdm::fdm_coupled
