// The transport contract for MPI. ctest starts this program twice as one MPMD job
// (mpiexec -n 1 prog : -n 1 prog); rank 0 takes the listening side, rank 1 the connecting side. Every test
// opens its own transport pair (its own tag), and a side that waits does so with a time-out, so a failure on
// one rank makes the other fail too instead of hanging.
#include <gtest/gtest.h>
#include <mpi.h>

#include <chrono>
#include <thread>

#include "demfdm/protocol/mpi_transport.hpp"
#include "demfdm/protocol/protocol_error.hpp"
#include "demfdm/protocol/transport_factory.hpp"
#include "frame_builder.hpp"

namespace demfdm::protocol {
namespace {

using namespace std::chrono_literals;
using transport_test::make_frame;
using transport_test::make_header_only;
using Clock = std::chrono::steady_clock;

constexpr auto kSlack = 1000ms;  // generous: CI shares 2 cores with other test processes

int my_rank() { return ensure_mpi_initialized(); }

std::unique_ptr<MpiTransport> open_side(const TransportOptions& options = {}) {
  std::unique_ptr<Transport> t;
  if (my_rank() == 0) {
    auto listener = listen_on(Address::parse("mpi://"), options);
    t = listener->accept(5s);
  } else {
    t = connect_to(Address::parse("mpi://"), 5s, options);
  }
  return std::unique_ptr<MpiTransport>(dynamic_cast<MpiTransport*>(t.release()));
}

ErrorCode receive_error(Transport& t, std::vector<std::byte>& buffer, std::chrono::milliseconds timeout) {
  try {
    t.receive_frame(buffer, timeout);
  } catch (const ProtocolError& e) {
    return e.code();
  }
  return ErrorCode::kNone;
}

// Raw message on the transport's tag, for frames no correct sender produces.
void send_raw(const MpiTransport& t, std::span<const std::byte> bytes) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, t.peer_rank(), t.tag(), MPI_COMM_WORLD);
}

TEST(MpiContract, WorldHasTwoRanksAndThePeerIsTheOther) {
  const int rank = my_rank();  // initialises MPI, as the first mpi:// address does
  int size = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_EQ(size, 2) << "run as: mpiexec -n 1 prog : -n 1 prog";
  auto t = open_side();
  EXPECT_EQ(t->peer_rank(), 1 - rank);
  EXPECT_EQ(t->describe(), Address::mpi(1 - rank).to_string());
}

TEST(MpiContract, FramesOfEverySizeArriveByteExactAndInOrder) {
  auto t = open_side();
  const std::vector<std::uint32_t> sizes = {0, 1, 1u << 20, 3, 0, 65536};
  std::vector<std::byte> received;
  for (int direction = 0; direction < 2; ++direction) {
    const bool sending = my_rank() == direction;
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      const auto frame = make_frame(sizes[i], static_cast<std::uint32_t>(10 * direction + i));
      if (sending) {
        t->send_frame(frame);
      } else {
        t->receive_frame(received, 10s);
        ASSERT_EQ(received.size(), frame.size()) << "frame " << i;
        EXPECT_TRUE(received == frame) << "frame " << i << " differs";
      }
    }
  }
}

TEST(MpiContract, TimeoutFiresWhenThePeerIsSilentAndLeavesTheTransportUsable) {
  auto t = open_side();
  std::vector<std::byte> received;
  const auto done = make_frame(4, 77);
  if (my_rank() == 1) {
    const auto start = Clock::now();
    EXPECT_EQ(receive_error(*t, received, 300ms), ErrorCode::kTimeout);
    const auto elapsed = Clock::now() - start;
    EXPECT_GE(elapsed, 300ms);
    EXPECT_LT(elapsed, 300ms + kSlack);
    t->send_frame(done);
    t->receive_frame(received, 10s);
  } else {
    // Silent until the peer's time-out has fired, then answers.
    t->receive_frame(received, 10s);
    t->send_frame(received);
  }
  EXPECT_TRUE(received == done);
}

TEST(MpiContract, PeerClosingGivesPeerClosed) {
  auto t = open_side();
  const auto frame = make_frame(300, 6);
  if (my_rank() == 0) {
    t->send_frame(frame);
    t->close();
    t->close();  // idempotent
    EXPECT_THROW(t->send_frame(frame), ProtocolError);
  } else {
    std::vector<std::byte> received;
    t->receive_frame(received, 5s);
    EXPECT_TRUE(received == frame);
    EXPECT_EQ(receive_error(*t, received, 5s), ErrorCode::kPeerClosed);
    EXPECT_EQ(receive_error(*t, received, 5s), ErrorCode::kPeerClosed);
  }
}

TEST(MpiContract, MessageShorterThanAHeaderGivesTruncated) {
  auto t = open_side();
  if (my_rank() == 0) {
    const auto frame = make_frame(0, 1);
    send_raw(*t, std::span(frame).first(20));
  } else {
    std::vector<std::byte> received;
    EXPECT_EQ(receive_error(*t, received, 5s), ErrorCode::kTruncated);
  }
}

TEST(MpiContract, MessageShorterThanItsDeclaredPayloadGivesTruncated) {
  auto t = open_side();
  if (my_rank() == 0) {
    const auto frame = make_frame(1000, 1);
    send_raw(*t, std::span(frame).first(kHeaderBytes + 500));
  } else {
    std::vector<std::byte> received;
    EXPECT_EQ(receive_error(*t, received, 5s), ErrorCode::kTruncated);
  }
}

TEST(MpiContract, MessageLongerThanItsDeclaredPayloadIsMalformed) {
  auto t = open_side();
  if (my_rank() == 0) {
    auto frame = make_frame(100, 1);
    frame.resize(frame.size() + 8);
    send_raw(*t, frame);
  } else {
    std::vector<std::byte> received;
    EXPECT_EQ(receive_error(*t, received, 5s), ErrorCode::kMalformed);
  }
}

TEST(MpiContract, DeclaredPayloadOverTheLimitIsRejected) {
  auto t = open_side();
  if (my_rank() == 0) {
    send_raw(*t, make_header_only(kMaxPayloadBytes + 1));
  } else {
    std::vector<std::byte> received;
    EXPECT_EQ(receive_error(*t, received, 5s), ErrorCode::kFrameTooLarge);
  }
}

TEST(MpiContract, MessageOverTheLimitIsRejectedBeforeAllocating) {
  TransportOptions options;
  options.max_payload = 1024;
  auto t = open_side(options);
  if (my_rank() == 0) {
    t->send_frame(make_frame(1024, 1));
    t->send_frame(make_frame(2048, 2));
  } else {
    std::vector<std::byte> received;
    t->receive_frame(received, 5s);
    EXPECT_EQ(received.size(), kHeaderBytes + 1024);
    std::vector<std::byte> fresh;
    EXPECT_EQ(receive_error(*t, fresh, 5s), ErrorCode::kFrameTooLarge);
    EXPECT_EQ(fresh.capacity(), 0u);
  }
}

TEST(MpiContract, BadMagicIsRejected) {
  auto t = open_side();
  if (my_rank() == 0) {
    auto frame = make_frame(16, 1);
    frame[0] = std::byte{'X'};
    t->send_frame(frame);
  } else {
    std::vector<std::byte> received;
    EXPECT_EQ(receive_error(*t, received, 5s), ErrorCode::kBadMagic);
  }
}

TEST(MpiContract, EarlierTransportsDoNotLeakIntoLaterOnes) {
  auto first = open_side();
  if (my_rank() == 0) first->send_frame(make_frame(10, 1));  // never read
  first->close();
  auto second = open_side();
  EXPECT_NE(second->tag(), first->tag());
  const auto frame = make_frame(20, 2);
  if (my_rank() == 0) {
    second->send_frame(frame);
  } else {
    std::vector<std::byte> received;
    second->receive_frame(received, 5s);
    EXPECT_TRUE(received == frame);
  }
}

TEST(MpiContract, RanksThatDoNotFitTheWorldAreUsageErrors) {
  EXPECT_THROW((void)connect_to(Address::mpi(7), 1s), AddressError);
  EXPECT_THROW((void)connect_to(Address::mpi(my_rank()), 1s), AddressError);
  EXPECT_THROW((void)open_mpi_transport(Address::parse("tcp://127.0.0.1:1")), AddressError);
}

// Run without a launcher (ctest starts it alone): MPI comes up as a world of one rank.
TEST(MpiOutsideLauncher, OtherRankAddressIsAUsageErrorNamingTheLauncher) {
  int size = 0;
  (void)my_rank();
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  ASSERT_EQ(size, 1) << "this test is meant to run without mpiexec";
  try {
    (void)connect_to(Address::parse("mpi://"), 1s);
    FAIL() << "mpi:// accepted in a world of one rank";
  } catch (const AddressError& e) {
    EXPECT_NE(std::string(e.what()).find("mpirun -np 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)connect_to(Address::parse("mpi://0"), 1s), AddressError);
}

}  // namespace
}  // namespace demfdm::protocol
