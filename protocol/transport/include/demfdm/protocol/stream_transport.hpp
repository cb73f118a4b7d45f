#pragma once
#include <chrono>
#include <memory>
#include <string>

#include "demfdm/protocol/address.hpp"
#include "demfdm/protocol/listener.hpp"
#include "demfdm/protocol/transport.hpp"

namespace demfdm::protocol {

// Frames over a connected byte stream: TCP (TCP_NODELAY set) or a Unix domain socket, through Boost.Asio
// (connect, accept, bind and socket options). A receive is a blocking read bounded by SO_RCVTIMEO, so a frame
// that is already there costs one recv; a wait that ends early is resumed for the time left, and after a
// partial frame the next wait is bounded by what is left of the frame's deadline. A send is non-blocking
// (MSG_DONTWAIT | MSG_NOSIGNAL) and waits, bounded by the send time-out, only when the socket buffer is full.
// The steady-state frame path does not allocate.
class StreamTransport final : public Transport {
 public:
  struct Impl;
  explicit StreamTransport(std::unique_ptr<Impl> impl);  // made by listen_stream / connect_stream
  ~StreamTransport() override;

  void send_frame(std::span<const std::byte> frame) override;
  void receive_frame(std::vector<std::byte>& frame, std::chrono::milliseconds timeout) override;
  void set_max_payload(std::uint32_t bytes) override;
  std::uint32_t max_payload() const override;
  void close() override;
  std::string describe() const override;

  // The socket's file descriptor (-1 once closed), for inspection such as getsockopt in tests.
  int native_handle() const;

 private:
  std::unique_ptr<Impl> impl_;
};

// tcp:// or unix:// only (AddressError otherwise); see transport_factory.hpp for the behaviour.
std::unique_ptr<Listener> listen_stream(const Address& address, const TransportOptions& options = {});
std::unique_ptr<StreamTransport> connect_stream(const Address& address, std::chrono::milliseconds timeout,
                                                const TransportOptions& options = {});

}  // namespace demfdm::protocol
