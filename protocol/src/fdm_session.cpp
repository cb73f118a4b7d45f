#include "demfdm/protocol/fdm_session.hpp"

#include <fmt/format.h>

#include <optional>
#include <string>
#include <utility>

#include "demfdm/protocol/handshake.hpp"

namespace demfdm::protocol {
namespace {

// Receives the reply to a request, letting nothing else through (SPEC.md section 6).
template <typename Reply>
void receive_reply(Channel& channel, Reply& reply, const char* request) {
  const FrameView& f = channel.receive();
  if (f.header.message_type != static_cast<std::uint16_t>(Reply::kType)) {
    throw ProtocolError(ErrorCode::kUnexpectedMessage,
                        fmt::format("unexpected {} at cycle {} while awaiting the reply to {}",
                                    message_type_name(f.header.message_type), f.header.cycle, request),
                        f.header.cycle);
  }
  decode_payload(f, reply, channel.version());
}

void check_cycle(std::uint64_t got, std::uint64_t expected, const char* what) {
  if (got != expected) {
    throw ProtocolError(ErrorCode::kCycleOrder, fmt::format("{} for cycle {} (expected {})", what, got, expected), got);
  }
}

// Names of the capability bits in `bits`, for messages.
std::string capability_names(std::uint64_t bits) {
  static constexpr std::pair<std::uint64_t, const char*> kNames[] = {
      {capability::kNodeStiffness, "node_stiffness"},
      {capability::kCheckpoint, "checkpoint"},
      {capability::kSnapshot, "snapshot"},
      {capability::kConcurrentExchange, "concurrent_exchange"}};
  std::string text;
  for (const auto& [bit, name] : kNames) {
    if (bits & bit) text += (text.empty() ? "" : ", ") + std::string(name);
  }
  if (bits & ~capability::kAllKnown) text += fmt::format("{}0x{:x}", text.empty() ? "" : ", ", bits & ~capability::kAllKnown);
  return text;
}

}  // namespace

FdmSessionResult drive_fdm_session(Channel& channel, FdmSessionHandler& handler, const FdmSessionOptions& options) {
  Hello hello;
  hello.role = Role::kFdm;
  hello.min_version = options.min_version;
  hello.max_version = options.max_version;
  hello.capabilities = handler.offered_capabilities();
  hello.scenario_hash = handler.scenario_hash();
  hello.token = options.token;
  hello.software = options.software;
  const Welcome welcome = initiate_handshake(channel, hello);
  const std::uint64_t accepted = welcome.capabilities;
  if (const std::uint64_t missing = handler.required_capabilities() & ~accepted) {
    throw ProtocolError(ErrorCode::kUnsupportedVersion,
                        fmt::format("the dem side ({}) does not accept capability {}, which this fdm side needs "
                                    "(SPEC.md section 4)",
                                    welcome.software, capability_names(missing)),
                        0);
  }

  const InterfaceDefinition definition = handler.interface_definition();
  channel.send(definition);
  InterfaceAck ack;
  receive_reply(channel, ack, "INTERFACE_DEFINITION");
  if (ack.node_count != definition.node_count() || ack.segment_count != definition.segment_count()) {
    throw ProtocolError(ErrorCode::kCountMismatch,
                        fmt::format("INTERFACE_ACK echoes {} nodes and {} segments; the interface has {} and {}",
                                    ack.node_count, ack.segment_count, definition.node_count(),
                                    definition.segment_count()),
                        0);
  }
  handler.on_interface_ack(ack, accepted);

  const ChannelTraffic before_cycles = channel.traffic();
  CycleVelocities velocities;
  CycleForces forces;
  FdmSessionResult result;
  result.concurrent = (accepted & capability::kConcurrentExchange) != 0;
  std::uint64_t cycle = 0;  // the last cycle whose velocities were sent
  auto end_session = [&](ShutdownReason reason) {
    channel.send(Shutdown{cycle, reason});
    ShutdownAck done;
    receive_reply(channel, done, "SHUTDOWN");
    check_cycle(done.cycle, cycle, "SHUTDOWN_ACK");
    handler.on_traffic(channel.traffic(), channel.traffic() - before_cycles);
    handler.finish(reason);
    channel.close();
    result.cycles = cycle;
    result.reason = reason;
    return result;
  };
  auto send_velocities = [&](std::uint64_t n) {
    velocities.cycle = n;
    channel.send(velocities);
  };
  // The reply to CYCLE_VELOCITIES(n), checked against the interface and the capabilities.
  auto receive_forces = [&](std::uint64_t n) {
    receive_reply(channel, forces, "CYCLE_VELOCITIES");
    check_cycle(forces.cycle, n, "CYCLE_FORCES");
    if (forces.segment_count() != definition.segment_count()) {
      throw ProtocolError(ErrorCode::kCountMismatch,
                          fmt::format("CYCLE_FORCES at cycle {} has {} segments; the interface has {}", n,
                                      forces.segment_count(), definition.segment_count()),
                          n);
    }
    if (forces.has_stiffness) {
      if (!(accepted & capability::kNodeStiffness)) {
        throw ProtocolError(ErrorCode::kMalformed,
                            fmt::format("CYCLE_FORCES at cycle {} carries node stiffness, a capability not agreed", n),
                            n);
      }
      if (forces.node_stiffness.size() != definition.node_count()) {
        throw ProtocolError(ErrorCode::kCountMismatch,
                            fmt::format("CYCLE_FORCES at cycle {} has stiffness for {} nodes; the interface has {}",
                                        n, forces.node_stiffness.size(), definition.node_count()),
                            n);
      }
    }
  };
  auto checkpoint = [&](std::uint64_t n, const std::string& tag) {
    channel.send(CheckpointRequest{n, tag});
    CheckpointAck reply;
    receive_reply(channel, reply, "CHECKPOINT_REQUEST");
    check_cycle(reply.cycle, n, "CHECKPOINT_ACK");
    handler.on_checkpoint_ack(reply);
  };
  auto checkpoint_due = [&](std::uint64_t n) -> std::optional<std::string> {
    if (!(accepted & capability::kCheckpoint)) return std::nullopt;
    return handler.checkpoint_due(n);
  };
  auto snapshot_due = [&](std::uint64_t n) -> std::optional<std::string> {
    if (!(accepted & capability::kSnapshot)) return std::nullopt;
    return handler.snapshot_due(n);
  };

  if (!result.concurrent) {
    // Serial exchange (SPEC.md section 1): each cycle waits for its reply before the next is computed.
    for (;;) {
      if (handler.interrupted()) return end_session(ShutdownReason::kInterrupted);
      if (!handler.prepare_cycle(cycle + 1, velocities)) return end_session(ShutdownReason::kComplete);
      send_velocities(++cycle);
      receive_forces(cycle);
      handler.apply_loads(forces);
      if (auto tag = checkpoint_due(cycle)) checkpoint(cycle, *tag);
      if (auto tag = snapshot_due(cycle)) channel.send(SnapshotRequest{cycle, *tag});
    }
  }

  // Concurrent exchange (SPEC.md section 4, `concurrent_exchange`): while the DEM side computes cycle n, this
  // side computes cycle n + 1 with the loads of cycle n - 1; then it reads the reply to n, sends n + 1 at once
  // (so the DEM side waits as little as possible) and only then hands the reply to the handler. One request
  // is outstanding at a time. A checkpoint, the end of the run and an interruption first wait for the
  // outstanding reply, so they happen between cycles on both sides; the handler keeps the pending loads, so
  // the results do not depend on where that happened.
  if (handler.interrupted()) return end_session(ShutdownReason::kInterrupted);
  if (!handler.prepare_cycle(1, velocities)) return end_session(ShutdownReason::kComplete);
  send_velocities(++cycle);
  for (;;) {
    const auto checkpoint_tag = checkpoint_due(cycle);
    const bool stop = handler.interrupted();
    if (checkpoint_tag || stop) {
      receive_forces(cycle);
      handler.apply_loads(forces);
      if (checkpoint_tag) checkpoint(cycle, *checkpoint_tag);
      if (auto tag = snapshot_due(cycle)) channel.send(SnapshotRequest{cycle, *tag});
      if (stop) return end_session(ShutdownReason::kInterrupted);
      if (!handler.prepare_cycle(cycle + 1, velocities)) return end_session(ShutdownReason::kComplete);
      send_velocities(++cycle);
      continue;
    }
    // The snapshot of cycle n is taken on this side before cycle n + 1 is computed; the DEM side is asked for
    // its own before it receives cycle n + 1.
    const auto snapshot_tag = snapshot_due(cycle);
    const bool more = handler.prepare_cycle(cycle + 1, velocities);
    receive_forces(cycle);
    if (snapshot_tag) channel.send(SnapshotRequest{cycle, *snapshot_tag});
    if (more) send_velocities(cycle + 1);
    handler.apply_loads(forces);
    if (!more) return end_session(ShutdownReason::kComplete);
    ++cycle;
  }
}

}  // namespace demfdm::protocol
