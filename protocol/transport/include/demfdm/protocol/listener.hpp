#pragma once
#include <chrono>
#include <memory>

#include "demfdm/protocol/address.hpp"
#include "demfdm/protocol/transport.hpp"

namespace demfdm::protocol {

// The listening side in two steps, so a caller can learn the actually bound address (port 0 = any free
// port) before the peer is started, then wait for that peer:
//   auto listener = listen_on(Address::parse("tcp://127.0.0.1:0"));
//   spawn_peer("--connect", listener->bound_address().to_string());
//   auto transport = listener->accept(std::chrono::seconds(10));
class Listener {
 public:
  virtual ~Listener() = default;
  Listener() = default;
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;

  // The address a peer connects to: for TCP the bound host and the real port.
  virtual Address bound_address() const = 0;

  // Waits for exactly one peer, then stops listening (a Unix socket file is removed at that point; a
  // second peer is refused). Throws ProtocolError kTimeout if no peer came within `timeout`. Call once.
  std::unique_ptr<Transport> accept(std::chrono::milliseconds timeout) {
    auto transport = accept_connection(timeout);
    close();
    return transport;
  }

  // Waits for the next connection and keeps listening, so a caller that finds the connection is not its
  // peer (it fails or stalls the handshake) can close it and accept another. Throws ProtocolError kTimeout
  // if none came within `timeout`. A transport without connections (MPI) hands out its one transport once.
  virtual std::unique_ptr<Transport> accept_connection(std::chrono::milliseconds timeout) = 0;

  // Stops listening without a peer (also done by the destructor); removes a Unix socket file.
  virtual void close() = 0;
};

}  // namespace demfdm::protocol
