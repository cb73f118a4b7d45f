// The per-cycle arrays are moved and checked in bulk (payload_io.hpp): these tests pin that the bulk paths
// keep the field-by-field meaning. Every size round-trips bit for bit (the vector loops have tails), and a bad
// value at any position of any array is rejected with the code and the field[index] the element-wise rules
// name, while the extreme finite values pass.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <limits>
#include <string>

#include "canonical_messages.hpp"
#include "demfdm/protocol/protocol_error.hpp"

using namespace demfdm::protocol;

namespace {

constexpr std::size_t kVelocityFixedBytes = 24;  // time_step, time, node_count, flags, reserved
constexpr std::size_t kForceFixedBytes = 8;      // segment_count, flags, reserved

// Values whose bit patterns differ in every byte and in sign, so a swapped or shifted element shows.
double value_of(std::size_t i, std::size_t field) {
  return (field % 2 == 0 ? 1.0 : -1.0) * (1.0 + 0.001 * static_cast<double>(i)) * static_cast<double>(field + 1);
}

CycleVelocities velocities(std::size_t n, bool positions) {
  CycleVelocities m;
  m.cycle = 7;
  m.time_step = 1e-4;
  m.time = 7e-4;
  m.has_positions = positions;
  for (std::size_t i = 0; i < n; ++i) {
    m.vx.push_back(value_of(i, 0));
    m.vy.push_back(value_of(i, 1));
    if (positions) {
      m.x.push_back(value_of(i, 2));
      m.y.push_back(value_of(i, 3));
    }
  }
  return m;
}

CycleForces forces(std::size_t s, bool stiffness) {
  CycleForces m;
  m.cycle = 7;
  m.has_stiffness = stiffness;
  for (std::size_t i = 0; i < s; ++i) {
    m.fx.push_back(value_of(i, 0));
    m.fy.push_back(value_of(i, 1));
    m.moment.push_back(value_of(i, 2));
  }
  if (stiffness) {
    for (std::size_t i = 0; i <= s; ++i) m.node_stiffness.push_back(1e6 * (1.0 + static_cast<double>(i)));
  }
  return m;
}

template <typename Message>
std::vector<std::byte> encoded(const Message& m) {
  std::vector<std::byte> out;
  encode_frame(m, FrameMeta{}, out);
  return out;
}

void put_double(std::vector<std::byte>& frame, std::size_t payload_offset, double v) {
  std::memcpy(frame.data() + kHeaderBytes + payload_offset, &v, 8);
  vectors::reseal(frame);
}

template <typename Message>
ProtocolError rejection_of(const std::vector<std::byte>& frame) {
  try {
    Message m;
    decode_payload(open_frame(frame), m);
  } catch (const ProtocolError& e) {
    return e;
  }
  return ProtocolError(ErrorCode::kNone, "accepted");
}

std::string named(const char* field, std::size_t i) { return std::string(field) + "[" + std::to_string(i) + "]"; }

const double kBadValues[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             std::bit_cast<double>(std::uint64_t{0xFFF0000000000001u})};  // signalling-type NaN

}  // namespace

TEST(ProtocolBulkArrays, EverySizeRoundTripsBitForBit) {
  for (std::size_t n = 0; n <= 70; ++n) {
    for (const bool extra : {false, true}) {
      const auto v = velocities(n, extra);
      const auto dv = decode_frame<CycleVelocities>(encoded(v));
      ASSERT_EQ(dv.vx, v.vx) << n;
      ASSERT_EQ(dv.vy, v.vy) << n;
      ASSERT_EQ(dv.x, v.x) << n;
      ASSERT_EQ(dv.y, v.y) << n;
      const auto f = forces(n, extra);
      const auto df = decode_frame<CycleForces>(encoded(f));
      ASSERT_EQ(df.fx, f.fx) << n;
      ASSERT_EQ(df.fy, f.fy) << n;
      ASSERT_EQ(df.moment, f.moment) << n;
      ASSERT_EQ(df.node_stiffness, f.node_stiffness) << n;
    }
  }
}

TEST(ProtocolBulkArrays, NonFiniteVelocityOrPositionAnywhereIsNamed) {
  constexpr std::size_t n = 37;
  const char* fields[] = {"vx", "vy", "x", "y"};
  for (std::size_t field = 0; field < 4; ++field) {
    for (std::size_t i : {std::size_t{0}, std::size_t{1}, std::size_t{16}, std::size_t{35}, std::size_t{36}}) {
      for (const double bad : kBadValues) {
        auto frame = encoded(velocities(n, true));
        const std::size_t offset = kVelocityFixedBytes + (field < 2 ? 0 : 16 * n) + 16 * i + 8 * (field % 2);
        put_double(frame, offset, bad);
        const auto e = rejection_of<CycleVelocities>(frame);
        EXPECT_EQ(e.code(), ErrorCode::kNonFinite) << fields[field] << " " << i;
        EXPECT_NE(std::string(e.what()).find(named(fields[field], i)), std::string::npos) << e.what();
      }
    }
  }
}

TEST(ProtocolBulkArrays, NonFiniteSegmentLoadAnywhereIsNamed) {
  constexpr std::size_t s = 29;
  const char* fields[] = {"fx", "fy", "moment"};
  for (std::size_t field = 0; field < 3; ++field) {
    for (std::size_t i : {std::size_t{0}, std::size_t{7}, std::size_t{28}}) {
      for (const double bad : kBadValues) {
        auto frame = encoded(forces(s, false));
        put_double(frame, kForceFixedBytes + 24 * i + 8 * field, bad);
        const auto e = rejection_of<CycleForces>(frame);
        EXPECT_EQ(e.code(), ErrorCode::kNonFinite) << fields[field] << " " << i;
        EXPECT_NE(std::string(e.what()).find(named(fields[field], i)), std::string::npos) << e.what();
      }
    }
  }
}

TEST(ProtocolBulkArrays, StiffnessMustBeFiniteAndNotNegative) {
  constexpr std::size_t s = 21;  // 22 stiffness values
  const std::size_t first = kForceFixedBytes + 24 * s + 4;
  for (std::size_t i : {std::size_t{0}, std::size_t{9}, std::size_t{21}}) {
    for (const double bad : kBadValues) {
      auto frame = encoded(forces(s, true));
      put_double(frame, first + 8 * i, bad);
      const auto e = rejection_of<CycleForces>(frame);
      EXPECT_EQ(e.code(), ErrorCode::kNonFinite) << i;
      EXPECT_NE(std::string(e.what()).find(named("stiffness", i)), std::string::npos) << e.what();
    }
    auto frame = encoded(forces(s, true));
    put_double(frame, first + 8 * i, -1e-300);
    const auto e = rejection_of<CycleForces>(frame);
    EXPECT_EQ(e.code(), ErrorCode::kMalformed) << i;
    EXPECT_NE(std::string(e.what()).find(named("stiffness", i)), std::string::npos) << e.what();
  }
}

TEST(ProtocolBulkArrays, ExtremeFiniteValuesPass) {
  const double extremes[] = {std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::denorm_min(), -0.0, 0.0};
  for (const double v : extremes) {
    auto frame = encoded(velocities(5, true));
    put_double(frame, kVelocityFixedBytes + 16 * 2 + 8, v);  // vy[2]
    EXPECT_EQ(decode_frame<CycleVelocities>(frame).vy[2], v);
    auto loads = encoded(forces(5, true));
    put_double(loads, kForceFixedBytes + 24 * 4 + 16, v);  // moment[4]
    EXPECT_EQ(decode_frame<CycleForces>(loads).moment[4], v);
  }
  // Stiffness: the largest finite value, zero and negative zero are allowed.
  for (const double v : {std::numeric_limits<double>::max(), 0.0, -0.0, std::numeric_limits<double>::denorm_min()}) {
    auto frame = encoded(forces(5, true));
    put_double(frame, kForceFixedBytes + 24 * 5 + 4 + 8 * 3, v);
    EXPECT_EQ(decode_frame<CycleForces>(frame).node_stiffness[3], v);
  }
}
