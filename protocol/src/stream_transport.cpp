#include "demfdm/protocol/stream_transport.hpp"

#include <fmt/format.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <boost/asio/generic/stream_protocol.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>
#include <optional>
#include <thread>

#include "handler_memory.hpp"
#include "demfdm/protocol/protocol_error.hpp"

namespace demfdm::protocol {

namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;
using boost::system::error_code;

namespace {

// Marks an operation whose completion handler has not run yet.
const error_code kPending = asio::error::would_block;

bool is_peer_gone(const error_code& ec) {
  return ec == asio::error::eof || ec == asio::error::connection_reset || ec == asio::error::broken_pipe ||
         ec == asio::error::connection_aborted || ec == asio::error::shut_down;
}

long long to_ms(std::chrono::milliseconds d) { return static_cast<long long>(d.count()); }

}  // namespace

struct StreamTransport::Impl {
  Impl(const TransportOptions& opts, std::string text) : options(opts), description(std::move(text)) {}

  asio::io_context io{1};  // one thread drives it: lets Asio skip its internal locking
  asio::generic::stream_protocol::socket socket{io};
  TransportOptions options;
  std::string description;
  HandlerMemory handler_memory;
  std::array<std::byte, kHeaderBytes> header{};
  // Once the byte stream has lost its framing, every later call repeats the first failure.
  std::optional<ProtocolError> receive_failure;
  std::optional<ProtocolError> send_failure;
  bool closed = false;

  // Drives the one pending operation until it completes or `deadline` passes; on the deadline the
  // operation is cancelled and completes with operation_aborted (Asio blocking_tcp_client pattern).
  void run_until(Clock::time_point deadline) {
    io.run_until(deadline);
    if (!io.stopped()) {
      error_code ignored;
      socket.cancel(ignored);
      io.run();
    }
  }

  error_code read_exactly(std::byte* data, std::size_t size, Clock::time_point deadline, std::size_t& transferred) {
    error_code result = kPending;
    transferred = 0;
    io.restart();
    asio::async_read(socket, asio::buffer(data, size),
                     bind_handler_memory(handler_memory, [&result, &transferred](const error_code& ec, std::size_t n) {
                       result = ec;
                       transferred = n;
                     }));
    run_until(deadline);
    return result;
  }

  [[noreturn]] void fail_receive(ErrorCode code, std::string message, std::uint64_t cycle = ProtocolError::kNoCycle) {
    receive_failure.emplace(code, std::move(message), cycle);
    throw *receive_failure;
  }
};

StreamTransport::StreamTransport(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

StreamTransport::~StreamTransport() { close(); }

std::string StreamTransport::describe() const { return impl_->description; }

int StreamTransport::native_handle() const {
  return impl_->socket.is_open() ? static_cast<int>(impl_->socket.native_handle()) : -1;
}

void StreamTransport::close() {
  Impl& s = *impl_;
  if (s.closed) return;
  s.closed = true;
  error_code ignored;
  s.socket.shutdown(asio::socket_base::shutdown_both, ignored);
  s.socket.close(ignored);
}

void StreamTransport::send_frame(std::span<const std::byte> frame) {
  Impl& s = *impl_;
  if (s.closed) throw ProtocolError(ErrorCode::kInternal, fmt::format("{}: send_frame after close", s.description));
  if (s.send_failure) throw *s.send_failure;
  error_code result = kPending;
  std::size_t written = 0;
  s.io.restart();
  asio::async_write(s.socket, asio::buffer(frame.data(), frame.size()),
                    bind_handler_memory(s.handler_memory, [&result, &written](const error_code& ec, std::size_t n) {
                      result = ec;
                      written = n;
                    }));
  s.run_until(Clock::now() + s.options.send_timeout);
  if (!result) return;
  if (result == asio::error::operation_aborted) {
    // Part of the frame may be on the wire: the stream is no longer framed in either direction.
    s.send_failure.emplace(ErrorCode::kTimeout,
                           fmt::format("{}: peer took no frame data for {} ms ({} of {} bytes sent)", s.description,
                                       to_ms(s.options.send_timeout), written, frame.size()));
    s.receive_failure = s.send_failure;
    throw *s.send_failure;
  }
  s.send_failure.emplace(ErrorCode::kPeerClosed,
                         fmt::format("{}: sending a frame failed, peer gone: {}", s.description, result.message()));
  throw *s.send_failure;
}

void StreamTransport::receive_frame(std::vector<std::byte>& frame, std::chrono::milliseconds timeout) {
  Impl& s = *impl_;
  if (s.closed) throw ProtocolError(ErrorCode::kInternal, fmt::format("{}: receive_frame after close", s.description));
  if (s.receive_failure) throw *s.receive_failure;
  const auto deadline = Clock::now() + timeout;

  std::size_t got = 0;
  error_code ec = s.read_exactly(s.header.data(), kHeaderBytes, deadline, got);
  if (ec) {
    if (ec == asio::error::operation_aborted) {
      const auto message = fmt::format("{}: no complete frame within {} ms ({} of {} header bytes arrived)",
                                       s.description, to_ms(timeout), got, kHeaderBytes);
      if (got == 0) throw ProtocolError(ErrorCode::kTimeout, message);
      s.fail_receive(ErrorCode::kTimeout, message);
    }
    if (is_peer_gone(ec) && got == 0) {
      s.fail_receive(ErrorCode::kPeerClosed, fmt::format("{}: peer closed the connection", s.description));
    }
    if (is_peer_gone(ec)) {
      s.fail_receive(ErrorCode::kTruncated, fmt::format("{}: peer closed the connection after {} of {} header bytes",
                                                        s.description, got, kHeaderBytes));
    }
    s.fail_receive(ErrorCode::kPeerClosed, fmt::format("{}: receiving failed: {}", s.description, ec.message()));
  }

  FrameHeader header;
  try {
    header = decode_frame_header(s.header, s.options.max_payload);
  } catch (const ProtocolError& e) {
    s.fail_receive(e.code(), fmt::format("{}: {}", s.description, e.what()), e.cycle());
  }

  // Only now, with the length validated, may the buffer grow.
  frame.resize(kHeaderBytes + header.payload_length);
  std::copy(s.header.begin(), s.header.end(), frame.begin());
  if (header.payload_length == 0) return;

  ec = s.read_exactly(frame.data() + kHeaderBytes, header.payload_length, deadline, got);
  if (!ec) return;
  if (ec == asio::error::operation_aborted) {
    s.fail_receive(ErrorCode::kTimeout,
                   fmt::format("{}: frame incomplete after {} ms ({} of {} payload bytes arrived)", s.description,
                               to_ms(timeout), got, header.payload_length),
                   header.cycle);
  }
  if (is_peer_gone(ec)) {
    s.fail_receive(ErrorCode::kTruncated,
                   fmt::format("{}: peer closed the connection after {} of {} payload bytes", s.description, got,
                               header.payload_length),
                   header.cycle);
  }
  s.fail_receive(ErrorCode::kPeerClosed, fmt::format("{}: receiving failed: {}", s.description, ec.message()),
                 header.cycle);
}

namespace {

using StreamImpl = StreamTransport::Impl;

asio::ip::address tcp_host_address(const Address& address) {
  if (address.host() == "localhost") return asio::ip::address_v4::loopback();
  error_code ec;
  auto ip = asio::ip::make_address(address.host(), ec);
  if (ec) {
    throw AddressError(fmt::format("bad transport address \"{}\": host is not an IP literal; accepted forms: {}",
                                   address.to_string(), address_forms_help()));
  }
  return ip;
}

asio::local::stream_protocol::endpoint unix_endpoint(const Address& address) {
  if (address.path().size() >= sizeof(sockaddr_un{}.sun_path)) {
    throw AddressError(fmt::format("bad transport address \"{}\": socket path is {} bytes, the limit is {}",
                                   address.to_string(), address.path().size(), sizeof(sockaddr_un{}.sun_path) - 1));
  }
  return asio::local::stream_protocol::endpoint(address.path());
}

bool is_retryable_connect_error(const error_code& ec) {
  return ec == asio::error::connection_refused || ec == boost::system::errc::no_such_file_or_directory ||
         ec == asio::error::try_again || ec == asio::error::timed_out || ec == asio::error::connection_reset ||
         ec == asio::error::connection_aborted;
}

void set_no_delay(asio::ip::tcp::socket& socket) { socket.set_option(asio::ip::tcp::no_delay(true)); }
void set_no_delay(asio::local::stream_protocol::socket&) {}

// Connects, retrying with a growing pause while nobody listens yet (a peer started a moment earlier may
// still be setting up), until the deadline.
template <typename Protocol>
void connect_with_retry(StreamImpl& s, const typename Protocol::endpoint& endpoint, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  auto pause = std::chrono::milliseconds(5);
  error_code last = kPending;
  while (true) {
    typename Protocol::socket socket(s.io);
    error_code result = kPending;
    s.io.restart();
    socket.async_connect(endpoint, [&result](const error_code& ec) { result = ec; });
    s.io.run_until(deadline);
    if (!s.io.stopped()) {
      error_code ignored;
      socket.close(ignored);
      s.io.run();
    }
    if (!result) {
      set_no_delay(socket);
      s.socket = asio::generic::stream_protocol::socket(std::move(socket));
      return;
    }
    if (result != asio::error::operation_aborted) last = result;
    if (result != asio::error::operation_aborted && !is_retryable_connect_error(result)) {
      throw ProtocolError(ErrorCode::kPeerClosed,
                          fmt::format("cannot connect to {}: {}", s.description, result.message()));
    }
    const auto now = Clock::now();
    if (now >= deadline) {
      throw ProtocolError(ErrorCode::kTimeout,
                          fmt::format("cannot connect to {} within {} ms: {}", s.description, to_ms(timeout),
                                      last == kPending ? std::string("no answer") : last.message()));
    }
    std::this_thread::sleep_for(std::min<Clock::duration>(pause, deadline - now));
    pause = std::min(pause * 2, std::chrono::milliseconds(100));
  }
}

// Removes a leftover socket file, but nothing else: a typo must not delete a user's file.
void remove_stale_socket(const Address& address) {
  struct stat info {};
  if (::lstat(address.path().c_str(), &info) != 0) return;
  if (!S_ISSOCK(info.st_mode)) {
    throw AddressError(fmt::format("cannot listen on \"{}\": the path exists and is not a socket (refusing to remove it)",
                                   address.to_string()));
  }
  ::unlink(address.path().c_str());
}

template <typename Protocol>
class StreamListener final : public Listener {
 public:
  StreamListener(const Address& requested, const typename Protocol::endpoint& endpoint, const TransportOptions& options)
      : options_(options), bound_(requested) {
    error_code ec;
    acceptor_.open(endpoint.protocol(), ec);
    if (!ec) acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
    if (!ec) acceptor_.bind(endpoint, ec);
    if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
    if (ec) {
      throw AddressError(fmt::format("cannot listen on \"{}\": {}", requested.to_string(), ec.message()));
    }
    if constexpr (std::is_same_v<Protocol, asio::ip::tcp>) {
      const auto local = acceptor_.local_endpoint();
      bound_ = Address::tcp(local.address().to_string(), local.port());
    } else {
      unix_path_ = requested.path();
    }
  }

  ~StreamListener() override { close(); }

  Address bound_address() const override { return bound_; }

  std::unique_ptr<Transport> accept(std::chrono::milliseconds timeout) override {
    if (!acceptor_.is_open()) {
      throw ProtocolError(ErrorCode::kInternal,
                          fmt::format("{}: accept on a listener that is closed or already has its peer",
                                      bound_.to_string()));
    }
    auto impl = std::make_unique<StreamImpl>(options_, bound_.to_string());
    typename Protocol::socket peer(impl->io);
    error_code result = kPending;
    io_.restart();
    acceptor_.async_accept(peer, [&result](const error_code& ec) { result = ec; });
    io_.run_until(Clock::now() + timeout);
    if (!io_.stopped()) {
      error_code ignored;
      acceptor_.cancel(ignored);
      io_.run();
    }
    if (result == asio::error::operation_aborted) {
      throw ProtocolError(ErrorCode::kTimeout,
                          fmt::format("no peer connected to {} within {} ms", bound_.to_string(), to_ms(timeout)));
    }
    if (result) {
      throw ProtocolError(ErrorCode::kPeerClosed,
                          fmt::format("accepting a peer on {} failed: {}", bound_.to_string(), result.message()));
    }
    set_no_delay(peer);
    close();  // exactly one peer
    impl->socket = asio::generic::stream_protocol::socket(std::move(peer));
    return std::make_unique<StreamTransport>(std::move(impl));
  }

  void close() override {
    if (acceptor_.is_open()) {
      error_code ignored;
      acceptor_.close(ignored);
    }
    if (!unix_path_.empty()) {
      struct stat info {};
      if (::lstat(unix_path_.c_str(), &info) == 0 && S_ISSOCK(info.st_mode)) ::unlink(unix_path_.c_str());
      unix_path_.clear();
    }
  }

 private:
  asio::io_context io_{1};
  typename Protocol::acceptor acceptor_{io_};
  TransportOptions options_;
  Address bound_;
  std::string unix_path_;
};

}  // namespace

std::unique_ptr<Listener> listen_stream(const Address& address, const TransportOptions& options) {
  switch (address.kind()) {
    case TransportKind::kTcp:
      return std::make_unique<StreamListener<asio::ip::tcp>>(
          address, asio::ip::tcp::endpoint(tcp_host_address(address), address.port()), options);
    case TransportKind::kUnix: {
      const auto endpoint = unix_endpoint(address);
      remove_stale_socket(address);
      return std::make_unique<StreamListener<asio::local::stream_protocol>>(address, endpoint, options);
    }
    case TransportKind::kMpi: break;
  }
  throw AddressError(fmt::format("\"{}\" is not a stream socket address (tcp:// or unix://)", address.to_string()));
}

std::unique_ptr<StreamTransport> connect_stream(const Address& address, std::chrono::milliseconds timeout,
                                                const TransportOptions& options) {
  auto impl = std::make_unique<StreamImpl>(options, address.to_string());
  switch (address.kind()) {
    case TransportKind::kTcp: {
      if (address.port() == 0) {
        throw AddressError(fmt::format("bad transport address \"{}\": port 0 is only meaningful when listening",
                                       address.to_string()));
      }
      connect_with_retry<asio::ip::tcp>(*impl, asio::ip::tcp::endpoint(tcp_host_address(address), address.port()),
                                        timeout);
      break;
    }
    case TransportKind::kUnix:
      connect_with_retry<asio::local::stream_protocol>(*impl, unix_endpoint(address), timeout);
      break;
    case TransportKind::kMpi:
      throw AddressError(
          fmt::format("\"{}\" is not a stream socket address (tcp:// or unix://)", address.to_string()));
  }
  return std::make_unique<StreamTransport>(std::move(impl));
}

}  // namespace demfdm::protocol
