#pragma once
// The canonical message values behind protocol/vectors/. The committed .bin files were written from these by
// `protocol_make_vectors --out protocol/vectors` and are never edited by hand; the tests decode each file and
// compare it with these values and re-encode it byte for byte, so an accidental change of the wire format fails.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "demfdm/protocol/any_message.hpp"
#include "demfdm/protocol/crc32c.hpp"

namespace demfdm::protocol::vectors {

struct CanonicalFrame {
  std::string name;  // file stem in protocol/vectors/valid/
  AnyMessage message;
  FrameMeta meta;
};

inline InterfaceDefinition canonical_interface() {
  // Half of a small column bore: symmetry axis x = 0, column side x = 0.02 m, base y = 0, plate y = 0.1 m.
  InterfaceDefinition m;
  m.thickness = 1.0;
  m.time_step = 2.5e-6;
  m.node_id = {100, 101, 102, 103, 200, 201};
  m.node_x = {0.02, 0.02, 0.02, 0.0, 0.0, 0.02};
  m.node_y = {0.0, 0.05, 0.1, 0.1, 0.0, 0.1};
  m.segment_a = {0, 1, 5, 3, 4};
  m.segment_b = {1, 2, 3, 4, 0};
  m.segment_boundary = {BoundaryKind::kColumnSide, BoundaryKind::kColumnSide, BoundaryKind::kLoadingPlate,
                        BoundaryKind::kSymmetryAxis, BoundaryKind::kRigidBase};
  return m;
}

inline std::vector<CanonicalFrame> canonical_frames() {
  std::vector<CanonicalFrame> v;
  Hello hello;
  hello.role = Role::kFdm;
  hello.min_version = {1, 0};
  hello.max_version = {1, 0};
  hello.capabilities = capability::kNodeStiffness | capability::kCheckpoint | capability::kSnapshot;
  hello.scenario_hash = 0x0123456789abcdefull;
  hello.token = "3f9a1c2e";
  hello.software = "demfdm 0.1.0";
  v.push_back({"01_hello", hello, {{1, 0}, 0, 0}});

  Welcome welcome;
  welcome.version = {1, 0};
  welcome.capabilities = capability::kCheckpoint | capability::kSnapshot;
  welcome.software = "demfdm 0.1.0";
  v.push_back({"02_welcome", welcome, {{1, 0}, 0, 0}});

  v.push_back({"03_interface_definition", canonical_interface(), {{1, 0}, 1, 0}});

  InterfaceAck ack;
  ack.node_count = 6;
  ack.segment_count = 5;
  ack.particle_count = 350;
  ack.critical_time_step = 4.1e-6;
  v.push_back({"04_interface_ack", ack, {{1, 0}, 1, 0}});

  CycleVelocities vel;
  vel.cycle = 1;
  vel.time_step = 2.5e-6;
  vel.time = 0.0;
  vel.vx = {0.0, 1.5e-4, -2.0e-4, 0.0, 0.0, 0.0};
  vel.vy = {0.0, -1.0e-5, -3.0e-5, -1.0e-3, 0.0, -1.0e-3};
  vel.has_positions = true;
  vel.x = {0.02, 0.02, 0.02, 0.0, 0.0, 0.02};
  vel.y = {0.0, 0.05, 0.1, 0.1, 0.0, 0.1};
  v.push_back({"05_cycle_velocities_with_positions", vel, {{1, 0}, 2, 0}});

  CycleVelocities vel2 = vel;
  vel2.cycle = 2;
  vel2.time = 2.5e-6;
  vel2.has_positions = false;
  vel2.x.clear();
  vel2.y.clear();
  v.push_back({"06_cycle_velocities", vel2, {{1, 0}, 3, 0}});

  CycleForces forces;
  forces.cycle = 1;
  forces.fx = {-12.5, -8.25, 0.0, 3.0, 0.0};
  forces.fy = {0.5, -0.25, 120.0, 0.0, -140.0};
  forces.moment = {0.01, -0.002, 0.0, 0.0, 0.05};
  forces.has_stiffness = true;
  forces.node_stiffness = {1.0e6, 2.0e6, 1.0e6, 0.0, 5.0e5, 0.0};
  forces.summary = {0.0, 120.0, 0.0125, 0.031, 2.5e-4, 350, 612};
  v.push_back({"07_cycle_forces_with_stiffness", forces, {{1, 0}, 2, 0}});

  CycleForces forces2 = forces;
  forces2.cycle = 2;
  forces2.has_stiffness = false;
  forces2.node_stiffness.clear();
  v.push_back({"08_cycle_forces", forces2, {{1, 0}, 3, 0}});

  v.push_back({"09_checkpoint_request", CheckpointRequest{2, "ckpt-000002"}, {{1, 0}, 4, 0}});
  v.push_back({"10_checkpoint_ack", CheckpointAck{2, true, "dem_checkpoint_ckpt-000002.h5"}, {{1, 0}, 4, 0}});
  v.push_back({"11_snapshot_request", SnapshotRequest{2, "settlement-5mm"}, {{1, 0}, 5, 0}});
  v.push_back({"12_shutdown", Shutdown{2, ShutdownReason::kComplete}, {{1, 0}, 6, 0}});
  v.push_back({"13_shutdown_ack", ShutdownAck{2}, {{1, 0}, 5, 0}});
  v.push_back({"14_error", ErrorMessage{17, ErrorCode::kChecksumMismatch, "frame checksum mismatch at cycle 17"},
               {{1, 0}, 7, 0}});
  return v;
}

// Invalid frames derived from valid ones by one mutation each, with the error a receiver must report.
struct InvalidFrame {
  std::string name;
  std::string what;  // the mutation, for the readable twin
  ErrorCode expected;
  std::vector<std::byte> bytes;
};

inline void patch_u32(std::vector<std::byte>& b, std::size_t at, std::uint32_t v) { std::memcpy(b.data() + at, &v, 4); }

// Recomputes the checksum after a payload mutation, so the frame fails for the intended reason only.
inline void reseal(std::vector<std::byte>& b) {
  patch_u32(b, 24, 0);
  patch_u32(b, 24, crc32c(b));
}

inline std::vector<InvalidFrame> invalid_frames() {
  std::vector<InvalidFrame> v;
  std::vector<std::byte> base;
  const auto frames = canonical_frames();
  encode_any(frames[5].message, frames[5].meta, base);  // 06_cycle_velocities

  auto b = base;
  b[0] = std::byte{'X'};
  v.push_back({"bad_magic", "first byte changed to 'X'", ErrorCode::kBadMagic, b});

  b = base;
  b[40] ^= std::byte{0x01};
  v.push_back({"bad_checksum", "one payload bit flipped, checksum left as it was", ErrorCode::kChecksumMismatch, b});

  b = base;
  b.resize(b.size() - 9);
  v.push_back({"truncated_payload", "last 9 bytes cut off", ErrorCode::kTruncated, b});

  b = base;
  patch_u32(b, 12, kMaxPayloadBytes + 1);
  v.push_back({"length_over_limit", "payload_length set to 16 MiB + 1", ErrorCode::kFrameTooLarge, b});

  b = base;
  {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::memcpy(b.data() + 32 + 24 + 16, &nan, 8);  // vx of node 1
    reseal(b);
  }
  v.push_back({"nan_velocity", "vx of node 1 set to NaN, checksum recomputed", ErrorCode::kNonFinite, b});

  b = base;
  b[8] = std::byte{0x04};
  reseal(b);
  v.push_back({"reserved_flag", "header flag bit 2 set, checksum recomputed", ErrorCode::kMalformed, b});

  b = base;
  patch_u32(b, 32 + 16, kMaxNodes + 1);
  reseal(b);
  v.push_back({"node_count_over_limit", "node_count set to 262145, checksum recomputed", ErrorCode::kMalformed, b});

  std::vector<std::byte> iface;
  encode_any(frames[2].message, frames[2].meta, iface);
  b = iface;
  patch_u32(b, 32 + 24 + 6 * 20 + 4, 99);  // segment 0, node a
  reseal(b);
  v.push_back({"segment_index_out_of_range", "segment 0 node a set to 99 (6 nodes), checksum recomputed",
               ErrorCode::kMalformed, b});
  return v;
}

}  // namespace demfdm::protocol::vectors
