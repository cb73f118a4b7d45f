// mock_fdm: a small but honest FDM side for protocol tests. It runs the same session code as fdm_server
// (protocol::drive_fdm_session) and, instead of a continuum, drives the half bore of a column with a
// prescribed velocity history: the column side moves inward and the loading plate down at constant
// speeds, yielding to the loads it receives through a compliance c (node velocity = prescribed + c F_node,
// F_node the segment loads split to the nodes preserving force and moment), so the loads act on it as on a
// soft continuum. It checks that the loads it gets back are consistent: the reaction of the walls that push into
// the particles must grow (the side's outward force and the plate's upward force), and the node
// stiffness, when sent, must be non-negative. Exit 1 when they are not.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

#include "bore_interface.hpp"
#include "demfdm/common/stop_signal.hpp"
#include "demfdm/common/version.hpp"
#include "demfdm/protocol/fdm_session.hpp"
#include "demfdm/protocol/server_command_line.hpp"

using namespace demfdm;
using namespace demfdm::protocol;

namespace {

struct MockFdmSettings {
  double half_width = 0.02;     // m
  double height = 0.1;          // m
  std::uint32_t side_segments = 8;
  double side_speed = 0.01;     // m/s, inward
  double plate_speed = 0.01;    // m/s, downward
  std::uint64_t cycles = 300;
  double time_step = 1.0e-5;    // s, reduced to the DEM side's critical step if that is smaller
  std::uint64_t position_interval = 100;
  double compliance = 1.0e-4;   // m/s per N
};

class MockFdmHandler final : public FdmSessionHandler {
 public:
  explicit MockFdmHandler(const MockFdmSettings& s) : s_(s), bore_(mocks::make_bore_interface(s.half_width, s.height, s.side_segments, s.time_step)) {
    x_ = bore_.definition.node_x;
    y_ = bore_.definition.node_y;
  }
  std::uint64_t offered_capabilities() const override { return capability::kNodeStiffness | capability::kSnapshot; }
  InterfaceDefinition interface_definition() override { return bore_.definition; }
  void on_interface_ack(const InterfaceAck& ack, std::uint64_t) override {
    dt_ = std::min(s_.time_step, ack.critical_time_step);
  }
  bool prepare_cycle(std::uint64_t cycle, CycleVelocities& out) override {
    if (cycle > s_.cycles) return false;
    const std::size_t n = x_.size();
    out.time_step = dt_;
    out.time = static_cast<double>(cycle - 1) * dt_;
    out.vx.assign(n, 0.0);
    out.vy.assign(n, 0.0);
    for (auto i : bore_.side_nodes) out.vx[i] = -s_.side_speed;
    for (auto i : bore_.plate_nodes) out.vy[i] = -s_.plate_speed;
    for (std::size_t i = 0; i < n && !node_fx_.empty(); ++i) {
      out.vx[i] += s_.compliance * node_fx_[i];
      out.vy[i] += s_.compliance * node_fy_[i];
    }
    out.has_positions = (cycle == 1) || (cycle % s_.position_interval == 0);
    if (out.has_positions) {
      out.x = x_;
      out.y = y_;
    }
    for (std::size_t i = 0; i < n; ++i) {
      x_[i] += out.vx[i] * dt_;
      y_[i] += out.vy[i] * dt_;
    }
    return true;
  }
  void apply_loads(const CycleForces& f) override {
    // Split each segment's load to its nodes: F_a = F/2 - (M/L) n, F_b = F/2 + (M/L) n with n = z x t, which
    // keeps the resultant F and the moment M about the midpoint.
    const auto& d = bore_.definition;
    node_fx_.assign(x_.size(), 0.0);
    node_fy_.assign(x_.size(), 0.0);
    for (std::size_t j = 0; j < d.segment_count(); ++j) {
      const auto a = d.segment_a[j], b = d.segment_b[j];
      const double lx = x_[b] - x_[a], ly = y_[b] - y_[a];
      const double L2 = lx * lx + ly * ly;
      const double qx = -ly * f.moment[j] / L2, qy = lx * f.moment[j] / L2;  // (M/L) n
      node_fx_[a] += 0.5 * f.fx[j] - qx;
      node_fy_[a] += 0.5 * f.fy[j] - qy;
      node_fx_[b] += 0.5 * f.fx[j] + qx;
      node_fy_[b] += 0.5 * f.fy[j] + qy;
    }
    double side = 0.0;
    for (auto j : bore_.side_segments) side += f.fx[j];
    const double plate = f.fy[bore_.plate_segment];
    if (f.cycle == 1) {
      side_first_ = side;
      plate_first_ = plate;
    }
    side_last_ = side;
    plate_last_ = plate;
    for (double k : f.node_stiffness) {
      if (k < 0.0) inconsistent_ = fmt::format("negative node stiffness {} at cycle {}", k, f.cycle);
    }
  }
  void finish(ShutdownReason) override {}
  // Ctrl-C ends the session in order (SHUTDOWN interrupted), as fdm_server does.
  bool interrupted() const override { return stop_requested(); }

  // Empty when the loads responded as they must.
  std::string verdict() const {
    if (!inconsistent_.empty()) return inconsistent_;
    if (!(side_last_ > side_first_)) {
      return fmt::format("column side pushed inward, but the outward wall force did not grow ({} N -> {} N)",
                         side_first_, side_last_);
    }
    if (!(plate_last_ > plate_first_)) {
      return fmt::format("loading plate pushed down, but its upward reaction did not grow ({} N -> {} N)",
                         plate_first_, plate_last_);
    }
    return {};
  }
  double side_force() const { return side_last_; }
  double plate_force() const { return plate_last_; }

 private:
  MockFdmSettings s_;
  mocks::BoreInterface bore_;
  std::vector<double> x_, y_;
  std::vector<double> node_fx_, node_fy_;
  double dt_ = 0.0;
  double side_first_ = 0.0, side_last_ = 0.0, plate_first_ = 0.0, plate_last_ = 0.0;
  std::string inconsistent_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mock_fdm: protocol test peer playing the FDM side with a prescribed velocity history"};
  ServerOptions options;
  add_server_options(app, options);
  MockFdmSettings s;
  app.add_option("--cycles", s.cycles, "cycles to run (default 300)")->check(CLI::Range(1, 100000000));
  app.add_option("--time-step", s.time_step, "time step, s (default 1e-5)")->check(CLI::PositiveNumber);
  app.add_option("--compliance", s.compliance, "node velocity per unit load, m/s/N (default 1e-4)")
      ->check(CLI::NonNegativeNumber);
  if (auto code = parse_command_line(app, argc, argv)) return *code;
  FdmSessionOptions session;
  try {
    session.token = read_token(options.token_file);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  session.software = fmt::format("mock_fdm ({})", code_version());
  install_stop_signal_handlers();
  MockFdmHandler handler(s);
  const int code = run_server_session(options, [&](Channel& channel) { drive_fdm_session(channel, handler, session); });
  if (code != 0) return code;
  if (const auto why = handler.verdict(); !why.empty()) {
    std::fprintf(stderr, "error: inconsistent loads from the dem side: %s\n", why.c_str());
    return 1;
  }
  std::printf("mock_fdm: %llu cycles; column side force %.6g N, plate reaction %.6g N\n",
              static_cast<unsigned long long>(s.cycles), handler.side_force(), handler.plate_force());
  return 0;
}
