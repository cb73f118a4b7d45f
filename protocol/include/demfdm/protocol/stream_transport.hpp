#pragma once
#include <chrono>
#include <memory>
#include <string>

#include "demfdm/protocol/address.hpp"
#include "demfdm/protocol/listener.hpp"
#include "demfdm/protocol/transport.hpp"

namespace demfdm::protocol {

// Frames over a connected byte stream: TCP (TCP_NODELAY set) or a Unix domain socket, through Boost.Asio.
// The socket is non-blocking: bytes the kernel already holds (or can take) move at once, and only a socket
// that runs dry is waited on, by an Asio async_wait driven with io_context::run_one_until(deadline) (the
// time-out pattern of Asio's blocking_tcp_client example). The wait's handler lives in a fixed block, so
// the steady-state frame path does not allocate.
class StreamTransport final : public Transport {
 public:
  struct Impl;
  explicit StreamTransport(std::unique_ptr<Impl> impl);  // made by listen_stream / connect_stream
  ~StreamTransport() override;

  void send_frame(std::span<const std::byte> frame) override;
  void receive_frame(std::vector<std::byte>& frame, std::chrono::milliseconds timeout) override;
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
