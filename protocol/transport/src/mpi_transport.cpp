#include "demfdm/protocol/mpi_transport.hpp"

#include <fmt/format.h>
#include <mpi.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <map>
#include <mutex>
#include <thread>

#include "demfdm/protocol/frame_header.hpp"

namespace demfdm::protocol {

using Clock = std::chrono::steady_clock;

namespace {

// Tags of the transports to one peer: kTagBase, kTagBase + 1, ... (MPI guarantees tags up to at least 32767).
constexpr int kTagBase = 0x4000;

long long to_ms(std::chrono::milliseconds d) { return static_cast<long long>(d.count()); }

void finalize_mpi_at_exit() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

// Waiting without a blocking MPI call. For the first millisecond the caller polls without pause: a reply
// on its way arrives within that, and a message above the eager limit needs the sender to keep calling
// into MPI (MPI_Test) to move on, so sleeping (or yielding the CPU to another process) there would add
// to every cycle. After that, sleeps doubling from 10 us to 100 us, so a silent peer costs little CPU
// and a time-out fires within a fraction of a millisecond of its deadline.
class PollPause {
 public:
  void wait(Clock::time_point deadline) {
    const auto now = Clock::now();
    if (now >= deadline) return;
    if (now - start_ < std::chrono::milliseconds(1)) return;
    std::this_thread::sleep_for(std::min<Clock::duration>(pause_, deadline - now));
    pause_ = std::min(pause_ * 2, std::chrono::microseconds(100));
  }

 private:
  Clock::time_point start_ = Clock::now();
  std::chrono::microseconds pause_{10};
};

bool mpi_finalized() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  return finalized != 0;
}

}  // namespace

int ensure_mpi_initialized() {
  static std::once_flag once;
  std::call_once(once, [] {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (initialized) return;
    if (mpi_finalized()) throw ProtocolError(ErrorCode::kInternal, "MPI was already finalised in this process");
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
    std::atexit(finalize_mpi_at_exit);
  });
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

std::unique_ptr<MpiTransport> open_mpi_transport(const Address& address, const TransportOptions& options) {
  if (address.kind() != TransportKind::kMpi) {
    throw AddressError(fmt::format("\"{}\" is not an MPI address (mpi:// or mpi://RANK)", address.to_string()));
  }
  const int rank = ensure_mpi_initialized();
  int size = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int peer = 0;
  if (!address.mpi_rank()) {
    if (size != 2) {
      throw AddressError(fmt::format(
          "\"mpi://\" means the other rank of a 2-rank MPI world, but this world has {} rank(s); start both solvers "
          "under one launcher (mpirun -np 1 dem_server ... : -np 1 fdm_server ...) or name the peer as mpi://RANK",
          size));
    }
    peer = 1 - rank;
  } else {
    peer = *address.mpi_rank();
    if (peer >= size || peer == rank) {
      throw AddressError(fmt::format("\"{}\" names rank {}, but this is rank {} of an MPI world of {} rank(s)",
                                     address.to_string(), peer, rank, size));
    }
  }

  static std::mutex mutex;
  static std::map<int, int> transports_opened;  // per peer rank
  int index = 0;
  {
    std::lock_guard lock(mutex);
    index = transports_opened[peer]++;
  }
  int* tag_upper_bound = nullptr;
  int found = 0;
  MPI_Comm_get_attr(MPI_COMM_WORLD, MPI_TAG_UB, &tag_upper_bound, &found);
  if (!found || kTagBase + index > *tag_upper_bound) {
    throw ProtocolError(ErrorCode::kInternal,
                        fmt::format("too many MPI transports opened to rank {} ({}): out of MPI tags", peer, index + 1));
  }
  return std::make_unique<MpiTransport>(peer, kTagBase + index, options, Address::mpi(peer).to_string());
}

std::unique_ptr<MpiTransport> open_mpi_pair_transport(MPI_Comm pair, int session, const TransportOptions& options) {
  int size = 0, rank = 0;
  MPI_Comm_size(pair, &size);
  MPI_Comm_rank(pair, &rank);
  if (size != 2) {
    throw AddressError(fmt::format("a pair transport needs a communicator of 2 ranks, this one has {}", size));
  }
  int* tag_upper_bound = nullptr;
  int found = 0;
  MPI_Comm_get_attr(MPI_COMM_WORLD, MPI_TAG_UB, &tag_upper_bound, &found);  // the same bound for every communicator
  if (session < 0 || !found || kTagBase + session > *tag_upper_bound) {
    throw ProtocolError(ErrorCode::kInternal, fmt::format("session {} of a pair: out of MPI tags", session));
  }
  return std::make_unique<MpiTransport>(1 - rank, kTagBase + session, options,
                                        fmt::format("mpi pair rank {} (session {})", 1 - rank, session), pair);
}

MpiTransport::MpiTransport(int peer_rank, int tag, const TransportOptions& options, std::string description,
                           MPI_Comm communicator)
    : peer_rank_(peer_rank),
      tag_(tag),
      communicator_(communicator),
      options_(options),
      description_(std::move(description)) {}

MpiTransport::~MpiTransport() {
  try {
    close();
  } catch (const std::exception&) {
    // A peer that does not take the close notice is gone already; nothing left to tell it.
  }
}

std::string MpiTransport::describe() const { return description_; }

void MpiTransport::set_max_payload(std::uint32_t bytes) { options_.max_payload = bytes; }
std::uint32_t MpiTransport::max_payload() const { return options_.max_payload; }

void MpiTransport::send_bytes(const std::byte* data, std::size_t size) {
  MPI_Request request = MPI_REQUEST_NULL;
  MPI_Isend(data, static_cast<int>(size), MPI_BYTE, peer_rank_, tag_, communicator_, &request);
  const auto deadline = Clock::now() + options_.send_timeout;
  PollPause pause;
  while (true) {
    int done = 0;
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    if (Clock::now() >= deadline) {
      MPI_Cancel(&request);
      MPI_Request_free(&request);
      throw ProtocolError(ErrorCode::kTimeout, fmt::format("{}: peer took no frame for {} ms ({} bytes)", description_,
                                                           to_ms(options_.send_timeout), size));
    }
    pause.wait(deadline);
  }
}

void MpiTransport::send_frame(std::span<const std::byte> frame) {
  if (closed_) throw ProtocolError(ErrorCode::kInternal, fmt::format("{}: send_frame after close", description_));
  // A zero-byte message is the close notice, so an empty "frame" cannot be sent.
  if (frame.empty()) throw ProtocolError(ErrorCode::kInternal, fmt::format("{}: send_frame given no bytes", description_));
  send_bytes(frame.data(), frame.size());
}

void MpiTransport::fail_receive(ErrorCode code, std::string message, std::uint64_t cycle) {
  receive_failure_.emplace(code, std::move(message), cycle);
  throw *receive_failure_;
}

void MpiTransport::receive_frame(std::vector<std::byte>& frame, std::chrono::milliseconds timeout) {
  if (closed_) throw ProtocolError(ErrorCode::kInternal, fmt::format("{}: receive_frame after close", description_));
  if (receive_failure_) throw *receive_failure_;
  const auto deadline = Clock::now() + timeout;
  MPI_Status status;
  PollPause pause;
  while (true) {
    int arrived = 0;
    MPI_Iprobe(peer_rank_, tag_, communicator_, &arrived, &status);
    if (arrived) break;
    if (Clock::now() >= deadline) {
      throw ProtocolError(ErrorCode::kTimeout,
                          fmt::format("{}: no frame within {} ms", description_, to_ms(timeout)));
    }
    pause.wait(deadline);
  }

  int count = 0;
  MPI_Get_count(&status, MPI_BYTE, &count);
  const auto size = static_cast<std::size_t>(std::max(count, 0));
  if (size < kHeaderBytes) {
    // Small enough for a stack buffer: take the message off the queue, then report it.
    std::array<std::byte, kHeaderBytes> scratch{};
    MPI_Recv(scratch.data(), count, MPI_BYTE, peer_rank_, tag_, communicator_, MPI_STATUS_IGNORE);
    if (size == 0) {
      peer_closed_ = true;
      fail_receive(ErrorCode::kPeerClosed, fmt::format("{}: peer closed the connection", description_),
                   ProtocolError::kNoCycle);
    }
    fail_receive(ErrorCode::kTruncated,
                 fmt::format("{}: message of {} bytes is shorter than a {}-byte frame header", description_, size,
                             kHeaderBytes),
                 ProtocolError::kNoCycle);
  }
  if (size > kHeaderBytes + options_.max_payload) {
    // Left unreceived: nothing is allocated for a message over the limit.
    fail_receive(ErrorCode::kFrameTooLarge,
                 fmt::format("{}: message of {} bytes exceeds a header plus the payload limit of {} bytes",
                             description_, size, options_.max_payload),
                 ProtocolError::kNoCycle);
  }
  frame.resize(size);
  MPI_Recv(frame.data(), count, MPI_BYTE, peer_rank_, tag_, communicator_, MPI_STATUS_IGNORE);

  FrameHeader header;
  try {
    header = decode_frame_header(std::span<const std::byte, kHeaderBytes>(frame.data(), kHeaderBytes),
                                 options_.max_payload);
  } catch (const ProtocolError& e) {
    fail_receive(e.code(), fmt::format("{}: {}", description_, e.what()), e.cycle());
  }
  const std::size_t carried = size - kHeaderBytes;
  if (header.payload_length > carried) {
    fail_receive(ErrorCode::kTruncated,
                 fmt::format("{}: frame declares {} payload bytes but its message carries {}", description_,
                             header.payload_length, carried),
                 header.cycle);
  }
  if (header.payload_length < carried) {
    fail_receive(ErrorCode::kMalformed,
                 fmt::format("{}: frame declares {} payload bytes but its message carries {}", description_,
                             header.payload_length, carried),
                 header.cycle);
  }
}

void MpiTransport::close() {
  if (closed_) return;
  closed_ = true;
  if (mpi_finalized()) return;
  // The zero-byte close notice; a peer that already closed never reads it, which MPI tolerates.
  send_bytes(nullptr, 0);
}

}  // namespace demfdm::protocol
