// mock_dem: a small but honest DEM side for protocol tests. It runs the same session code as dem_server
// (protocol::serve_dem_session) with spring-backed walls instead of particles (spring_wall_dem.hpp).
#include <fmt/format.h>

#include <csignal>

#include "demfdm/common/version.hpp"
#include "demfdm/protocol/dem_session.hpp"
#include "demfdm/protocol/server_command_line.hpp"
#include "spring_wall_dem.hpp"

using namespace demfdm;
using namespace demfdm::protocol;

namespace {

class MockDemHandler final : public DemSessionHandler {
 public:
  MockDemHandler(double k, bool reverse, bool concurrent) : reverse_(reverse), concurrent_(concurrent) { walls_.k = k; }
  // concurrent_exchange costs a DEM side nothing (it answers in order); --no-concurrent withholds it so tests
  // can show an FDM side that needs it refuses to run without.
  std::uint64_t supported_capabilities() const override {
    return capability::kNodeStiffness | capability::kSnapshot | (concurrent_ ? capability::kConcurrentExchange : 0);
  }
  InterfaceAck define_interface(const InterfaceDefinition& d, std::uint64_t accepted) override {
    walls_.define(d);
    stiffness_ = (accepted & capability::kNodeStiffness) != 0;
    InterfaceAck ack;
    ack.particle_count = 0;
    // Springs have no mass: report a step typical of a gravel DEM, so an FDM side paces itself as it would
    // against a real one.
    ack.critical_time_step = 1.0e-5;
    return ack;
  }
  void run_cycle(const CycleVelocities& in, CycleForces& out) override {
    walls_.step(in, stiffness_, out);
    if (reverse_) {
      for (auto* v : {&out.fx, &out.fy, &out.moment}) {
        for (double& x : *v) x = -x;
      }
      out.summary.plate_reaction_x = -out.summary.plate_reaction_x;
      out.summary.plate_reaction_y = -out.summary.plate_reaction_y;
    }
  }
  CheckpointAck write_checkpoint(const CheckpointRequest& r) override { return {r.cycle, false, "mock_dem keeps no checkpoints"}; }
  void write_snapshot(const SnapshotRequest&) override {}
  void finish(ShutdownReason) override {}

 private:
  mocks::SpringWalls walls_;
  bool stiffness_ = false;
  bool reverse_ = false;
  bool concurrent_ = true;
};

}  // namespace

int main(int argc, char** argv) {
  // The FDM side drives the session and ends it, also on Ctrl-C; the DEM side waits for its SHUTDOWN.
  std::signal(SIGINT, SIG_IGN);
  CLI::App app{"mock_dem: protocol test peer playing the DEM side with spring-backed walls"};
  ServerOptions options;
  add_server_options(app, options);
  double k = 1.0e7;
  app.add_option("--wall-stiffness", k, "spring stiffness per metre of wall, N/m/m (default 1e7)")
      ->check(CLI::PositiveNumber);
  // Deliberate faults, so tests can show the conformance kit catches them.
  std::string fault;
  app.add_option("--fault", fault, "misbehave on purpose: reverse-forces (loads with the wrong sign)")
      ->check(CLI::IsMember({"reverse-forces"}));
  bool no_concurrent = false;
  app.add_flag("--no-concurrent", no_concurrent, "do not accept the concurrent_exchange capability");
  if (auto code = parse_command_line(app, argc, argv)) return *code;
  DemHandshakePolicy policy;
  try {
    policy.token = read_token(options.token_file);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return run_server_session(options, [&](Channel& channel) {
    policy.software = fmt::format("mock_dem ({})", code_version());
    MockDemHandler handler(k, fault == "reverse-forces", !no_concurrent);
    serve_dem_session(channel, handler, policy);
  });
}
