#pragma once
#include <mpi.h>

#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "demfdm/protocol/address.hpp"
#include "demfdm/protocol/protocol_error.hpp"
#include "demfdm/protocol/transport.hpp"

namespace demfdm::protocol {

// Frames as MPI messages between two ranks of a communicator: MPI_COMM_WORLD for an MPMD job
// (`mpirun -np 1 dem_server ... : -np 1 fdm_server ...`), or the two-rank communicator of one pair of a sweep
// (demfdm_sweep, which splits the world into pairs). One frame is one MPI_BYTE message; a message of
// zero bytes means "closed" (a real frame has at least a header). Each transport a process opens to a peer
// uses its own tag, counted from the first transport on, so frames of an earlier, closed transport cannot
// leak into a later one; both sides must open their transports in the same order.
//
// MPI is initialised on first use (MPI_Init_thread, MPI_THREAD_SERIALIZED) and finalised at process exit,
// so a TCP or Unix run never touches MPI. Waiting is MPI_Iprobe/MPI_Test polling up to the deadline (MPI
// has no receive with a time-out): busy for the first millisecond, then sleeps of at most 100 us.
class MpiTransport final : public Transport {
 public:
  // `peer_rank` is a rank of `communicator`.
  MpiTransport(int peer_rank, int tag, const TransportOptions& options, std::string description,
               MPI_Comm communicator = MPI_COMM_WORLD);
  ~MpiTransport() override;

  void send_frame(std::span<const std::byte> frame) override;
  void receive_frame(std::vector<std::byte>& frame, std::chrono::milliseconds timeout) override;
  void set_max_payload(std::uint32_t bytes) override;
  std::uint32_t max_payload() const override;
  void close() override;
  std::string describe() const override;

  int peer_rank() const noexcept { return peer_rank_; }
  // The MPI tag of this transport's messages (tests inject raw messages with it).
  int tag() const noexcept { return tag_; }

 private:
  void send_bytes(const std::byte* data, std::size_t size);
  [[noreturn]] void fail_receive(ErrorCode code, std::string message, std::uint64_t cycle);

  int peer_rank_;
  int tag_;
  MPI_Comm communicator_;
  TransportOptions options_;
  std::string description_;
  std::optional<ProtocolError> receive_failure_;
  bool closed_ = false;
  bool peer_closed_ = false;
};

// Initialises MPI if nobody has yet; returns this process's rank in MPI_COMM_WORLD.
int ensure_mpi_initialized();

// Opens the transport for `mpi://` (the other rank of a 2-rank world) or `mpi://RANK`. Throws AddressError
// when the world does not fit (e.g. started without mpirun, or the rank is out of range or our own).
std::unique_ptr<MpiTransport> open_mpi_transport(const Address& address, const TransportOptions& options = {});

// The transport to the other rank of a two-rank communicator (one pair of a sweep), for the session numbered
// `session` (0, 1, ...): its tag is the session's own, so both ranks agree on it even when one of them
// skipped an earlier session, and no frame of an earlier session can reach a later one. MPI must be
// initialised. Keep one communicator for all the sessions of a pair: a session that ended early may leave
// frames unread on it (e.g. a close notice), harmless on their own tag; but with such frames left on a freed
// communicator, a later session on a newly split one never received its first frame under Open MPI 4.1
// (seen while writing tests/transport/mpi_pair_test.cpp). Throws AddressError when the communicator does not have two ranks,
// ProtocolError when the session number is beyond the MPI tags.
std::unique_ptr<MpiTransport> open_mpi_pair_transport(MPI_Comm pair, int session, const TransportOptions& options = {});

}  // namespace demfdm::protocol
