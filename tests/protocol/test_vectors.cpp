// Golden frames: every committed vector decodes to its canonical value, re-encodes byte for byte, and its
// readable twin matches; every invalid vector is rejected with the error its twin names.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>
#include <string>
#include <vector>
#include <sstream>

#include "canonical_messages.hpp"
#include "demfdm/protocol/dem_session.hpp"
#include "demfdm/protocol/handshake.hpp"
#include "demfdm/protocol/protocol_error.hpp"

namespace fs = std::filesystem;
using namespace demfdm::protocol;

namespace {

std::vector<std::byte> read_bytes(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::vector<char> raw((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<std::byte> out(raw.size());
  std::memcpy(out.data(), raw.data(), raw.size());
  return out;
}

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

const fs::path kVectors = DEMFDM_VECTORS_DIR;

// The twin's `after:` line (a session vector), or nothing (a frame checked alone).
std::optional<std::vector<std::string>> session_prefix(const std::string& twin) {
  const auto at = twin.find("\nafter:");
  if (at == std::string::npos) return std::nullopt;
  std::istringstream names(twin.substr(at + 7, twin.find('\n', at + 1) - at - 7));
  std::vector<std::string> out;
  for (std::string name; names >> name;) out.push_back(name);
  return out;
}

// Hands out scripted frames as a stream transport would (the header checked against the limit in force
// before anything else), then reports the peer gone; what is sent is dropped.
class ScriptedTransport final : public Transport {
 public:
  explicit ScriptedTransport(std::vector<std::vector<std::byte>> frames,
                             std::vector<std::vector<std::byte>>* sent = nullptr)
      : frames_(std::move(frames)), sent_(sent) {}
  void send_frame(std::span<const std::byte> frame) override {
    if (sent_) sent_->emplace_back(frame.begin(), frame.end());
  }
  void receive_frame(std::vector<std::byte>& frame, std::chrono::milliseconds) override {
    if (next_ == frames_.size()) throw ProtocolError(ErrorCode::kPeerClosed, "script ended");
    const auto& f = frames_[next_++];
    if (f.size() < kHeaderBytes) throw ProtocolError(ErrorCode::kTruncated, "scripted frame shorter than a header");
    (void)decode_frame_header(std::span<const std::byte, kHeaderBytes>(f.data(), kHeaderBytes), max_payload_);
    frame = f;
  }
  void set_max_payload(std::uint32_t bytes) override { max_payload_ = bytes; }
  std::uint32_t max_payload() const override { return max_payload_; }
  void close() override {}
  std::string describe() const override { return "scripted frames"; }

 private:
  std::vector<std::vector<std::byte>> frames_;
  std::vector<std::vector<std::byte>>* sent_;
  std::size_t next_ = 0;
  std::uint32_t max_payload_ = kMaxPayloadBytes;
};

// A DEM side that answers every request with zero loads.
class ZeroLoadDem final : public DemSessionHandler {
 public:
  std::uint64_t supported_capabilities() const override { return capability::kAllKnown; }
  InterfaceAck define_interface(const InterfaceDefinition& d, std::uint64_t) override {
    segments_ = d.segment_count();
    return InterfaceAck{0, 0, 1, 1.0e-3};
  }
  void run_cycle(const CycleVelocities& in, CycleForces& out) override {
    out.cycle = in.cycle;
    out.fx.assign(segments_, 0.0);
    out.fy.assign(segments_, 0.0);
    out.moment.assign(segments_, 0.0);
  }
  CheckpointAck write_checkpoint(const CheckpointRequest& r) override { return CheckpointAck{r.cycle, true, "kept"}; }
  void write_snapshot(const SnapshotRequest&) override {}
  void finish(ShutdownReason) override {}

 private:
  std::size_t segments_ = 0;
};

// Runs the DEM side's session over `script`; the error it ends with, or kNone after an orderly SHUTDOWN.
// What the DEM side sent goes to `sent` when given.
ErrorCode serve_script(std::vector<std::vector<std::byte>> script,
                       std::vector<std::vector<std::byte>>* sent = nullptr) {
  Channel channel(std::make_unique<ScriptedTransport>(std::move(script), sent), std::chrono::milliseconds(1000));
  ZeroLoadDem handler;
  DemHandshakePolicy policy;
  policy.token = std::get<Hello>(vectors::canonical_frames()[0].message).token;
  try {
    (void)serve_dem_session(channel, handler, policy);
  } catch (const ProtocolError& e) {
    return e.code();
  }
  return ErrorCode::kNone;
}

}  // namespace

TEST(ProtocolVectors, EveryCanonicalFrameHasAVector) {
  for (const auto& c : vectors::canonical_frames()) {
    EXPECT_TRUE(fs::exists(kVectors / "valid" / (c.name + ".bin"))) << c.name;
    EXPECT_TRUE(fs::exists(kVectors / "valid" / (c.name + ".txt"))) << c.name;
  }
  for (const auto& c : vectors::invalid_frames()) {
    EXPECT_TRUE(fs::exists(kVectors / "invalid" / (c.name + ".bin"))) << c.name;
  }
}

TEST(ProtocolVectors, ValidVectorsDecodeToCanonicalValuesAndReencodeExactly) {
  const auto canon = vectors::canonical_frames();
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(kVectors / "valid")) {
    if (entry.path().extension() != ".bin") continue;
    const auto bytes = read_bytes(entry.path());
    const FrameView view = open_frame(bytes);
    const AnyMessage decoded = decode_any(view);
    // Re-encode with the header's own meta: must be identical byte for byte.
    FrameMeta meta{{view.header.version_major, view.header.version_minor}, view.header.sequence,
                   static_cast<std::uint16_t>(view.header.flags & ~kFlagOptional)};
    std::vector<std::byte> again;
    encode_any(decoded, meta, again);
    EXPECT_EQ(again, bytes) << entry.path().filename();
    // And equal to the canonical value of the same name.
    const auto stem = entry.path().stem().string();
    auto it = std::find_if(canon.begin(), canon.end(), [&](const auto& c) { return c.name == stem; });
    ASSERT_NE(it, canon.end()) << "vector without canonical value: " << stem;
    EXPECT_TRUE(decoded == it->message) << stem;
    // The readable twin describes exactly these bytes.
    EXPECT_EQ(describe_frame(bytes), read_text(fs::path(entry.path()).replace_extension(".txt"))) << stem;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(canon.size()));
}

TEST(ProtocolVectors, InvalidVectorsAreRejectedWithTheNamedError) {
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(kVectors / "invalid")) {
    if (entry.path().extension() != ".bin") continue;
    const auto bytes = read_bytes(entry.path());
    const std::string twin = read_text(fs::path(entry.path()).replace_extension(".txt"));
    const std::string expected = twin.substr(8, twin.find('\n') - 8);  // "expect: NAME"
    ++checked;
    if (const auto after = session_prefix(twin)) {
      // A session fault: the DEM side's session code, after the named frames, must report it (or skip).
      std::vector<std::vector<std::byte>> script;
      for (const auto& name : *after) script.push_back(read_bytes(kVectors / "valid" / (name + ".bin")));
      script.push_back(bytes);
      const ErrorCode got = serve_script(std::move(script));
      const std::string got_name = got == ErrorCode::kPeerClosed ? "skipped" : std::string(error_code_name(got));
      EXPECT_EQ(got_name, expected) << entry.path().filename();
      continue;
    }
    try {
      const FrameView view = open_frame(bytes);
      (void)decode_any(view);
      ADD_FAILURE() << entry.path().filename() << " was accepted";
    } catch (const ProtocolError& e) {
      EXPECT_EQ(error_code_name(e.code()), expected) << entry.path().filename() << ": " << e.what();
    }
  }
  EXPECT_EQ(checked, static_cast<int>(vectors::invalid_frames().size()));
}

TEST(ProtocolVectors, TheCanonicalFdmFramesAreOneSessionADemSideServesToItsEnd) {
  // The premise of the session vectors: the FDM side's valid vectors, in order, are a conforming session.
  std::vector<std::vector<std::byte>> script;
  for (const auto& name : vectors::canonical_fdm_session()) script.push_back(read_bytes(kVectors / "valid" / (name + ".bin")));
  EXPECT_EQ(serve_script(std::move(script)), ErrorCode::kNone);
}

TEST(ProtocolVectors, NewerMinorFramesDecodeAndTheirAppendedFieldIsIgnored) {
  int checked = 0;
  for (const auto& c : vectors::newer_minor_frames()) {
    const auto bytes = read_bytes(kVectors / "newer_minor" / (c.name + ".bin"));
    EXPECT_EQ(bytes, c.bytes) << c.name;
    const FrameView view = open_frame(bytes);
    ASSERT_GT(view.header.version_minor, kProtocolVersion.minor) << c.name;
    EXPECT_TRUE(decode_any(view) == c.message) << c.name;
    // The same bytes from a frame of this receiver's own minor version are trailing garbage.
    Version same_minor{view.header.version_major, view.header.version_minor};
    EXPECT_THROW((void)decode_any(view, same_minor), ProtocolError) << c.name;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TEST(ProtocolHandshake, ADemSideOfThisVersionNegotiatesWithOlderAndNewerMinorVersions) {
  // SPEC.md section 4: the highest version in both ranges. A 1.0 or 1.1 peer gets its own version; a newer
  // peer of the same major gets ours.
  const Hello canonical = std::get<Hello>(vectors::canonical_frames()[0].message);
  for (const std::uint8_t their_max : {0, 1, 2, 9}) {
    Hello hello = canonical;
    hello.max_version = {1, their_max};
    std::vector<std::byte> hello_frame, shutdown_frame;
    encode_frame(hello, FrameMeta{hello.max_version, 0, 0}, hello_frame);
    const Version chosen{1, std::min(their_max, kProtocolVersion.minor)};
    // The interface and a SHUTDOWN at cycle 0, in the chosen version.
    std::vector<std::byte> interface_frame;
    encode_any(vectors::canonical_frames()[2].message, FrameMeta{chosen, 1, 0}, interface_frame);
    encode_frame(Shutdown{0, ShutdownReason::kComplete}, FrameMeta{chosen, 2, 0}, shutdown_frame);
    std::vector<std::vector<std::byte>> sent;
    EXPECT_EQ(serve_script({hello_frame, interface_frame, shutdown_frame}, &sent), ErrorCode::kNone) << int(their_max);
    ASSERT_FALSE(sent.empty());
    const auto welcome = decode_frame<Welcome>(sent.front());
    EXPECT_EQ(welcome.version, chosen) << int(their_max);
    for (const auto& frame : sent) EXPECT_EQ(open_frame(frame).header.version_minor, chosen.minor);
  }
}

TEST(ProtocolHandshake, AnFdmSideOfThisVersionAcceptsTheChoiceOfAVersion10DemSide) {
  const auto welcome_frame = read_bytes(kVectors / "valid" / "02_welcome.bin");  // chooses 1.0
  Channel channel(std::make_unique<ScriptedTransport>(std::vector<std::vector<std::byte>>{welcome_frame}),
                  std::chrono::milliseconds(1000));
  Hello hello = std::get<Hello>(vectors::canonical_frames()[0].message);
  hello.min_version = kMinProtocolVersion;
  hello.max_version = kProtocolVersion;
  const Welcome welcome = initiate_handshake(channel, hello);
  EXPECT_EQ(welcome.version, (Version{1, 0}));
  EXPECT_EQ(channel.version(), (Version{1, 0}));
  EXPECT_TRUE(channel.negotiated());
}

TEST(ProtocolHandshake, TokensCompareEqualOnlyWhenIdentical) {
  EXPECT_TRUE(tokens_equal("3f9a1c2e", "3f9a1c2e"));
  EXPECT_FALSE(tokens_equal("3f9a1c2e", "3f9a1c2f"));
  EXPECT_FALSE(tokens_equal("3f9a1c2e", "3f9a1c2"));   // a prefix
  EXPECT_FALSE(tokens_equal("3f9a1c2", "3f9a1c2e"));
  EXPECT_FALSE(tokens_equal("", "x"));
  EXPECT_FALSE(tokens_equal(std::string("a\0", 2), "a"));  // a NUL byte is part of the token
}

TEST(ProtocolHandshake, ChannelAcceptsOnly64KiBBeforeTheHandshakeAndTheFullLimitAfter) {
  auto transport = std::make_unique<ScriptedTransport>(std::vector<std::vector<std::byte>>{});
  ScriptedTransport& t = *transport;
  Channel channel(std::move(transport), std::chrono::milliseconds(1000));
  EXPECT_EQ(t.max_payload(), kMaxHandshakePayloadBytes);
  mark_negotiated(channel, Version{1, 0});
  EXPECT_EQ(t.max_payload(), kMaxPayloadBytes);
}
