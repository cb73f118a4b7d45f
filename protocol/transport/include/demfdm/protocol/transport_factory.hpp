#pragma once
#include <chrono>
#include <memory>

#include "demfdm/protocol/address.hpp"
#include "demfdm/protocol/listener.hpp"
#include "demfdm/protocol/transport.hpp"

namespace demfdm::protocol {

// Opens the listening side for any address kind.
//   tcp://   binds the given host (127.0.0.1 for `localhost`) with SO_REUSEADDR; port 0 picks a free port
//   unix://  removes a stale socket file at the path first (refuses to remove anything but a socket)
//   mpi://   no listening as such: accept() returns the MPI transport to the peer rank at once
// Throws AddressError (usage) for an address that cannot be used, ProtocolError for OS failures.
std::unique_ptr<Listener> listen_on(const Address& address, const TransportOptions& options = {});

// Connects to a listening peer, retrying while it is not listening yet, until `timeout` has passed
// (then ProtocolError kTimeout naming the address and the last OS error).
std::unique_ptr<Transport> connect_to(const Address& address, std::chrono::milliseconds timeout,
                                      const TransportOptions& options = {});

// listen_on + accept in one call, for callers that know the address in advance.
std::unique_ptr<Transport> accept_one(const Address& address, std::chrono::milliseconds timeout,
                                      const TransportOptions& options = {});

}  // namespace demfdm::protocol
