// The per-frame path allocates nothing once warmed up. This executable replaces the global operator new
// with a per-thread counter, so each side of a round trip counts only its own allocations.
#include <gtest/gtest.h>

#include <cstdlib>
#include <future>
#include <new>

#include "demfdm/protocol/transport_factory.hpp"
#include "frame_builder.hpp"
#include "transport_kinds.hpp"

namespace {
thread_local std::size_t allocations_on_this_thread = 0;
}

void* operator new(std::size_t size) {
  ++allocations_on_this_thread;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace demfdm::protocol {
namespace {

using namespace std::chrono_literals;
using transport_test::make_frame;
using transport_test::open_pair;

constexpr int kWarmUpRounds = 5;
constexpr int kMeasuredRounds = 200;

template <typename Kind>
void expect_round_trips_do_not_allocate() {
  auto pair = open_pair<Kind>();
  // The sizes of a 400-node cycle: velocities out, forces back.
  const auto request = make_frame(400 * 16, 1);
  const auto reply = make_frame(399 * 24 + 64, 2);
  auto peer = std::async(std::launch::async, [&] {
    std::vector<std::byte> buffer;
    std::size_t before = 0;
    for (int round = 0; round < kWarmUpRounds + kMeasuredRounds; ++round) {
      if (round == kWarmUpRounds) before = allocations_on_this_thread;
      pair.listening->receive_frame(buffer, 5s);
      pair.listening->send_frame(reply);
    }
    return allocations_on_this_thread - before;
  });
  std::vector<std::byte> buffer;
  std::size_t before = 0;
  for (int round = 0; round < kWarmUpRounds + kMeasuredRounds; ++round) {
    if (round == kWarmUpRounds) before = allocations_on_this_thread;
    pair.connecting->send_frame(request);
    pair.connecting->receive_frame(buffer, 5s);
  }
  const std::size_t ours = allocations_on_this_thread - before;
  EXPECT_EQ(ours, 0u) << "allocations on the connecting side over " << kMeasuredRounds << " round trips";
  EXPECT_EQ(peer.get(), 0u) << "allocations on the listening side over " << kMeasuredRounds << " round trips";
  EXPECT_TRUE(buffer == reply);
}

TEST(SteadyState, TcpRoundTripsDoNotAllocate) { expect_round_trips_do_not_allocate<transport_test::TcpKind>(); }

TEST(SteadyState, UnixRoundTripsDoNotAllocate) { expect_round_trips_do_not_allocate<transport_test::UnixKind>(); }

TEST(SteadyState, CounterSeesAllocations) {
  // The check above could not fail if the replacement operator new were not in use.
  const std::size_t before = allocations_on_this_thread;
  static std::vector<int>* volatile escaped = nullptr;  // volatile: the compiler may not elide the pair
  escaped = new std::vector<int>(100);
  delete escaped;
  EXPECT_GE(allocations_on_this_thread - before, 2u);
}

}  // namespace
}  // namespace demfdm::protocol
