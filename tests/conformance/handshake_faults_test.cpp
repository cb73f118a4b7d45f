// Fault injection on the handshake (issue 13, Why 8 and 9; SPEC.md 1.2 section 4): token files that must be
// refused at start-up, stray connections that must not end a run, and a pre-handshake header that must not
// make the listener allocate. The sides under test are the mocks, which share the servers' session code.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "demfdm/core/exit_codes.hpp"
#include "demfdm/protocol/byte_order.hpp"
#include "demfdm/protocol/channel.hpp"
#include "demfdm/protocol/transport_factory.hpp"
#include "peer_process.hpp"

namespace fs = std::filesystem;
using namespace demfdm;
using namespace demfdm::protocol;
using namespace std::chrono_literals;

namespace {

// A scratch folder per test, with a token file of the given mode.
class HandshakeFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / fmt::format("demfdm_handshake_faults_{}", ::getpid());
    fs::create_directories(dir_);
    token_ = (dir_ / "session.token").string();
    write_token("handshake-fault-token\n", 0600);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void write_token(const std::string& text, fs::perms mode_bits) {
    std::ofstream(token_) << text;
    fs::permissions(token_, mode_bits);
  }
  void write_token(const std::string& text, int mode) { write_token(text, static_cast<fs::perms>(mode)); }
  std::string socket_address() const { return "unix://" + (dir_ / "listen.sock").string(); }
  std::vector<std::string> listen_args(const std::string& token_file, double io_timeout) const {
    return {"--listen", socket_address(), "--token-file", token_file, "--io-timeout", fmt::format("{}", io_timeout)};
  }

  fs::path dir_;
  std::string token_;
};

const std::string kMockDem = DEMFDM_MOCK_DEM;
const std::string kMockFdm = DEMFDM_MOCK_FDM;

// The largest resident set of all children reaped so far, in KiB (Linux: ru_maxrss of RUSAGE_CHILDREN).
long children_max_rss_kib() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return usage.ru_maxrss;
}

// Starts the side with a bad token file and expects exit 2 with a message naming the file.
void expect_refused_at_start(const std::string& side, const std::vector<std::string>& args, const std::string& file,
                             const std::string& why) {
  conformance::PeerProcess peer(side, args);
  const auto e = peer.wait(20s);
  ASSERT_TRUE(e.exited) << side;
  EXPECT_EQ(e.code, kExitUsageError) << e.stderr_text;
  EXPECT_NE(e.stderr_text.find("error:"), std::string::npos) << e.stderr_text;
  if (!file.empty()) {
    EXPECT_NE(e.stderr_text.find(file), std::string::npos) << e.stderr_text;
  }
  EXPECT_NE(e.stderr_text.find(why), std::string::npos) << e.stderr_text;
}

}  // namespace

TEST_F(HandshakeFaults, DirectoryAsTokenFileIsRefusedAtStartUp) {
  for (const auto& side : {kMockDem, kMockFdm}) {
    expect_refused_at_start(side, listen_args(dir_.string(), 2), dir_.string(), "not a regular file");
  }
}

TEST_F(HandshakeFaults, TokenFileOthersMayReadIsRefusedAtStartUpNamingItsMode) {
  write_token("handshake-fault-token\n", 0644);
  for (const auto& side : {kMockDem, kMockFdm}) expect_refused_at_start(side, listen_args(token_, 2), token_, "0644");
  write_token("handshake-fault-token\n", 0640);
  expect_refused_at_start(kMockDem, listen_args(token_, 2), token_, "0640");
}

TEST_F(HandshakeFaults, EmptyTokenAndMissingTokenFileAreRefusedAtStartUp) {
  write_token(" \t\n", 0600);
  for (const auto& side : {kMockDem, kMockFdm}) expect_refused_at_start(side, listen_args(token_, 2), token_, "no token");
  expect_refused_at_start(kMockDem, {"--listen", socket_address(), "--io-timeout", "2"}, "", "--token-file");
}

TEST_F(HandshakeFaults, SilentOrGarbledFirstConnectionsDoNotEndTheRun) {
  // Two local processes connect before the real peer: one stays silent, one sends bytes that are no frame.
  // The listener drops both (the silent one after its handshake deadline, min(io-timeout, 5 s)) and the run
  // with the real peer completes.
  conformance::PeerProcess dem(kMockDem, listen_args(token_, 8));
  auto silent = connect_to(Address::parse(socket_address()), 10s);
  auto garbled = connect_to(Address::parse(socket_address()), 10s);
  const std::string http = "GET / HTTP/1.0\r\n\r\n.............";  // 32 bytes and more, no DMFD magic
  garbled->send_frame(std::as_bytes(std::span(http.data(), http.size())));
  conformance::PeerProcess fdm(kMockFdm, {"--connect", socket_address(), "--token-file", token_, "--io-timeout", "20"});
  const auto fdm_exit = fdm.wait(120s);
  const auto dem_exit = dem.wait(30s);
  ASSERT_TRUE(dem_exit.exited && fdm_exit.exited);
  EXPECT_EQ(fdm_exit.code, kExitSuccess) << fdm_exit.stderr_text;
  EXPECT_EQ(dem_exit.code, kExitSuccess) << dem_exit.stderr_text;
  EXPECT_NE(dem_exit.stderr_text.find("failed the handshake"), std::string::npos) << dem_exit.stderr_text;
  // The silent connection was told (ERROR timeout) and closed by the listener.
  Channel told(std::move(silent), 1s);
  try {
    (void)told.receive();
    ADD_FAILURE() << "the silent connection got a regular frame";
  } catch (const PeerReportedError& e) {
    EXPECT_EQ(e.peer_code(), ErrorCode::kTimeout) << e.what();
  }
  std::vector<std::byte> frame;
  EXPECT_THROW(told.transport().receive_frame(frame, 1s), ProtocolError);
}

TEST_F(HandshakeFaults, ListenerGivesUpAtItsDeadlineNamingTheRefusedConnection) {
  conformance::PeerProcess dem(kMockDem, listen_args(token_, 1.5));
  auto stray = connect_to(Address::parse(socket_address()), 10s);
  const auto t0 = std::chrono::steady_clock::now();
  const auto e = dem.wait(30s);
  const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(e.exited);
  EXPECT_EQ(e.code, kExitProtocolError) << e.stderr_text;
  EXPECT_NE(e.stderr_text.find("no peer completed the handshake"), std::string::npos) << e.stderr_text;
  EXPECT_LT(waited, 10.0);
}

TEST_F(HandshakeFaults, OversizedHeaderBeforeTheHandshakeIsRefusedWithoutAllocating) {
  // A HELLO header declaring 16 MiB (within the session limit, over the 64 KiB limit before the handshake)
  // must be refused from its 32 bytes. Resident memory of the listener is compared with a run that is refused
  // for a bad magic: before 1.2 the 16 MiB buffer was allocated and zeroed (about 17 MB more).
  auto run_with_header = [&](std::vector<std::byte> header, ErrorCode expected) {
    conformance::PeerProcess dem(kMockDem, listen_args(token_, 1.5));
    Channel channel(connect_to(Address::parse(socket_address()), 10s), 5s);
    channel.send_raw(header);
    try {
      (void)channel.receive();
      ADD_FAILURE() << "the listener answered a bad header with a regular frame";
    } catch (const PeerReportedError& e) {
      EXPECT_EQ(e.peer_code(), expected) << e.what();
    } catch (const ProtocolError& e) {
      ADD_FAILURE() << "expected ERROR " << error_code_name(expected) << ", got " << e.what();
    }
    const auto e = dem.wait(30s);
    ASSERT_TRUE(e.exited);
    EXPECT_EQ(e.code, kExitProtocolError) << e.stderr_text;
  };
  std::vector<std::byte> bad_magic(kHeaderBytes, std::byte{'X'});
  run_with_header(bad_magic, ErrorCode::kBadMagic);
  const long baseline_kib = children_max_rss_kib();

  std::vector<std::byte> hello(kHeaderBytes);
  FrameHeader h;
  h.version_major = 1;
  h.message_type = static_cast<std::uint16_t>(MessageType::kHello);
  h.payload_length = kMaxPayloadBytes;
  encode_frame_header(h, std::span<std::byte, kHeaderBytes>(hello.data(), kHeaderBytes));
  run_with_header(hello, ErrorCode::kFrameTooLarge);
  const long after_kib = children_max_rss_kib();
  EXPECT_LT(after_kib - baseline_kib, 4 * 1024) << "listener peak " << after_kib << " KiB, baseline " << baseline_kib;
}
