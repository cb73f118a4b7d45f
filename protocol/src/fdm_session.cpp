#include "demfdm/protocol/fdm_session.hpp"

#include <fmt/format.h>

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

  CycleVelocities velocities;
  CycleForces forces;
  FdmSessionResult result;
  std::uint64_t cycle = 0;
  auto end_session = [&](ShutdownReason reason) {
    channel.send(Shutdown{cycle, reason});
    ShutdownAck done;
    receive_reply(channel, done, "SHUTDOWN");
    check_cycle(done.cycle, cycle, "SHUTDOWN_ACK");
    handler.finish(reason);
    channel.close();
    result.cycles = cycle;
    result.reason = reason;
    return result;
  };

  for (;;) {
    if (handler.interrupted()) return end_session(ShutdownReason::kInterrupted);
    if (!handler.prepare_cycle(cycle + 1, velocities)) return end_session(ShutdownReason::kComplete);
    ++cycle;
    velocities.cycle = cycle;
    channel.send(velocities);
    receive_reply(channel, forces, "CYCLE_VELOCITIES");
    check_cycle(forces.cycle, cycle, "CYCLE_FORCES");
    if (forces.segment_count() != definition.segment_count()) {
      throw ProtocolError(ErrorCode::kCountMismatch,
                          fmt::format("CYCLE_FORCES at cycle {} has {} segments; the interface has {}", cycle,
                                      forces.segment_count(), definition.segment_count()),
                          cycle);
    }
    if (forces.has_stiffness) {
      if (!(accepted & capability::kNodeStiffness)) {
        throw ProtocolError(ErrorCode::kMalformed,
                            fmt::format("CYCLE_FORCES at cycle {} carries node stiffness, a capability not agreed", cycle),
                            cycle);
      }
      if (forces.node_stiffness.size() != definition.node_count()) {
        throw ProtocolError(ErrorCode::kCountMismatch,
                            fmt::format("CYCLE_FORCES at cycle {} has stiffness for {} nodes; the interface has {}",
                                        cycle, forces.node_stiffness.size(), definition.node_count()),
                            cycle);
      }
    }
    handler.apply_loads(forces);

    if (accepted & capability::kCheckpoint) {
      if (auto tag = handler.checkpoint_due(cycle)) {
        channel.send(CheckpointRequest{cycle, *tag});
        CheckpointAck reply;
        receive_reply(channel, reply, "CHECKPOINT_REQUEST");
        check_cycle(reply.cycle, cycle, "CHECKPOINT_ACK");
        handler.on_checkpoint_ack(reply);
      }
    }
    if (accepted & capability::kSnapshot) {
      if (auto tag = handler.snapshot_due(cycle)) channel.send(SnapshotRequest{cycle, *tag});
    }
  }
}

}  // namespace demfdm::protocol
