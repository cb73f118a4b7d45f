// The transport contract, checked for every stream transport (TCP and Unix domain sockets) by one typed
// suite; the MPI transport runs the same checks under mpirun in mpi_contract_test.cpp.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <mpi.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <future>
#include <thread>

#include "demfdm/protocol/protocol_error.hpp"
#include "demfdm/protocol/stream_transport.hpp"
#include "demfdm/protocol/transport_factory.hpp"
#include "frame_builder.hpp"
#include "transport_kinds.hpp"

namespace demfdm::protocol {
namespace {

using namespace std::chrono_literals;
using transport_test::make_frame;
using transport_test::make_header_only;
using transport_test::open_pair;
using transport_test::TcpKind;
using transport_test::UnixKind;
using Clock = std::chrono::steady_clock;

// Scheduling slack allowed on a loaded 2-core machine on top of a time-out.
constexpr auto kSlack = 1000ms;  // generous: CI shares 2 cores with other test processes

ErrorCode receive_error(Transport& t, std::vector<std::byte>& buffer, std::chrono::milliseconds timeout) {
  try {
    t.receive_frame(buffer, timeout);
  } catch (const ProtocolError& e) {
    return e.code();
  }
  return ErrorCode::kNone;
}

ErrorCode send_error(Transport& t, std::span<const std::byte> bytes) {
  try {
    t.send_frame(bytes);
  } catch (const ProtocolError& e) {
    return e.code();
  }
  return ErrorCode::kNone;
}

std::chrono::milliseconds since(Clock::time_point start) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
}

template <typename Kind>
class StreamContract : public ::testing::Test {};

using StreamKinds = ::testing::Types<TcpKind, UnixKind>;
TYPED_TEST_SUITE(StreamContract, StreamKinds);

TYPED_TEST(StreamContract, FramesOfEverySizeArriveByteExactAndInOrder) {
  auto pair = open_pair<TypeParam>();
  const std::vector<std::uint32_t> sizes = {0, 1, 1u << 20, 3, 0, 65536, kHeaderBytes};
  std::vector<std::vector<std::byte>> frames;
  for (std::size_t i = 0; i < sizes.size(); ++i) frames.push_back(make_frame(sizes[i], static_cast<std::uint32_t>(i)));
  auto sender = std::async(std::launch::async, [&] {
    for (const auto& f : frames) pair.connecting->send_frame(f);
  });
  std::vector<std::byte> received;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    pair.listening->receive_frame(received, 10s);
    ASSERT_EQ(received.size(), frames[i].size()) << "frame " << i;
    EXPECT_TRUE(received == frames[i]) << "frame " << i << " differs";
  }
  sender.get();
}

TYPED_TEST(StreamContract, FramesFlowBothWaysInTurn) {
  auto pair = open_pair<TypeParam>();
  std::vector<std::byte> received;
  for (std::uint32_t round = 0; round < 20; ++round) {
    const auto request = make_frame(round * 397, round);
    const auto reply = make_frame(round * 601 + 24, 1000 + round);
    pair.connecting->send_frame(request);
    pair.listening->receive_frame(received, 5s);
    ASSERT_TRUE(received == request) << "round " << round;
    pair.listening->send_frame(reply);
    pair.connecting->receive_frame(received, 5s);
    ASSERT_TRUE(received == reply) << "round " << round;
  }
}

TYPED_TEST(StreamContract, ReceiveReusesTheBufferOfTheLastFrame) {
  auto pair = open_pair<TypeParam>();
  std::vector<std::byte> received;
  pair.connecting->send_frame(make_frame(5000, 1));
  pair.listening->receive_frame(received, 5s);
  const std::byte* storage = received.data();
  pair.connecting->send_frame(make_frame(5000, 2));
  pair.connecting->send_frame(make_frame(100, 3));
  pair.listening->receive_frame(received, 5s);
  EXPECT_EQ(received.data(), storage);
  pair.listening->receive_frame(received, 5s);
  EXPECT_EQ(received.data(), storage);
  EXPECT_TRUE(received == make_frame(100, 3));
}

TYPED_TEST(StreamContract, BackToBackFramesAreSplitAtTheirBoundaries) {
  auto pair = open_pair<TypeParam>();
  // Sent in one write, so a read sized for one frame finds the next ones right behind it.
  std::vector<std::vector<std::byte>> frames;
  std::vector<std::byte> burst;
  for (std::uint32_t i = 0; i < 12; ++i) {
    frames.push_back(make_frame(i % 3 == 2 ? 40 : 100, i));
    burst.insert(burst.end(), frames.back().begin(), frames.back().end());
  }
  std::vector<std::byte> received;
  pair.connecting->send_frame(make_frame(100, 99));
  pair.listening->receive_frame(received, 5s);  // the buffer now expects frames of 100
  pair.connecting->send_frame(burst);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    pair.listening->receive_frame(received, 5s);
    EXPECT_TRUE(received == frames[i]) << "frame " << i;
  }
  EXPECT_EQ(receive_error(*pair.listening, received, 50ms), ErrorCode::kTimeout);
}

TYPED_TEST(StreamContract, TimeoutFiresWhenThePeerIsSilentAndLeavesTheTransportUsable) {
  auto pair = open_pair<TypeParam>();
  std::vector<std::byte> received;
  const auto start = Clock::now();
  EXPECT_EQ(receive_error(*pair.listening, received, 300ms), ErrorCode::kTimeout);
  const auto elapsed = since(start);
  EXPECT_GE(elapsed, 300ms);
  EXPECT_LT(elapsed, 300ms + kSlack);
  const auto frame = make_frame(77, 9);
  pair.connecting->send_frame(frame);
  pair.listening->receive_frame(received, 5s);
  EXPECT_TRUE(received == frame);
}

TYPED_TEST(StreamContract, TimeoutInTheMiddleOfAFrameEndsReception) {
  auto pair = open_pair<TypeParam>();
  const auto frame = make_frame(100, 4);
  pair.connecting->send_frame(std::span(frame).first(kHeaderBytes + 10));
  std::vector<std::byte> received;
  const auto start = Clock::now();
  EXPECT_EQ(receive_error(*pair.listening, received, 200ms), ErrorCode::kTimeout);
  EXPECT_LT(since(start), 200ms + kSlack);
  // The rest arrives, but the stream has lost its framing: the failure repeats instead of a misread.
  pair.connecting->send_frame(std::span(frame).subspan(kHeaderBytes + 10));
  EXPECT_EQ(receive_error(*pair.listening, received, 200ms), ErrorCode::kTimeout);
  // Sending still works (so an ERROR frame can go out).
  pair.listening->send_frame(make_frame(8, 5));
  pair.connecting->receive_frame(received, 5s);
  EXPECT_TRUE(received == make_frame(8, 5));
}

TYPED_TEST(StreamContract, PeerClosingAtAFrameBoundaryGivesPeerClosed) {
  auto pair = open_pair<TypeParam>();
  const auto frame = make_frame(300, 6);
  pair.connecting->send_frame(frame);
  pair.connecting->close();
  std::vector<std::byte> received;
  pair.listening->receive_frame(received, 5s);
  EXPECT_TRUE(received == frame);
  EXPECT_EQ(receive_error(*pair.listening, received, 5s), ErrorCode::kPeerClosed);
  EXPECT_EQ(receive_error(*pair.listening, received, 5s), ErrorCode::kPeerClosed);
}

TYPED_TEST(StreamContract, PeerClosingInsideTheHeaderGivesTruncated) {
  auto pair = open_pair<TypeParam>();
  const auto frame = make_frame(300, 7);
  pair.connecting->send_frame(std::span(frame).first(20));
  pair.connecting->close();
  std::vector<std::byte> received;
  EXPECT_EQ(receive_error(*pair.listening, received, 5s), ErrorCode::kTruncated);
}

TYPED_TEST(StreamContract, PeerClosingInsideThePayloadGivesTruncated) {
  auto pair = open_pair<TypeParam>();
  const auto frame = make_frame(1000, 8);
  pair.connecting->send_frame(std::span(frame).first(kHeaderBytes + 500));
  pair.connecting->close();
  std::vector<std::byte> received;
  EXPECT_EQ(receive_error(*pair.listening, received, 5s), ErrorCode::kTruncated);
}

TYPED_TEST(StreamContract, DeclaredPayloadOverTheLimitIsRejectedBeforeAnythingMoreIsRead) {
  auto pair = open_pair<TypeParam>();
  auto bytes = make_header_only(kMaxPayloadBytes + 1);
  bytes.resize(kHeaderBytes + 64, std::byte{0x5a});
  pair.connecting->send_frame(bytes);
  std::vector<std::byte> received;
  EXPECT_EQ(receive_error(*pair.listening, received, 5s), ErrorCode::kFrameTooLarge);
  EXPECT_LT(received.capacity(), 1024u) << "buffer grown for a rejected length";
  // The 64 bytes after the header are still unread in the socket.
  const int fd = dynamic_cast<StreamTransport&>(*pair.listening).native_handle();
  std::array<std::byte, 256> peek{};
  EXPECT_EQ(::recv(fd, peek.data(), peek.size(), MSG_PEEK | MSG_DONTWAIT), 64);
  // And the transport refuses to read on.
  EXPECT_EQ(receive_error(*pair.listening, received, 100ms), ErrorCode::kFrameTooLarge);
}

TYPED_TEST(StreamContract, ConfiguredPayloadLimitIsEnforced) {
  TransportOptions options;
  options.max_payload = 1000;
  auto pair = open_pair<TypeParam>(options);
  std::vector<std::byte> received;
  pair.connecting->send_frame(make_frame(1000, 1));
  pair.listening->receive_frame(received, 5s);
  EXPECT_EQ(received.size(), kHeaderBytes + 1000);
  pair.connecting->send_frame(make_frame(1001, 2));
  EXPECT_EQ(receive_error(*pair.listening, received, 5s), ErrorCode::kFrameTooLarge);
}

TYPED_TEST(StreamContract, BadMagicIsRejected) {
  auto pair = open_pair<TypeParam>();
  auto frame = make_frame(16, 1);
  frame[0] = std::byte{'X'};
  pair.connecting->send_frame(frame);
  std::vector<std::byte> received;
  EXPECT_EQ(receive_error(*pair.listening, received, 5s), ErrorCode::kBadMagic);
}

TYPED_TEST(StreamContract, NonZeroReservedFieldIsRejected) {
  auto pair = open_pair<TypeParam>();
  auto frame = make_frame(16, 1);
  frame[10] = std::byte{1};
  pair.connecting->send_frame(frame);
  std::vector<std::byte> received;
  EXPECT_EQ(receive_error(*pair.listening, received, 5s), ErrorCode::kMalformed);
}

TYPED_TEST(StreamContract, SendingToAClosedPeerGivesPeerClosed) {
  auto pair = open_pair<TypeParam>();
  pair.listening->close();
  // The first writes may still land in the socket buffer before the reset comes back.
  const auto frame = make_frame(65536, 1);
  ErrorCode code = ErrorCode::kNone;
  for (int i = 0; i < 200 && code == ErrorCode::kNone; ++i) code = send_error(*pair.connecting, frame);
  EXPECT_EQ(code, ErrorCode::kPeerClosed);
}

TYPED_TEST(StreamContract, SendTimesOutWhenThePeerStopsReading) {
  TransportOptions options;
  options.send_timeout = 300ms;
  auto pair = open_pair<TypeParam>(options);
  // Larger than any socket buffer here, and nobody reads.
  const auto frame = make_frame(kMaxPayloadBytes, 1);
  const auto start = Clock::now();
  EXPECT_EQ(send_error(*pair.connecting, frame), ErrorCode::kTimeout);
  EXPECT_GE(since(start), 300ms);
  EXPECT_LT(since(start), 300ms + kSlack);
}

TYPED_TEST(StreamContract, ConnectRetriesUntilALateListenerAppears) {
  const auto address = TypeParam::free_address();
  const auto start = Clock::now();
  auto connecting = std::async(std::launch::async, [&] { return connect_to(address, 5s); });
  std::this_thread::sleep_for(300ms);
  auto listener = listen_on(address);
  auto listening = listener->accept(5s);
  auto connected = connecting.get();
  EXPECT_GE(since(start), 300ms);
  const auto frame = make_frame(12, 3);
  connected->send_frame(frame);
  std::vector<std::byte> received;
  listening->receive_frame(received, 5s);
  EXPECT_TRUE(received == frame);
}

TYPED_TEST(StreamContract, ConnectTimesOutWithoutAListener) {
  const auto address = TypeParam::free_address();
  const auto start = Clock::now();
  try {
    (void)connect_to(address, 300ms);
    FAIL() << "connected to nobody";
  } catch (const ProtocolError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kTimeout);
    EXPECT_NE(std::string(e.what()).find(address.to_string()), std::string::npos) << e.what();
  }
  EXPECT_GE(since(start), 300ms);
  EXPECT_LT(since(start), 300ms + kSlack);
}

TYPED_TEST(StreamContract, AcceptTimesOutWithoutAPeer) {
  auto listener = listen_on(TypeParam::listen_address());
  const auto start = Clock::now();
  try {
    (void)listener->accept(200ms);
    FAIL() << "accepted nobody";
  } catch (const ProtocolError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kTimeout);
  }
  EXPECT_GE(since(start), 200ms);
  EXPECT_LT(since(start), 200ms + kSlack);
}

TYPED_TEST(StreamContract, ListenerTakesExactlyOnePeer) {
  auto listener = listen_on(TypeParam::listen_address());
  const auto address = listener->bound_address();
  auto first = connect_to(address, 5s);
  auto accepted = listener->accept(5s);
  try {
    (void)connect_to(address, 200ms);
    FAIL() << "a second peer was let in";
  } catch (const ProtocolError& e) {
    EXPECT_EQ(e.code(), ErrorCode::kTimeout);
  }
  EXPECT_THROW((void)listener->accept(100ms), ProtocolError);
}

TYPED_TEST(StreamContract, DescribeNamesTheRendezvousAddress) {
  auto listener = listen_on(TypeParam::listen_address());
  const auto address = listener->bound_address();
  auto connected = connect_to(address, 5s);
  auto accepted = listener->accept(5s);
  EXPECT_EQ(accepted->describe(), address.to_string());
  EXPECT_EQ(connected->describe(), address.to_string());
}

TYPED_TEST(StreamContract, UseAfterLocalCloseIsRefused) {
  auto pair = open_pair<TypeParam>();
  pair.connecting->close();
  pair.connecting->close();  // idempotent
  std::vector<std::byte> received;
  EXPECT_EQ(send_error(*pair.connecting, make_frame(1, 1)), ErrorCode::kInternal);
  EXPECT_EQ(receive_error(*pair.connecting, received, 10ms), ErrorCode::kInternal);
  EXPECT_EQ(dynamic_cast<StreamTransport&>(*pair.connecting).native_handle(), -1);
}

TYPED_TEST(StreamContract, NeverInitialisesMpi) {
  auto pair = open_pair<TypeParam>();
  std::vector<std::byte> received;
  pair.connecting->send_frame(make_frame(10, 1));
  pair.listening->receive_frame(received, 5s);
  int initialized = 1;
  MPI_Initialized(&initialized);
  EXPECT_EQ(initialized, 0);
}

}  // namespace
}  // namespace demfdm::protocol
