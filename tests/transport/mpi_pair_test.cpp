// The MPI transport on the two-rank communicators of a sweep (open_mpi_pair_transport). ctest starts this
// program as one job of 4 ranks; MPI_Comm_split makes the pairs (0, 1) and (2, 3), as demfdm_sweep does.
// Every wait has a time-out, so a failure on one rank makes the others fail too instead of hanging.
#include <gtest/gtest.h>
#include <mpi.h>

#include <chrono>

#include "demfdm/protocol/address.hpp"
#include "demfdm/protocol/mpi_transport.hpp"
#include "demfdm/protocol/protocol_error.hpp"
#include "frame_builder.hpp"

namespace demfdm::protocol {
namespace {

using namespace std::chrono_literals;
using transport_test::make_frame;

// One pair communicator for the whole program, as in demfdm_sweep: never freed while messages a test left
// unread (close notices) may still be queued on it.
struct Pair {
  MPI_Comm comm = MPI_COMM_NULL;
  int world_rank = 0;
  int rank = 0;  // in the pair
};

const Pair& the_pair() {
  static const Pair pair = [] {
    Pair p;
    p.world_rank = ensure_mpi_initialized();
    MPI_Comm_split(MPI_COMM_WORLD, p.world_rank / 2, p.world_rank % 2, &p.comm);
    MPI_Comm_rank(p.comm, &p.rank);
    return p;
  }();
  return pair;
}

TEST(MpiPair, WorldOfFourMakesTwoPairs) {
  const Pair& pair = the_pair();
  int world = 0, size = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &world);
  MPI_Comm_size(pair.comm, &size);
  ASSERT_EQ(world, 4) << "run as: mpiexec -n 4 prog";
  EXPECT_EQ(size, 2);
  EXPECT_EQ(pair.rank, pair.world_rank % 2);
}

TEST(MpiPair, EachRankHearsOnlyItsPartner) {
  // Both pairs use session 0, so the same tag: the communicators alone keep them apart.
  const Pair& pair = the_pair();
  auto t = open_mpi_pair_transport(pair.comm, 0);
  EXPECT_EQ(t->peer_rank(), 1 - pair.rank);
  const auto mine = make_frame(64, static_cast<std::uint32_t>(pair.world_rank));
  const auto partners = make_frame(64, static_cast<std::uint32_t>(pair.world_rank ^ 1));
  std::vector<std::byte> received;
  for (int turn = 0; turn < 2; ++turn) {
    if (pair.rank == turn) {
      t->send_frame(mine);
    } else {
      t->receive_frame(received, 10s);
      EXPECT_TRUE(received == partners) << "rank " << pair.world_rank << " got a frame not from its partner";
    }
  }
}

TEST(MpiPair, AnEarlierSessionsFramesDoNotReachALaterOne) {
  // A variant that ended early leaves a frame unread on session 1; session 2 starts clean.
  const Pair& pair = the_pair();
  auto first = open_mpi_pair_transport(pair.comm, 1);
  if (pair.rank == 0) first->send_frame(make_frame(16, 111));
  auto second = open_mpi_pair_transport(pair.comm, 2);
  EXPECT_NE(first->tag(), second->tag());
  std::vector<std::byte> received;
  if (pair.rank == 0) {
    second->send_frame(make_frame(16, 222));
  } else {
    second->receive_frame(received, 10s);
    EXPECT_TRUE(received == make_frame(16, 222));
  }
  MPI_Barrier(pair.comm);
  // The leftover is still on the first session's tag, where nobody reads it: take it off so later tests
  // start with an empty queue.
  if (pair.rank == 1) {
    first->receive_frame(received, 10s);
    EXPECT_TRUE(received == make_frame(16, 111));
  }
}

TEST(MpiPair, RefusesACommunicatorThatIsNotAPair) {
  ensure_mpi_initialized();
  EXPECT_THROW(open_mpi_pair_transport(MPI_COMM_WORLD, 0), AddressError);
  const Pair& pair = the_pair();
  EXPECT_THROW(open_mpi_pair_transport(pair.comm, -1), ProtocolError);
}

}  // namespace
}  // namespace demfdm::protocol
