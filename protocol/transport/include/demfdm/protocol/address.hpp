#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace demfdm::protocol {

// A bad transport address on the command line or in a scenario: a usage error (exit code 2), not a
// protocol error. The message quotes the address and lists the accepted forms.
class AddressError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

enum class TransportKind { kTcp, kUnix, kMpi };

// Where the two solvers meet. Accepted forms (also quoted by every AddressError):
//   tcp://HOST:PORT      HOST is an IPv4 literal, `localhost` or a bracketed IPv6 literal ([::1]);
//                        PORT 0..65535, where 0 means "any free port" when listening
//   unix:///ABS/PATH     Unix domain stream socket at an absolute path
//   unix://REL/PATH      ... or at a path relative to the working directory
//   mpi://               the other rank of a 2-rank MPI world (mpirun -np 1 A : -np 1 B)
//   mpi://RANK           the given rank of MPI_COMM_WORLD
// Host names other than `localhost` are refused on purpose: the solvers run without name resolution.
class Address {
 public:
  static Address parse(std::string_view text);
  static Address tcp(std::string host, std::uint16_t port);
  static Address unix_socket(std::string path);
  static Address mpi(std::optional<int> peer_rank = std::nullopt);

  TransportKind kind() const noexcept { return kind_; }
  // TCP: host without brackets ("127.0.0.1", "localhost", "::1") and port.
  const std::string& host() const noexcept { return host_; }
  std::uint16_t port() const noexcept { return port_; }
  // Unix: the socket path as written (absolute or relative).
  const std::string& path() const noexcept { return host_; }
  // MPI: the peer's rank in MPI_COMM_WORLD, or empty for "the other rank of two".
  std::optional<int> mpi_rank() const noexcept { return mpi_rank_; }

  // Canonical text; parse(a.to_string()) == a.
  std::string to_string() const;

  friend bool operator==(const Address&, const Address&) = default;

 private:
  Address() = default;
  TransportKind kind_ = TransportKind::kTcp;
  std::string host_;  // TCP host or Unix path
  std::uint16_t port_ = 0;
  std::optional<int> mpi_rank_;
};

// The accepted forms, one per line, for usage texts.
std::string_view address_forms_help();

}  // namespace demfdm::protocol
