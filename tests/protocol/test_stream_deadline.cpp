// The stream transport waits in a blocking recv bounded by SO_RCVTIMEO (stream_transport.cpp). That timeout is
// per call, the caller's is per frame: these tests pin that a frame arriving in pieces still ends at the
// caller's deadline, neither a whole timeout after the last piece nor before the deadline, over TCP and Unix.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "demfdm/protocol/codec.hpp"
#include "demfdm/protocol/protocol_error.hpp"
#include "demfdm/protocol/transport_factory.hpp"

using namespace demfdm::protocol;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

constexpr auto kTimeout = 400ms;
constexpr auto kPause = 250ms;  // before the next piece; a per-call timeout would end at kPause + kTimeout
constexpr auto kSlack = 1000ms;  // generous: CI shares 2 cores with other test processes

struct Pair {
  std::unique_ptr<Transport> sending;
  std::unique_ptr<Transport> receiving;
};

Pair open_pair(bool unix_socket) {
  static int counter = 0;
  const Address address =
      unix_socket ? Address::unix_socket((std::filesystem::temp_directory_path() /
                                          ("demfdm-deadline-" + std::to_string(::getpid()) + "-" +
                                           std::to_string(counter++) + ".sock"))
                                             .string())
                  : Address::parse("tcp://127.0.0.1:0");
  auto listener = listen_on(address);
  Pair pair;
  pair.sending = connect_to(listener->bound_address(), 5s);
  pair.receiving = listener->accept(5s);
  return pair;
}

std::vector<std::byte> cycle_frame() {
  CycleVelocities v;
  v.cycle = 3;
  v.time_step = 1e-4;
  v.vx.assign(50, 1.0);
  v.vy.assign(50, -1.0);
  std::vector<std::byte> frame;
  encode_frame(v, FrameMeta{}, frame);
  return frame;
}

// Receives with kTimeout while `pieces` go out kPause apart; returns the error code and the time taken.
std::pair<ErrorCode, Clock::duration> receive_pieces(Pair& pair, const std::vector<std::span<const std::byte>>& pieces,
                                                     bool pause_first) {
  std::thread sender([&] {
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      if (i > 0 || pause_first) std::this_thread::sleep_for(kPause);
      pair.sending->send_frame(pieces[i]);
    }
  });
  std::vector<std::byte> received;
  const auto start = Clock::now();
  ErrorCode code = ErrorCode::kNone;
  try {
    pair.receiving->receive_frame(received, kTimeout);
  } catch (const ProtocolError& e) {
    code = e.code();
  }
  const auto elapsed = Clock::now() - start;
  sender.join();
  return {code, elapsed};
}

class StreamDeadline : public ::testing::TestWithParam<bool> {};

}  // namespace

TEST_P(StreamDeadline, PartOfAHeaderThenSilenceEndsAtTheDeadline) {
  auto pair = open_pair(GetParam());
  const auto frame = cycle_frame();
  const auto [code, elapsed] = receive_pieces(pair, {std::span(frame).first(10)}, true);
  EXPECT_EQ(code, ErrorCode::kTimeout);
  EXPECT_GE(elapsed, kTimeout);
  EXPECT_LT(elapsed, kTimeout + kSlack);
}

TEST_P(StreamDeadline, PayloadInPiecesThenSilenceEndsAtTheDeadline) {
  auto pair = open_pair(GetParam());
  const auto frame = cycle_frame();
  const auto [code, elapsed] =
      receive_pieces(pair, {std::span(frame).first(kHeaderBytes + 10), std::span(frame).subspan(kHeaderBytes + 10, 10)},
                     false);
  EXPECT_EQ(code, ErrorCode::kTimeout);
  EXPECT_GE(elapsed, kTimeout);
  EXPECT_LT(elapsed, kTimeout + kSlack);
}

TEST_P(StreamDeadline, FrameInPiecesWithinTheDeadlineArrivesWhole) {
  auto pair = open_pair(GetParam());
  const auto frame = cycle_frame();
  std::thread sender([&] {
    for (const auto& [at, n] : {std::pair<std::size_t, std::size_t>{0, 7}, {7, 40}, {47, frame.size() - 47}}) {
      pair.sending->send_frame(std::span(frame).subspan(at, n));
      std::this_thread::sleep_for(30ms);
    }
  });
  std::vector<std::byte> received;
  pair.receiving->receive_frame(received, 5s);
  sender.join();
  EXPECT_TRUE(received == frame);
  // And it decodes: the bytes are the frame's, in order.
  EXPECT_EQ(decode_frame<CycleVelocities>(received).vx.size(), 50u);
}

INSTANTIATE_TEST_SUITE_P(TcpAndUnix, StreamDeadline, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? std::string("Unix") : std::string("Tcp"); });
