#include "demfdm/protocol/stream_transport.hpp"

#include <fmt/format.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <boost/asio/generic/stream_protocol.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <optional>
#include <thread>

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

// What a frame transfer, or the completion handler of a connect, reports.
struct Completion {
  bool done = false;
  error_code error;
  std::size_t bytes = 0;
};

}  // namespace

struct StreamTransport::Impl {
  Impl(const TransportOptions& opts, std::string text) : options(opts), description(std::move(text)) {}

  // Only one thread at a time drives this io_context, so Asio may skip its internal locking.
  asio::io_context io{BOOST_ASIO_CONCURRENCY_HINT_UNSAFE};
  // Keeps io from stopping whenever it runs out of work, so each connect attempt can drive it again
  // without a restart.
  asio::executor_work_guard<asio::io_context::executor_type> work{io.get_executor()};
  asio::generic::stream_protocol::socket socket{io};
  TransportOptions options;
  std::string description;
  // SO_RCVTIMEO as last set, in microseconds (-1: not set yet).
  std::chrono::microseconds::rep receive_timeout_us = -1;
  // Bytes read past the end of the previous frame (its peer sent the next one right behind it), handed
  // to the next receive_frame before the socket is read again.
  std::vector<std::byte> leftover;
  // Once the byte stream has lost its framing, every later call repeats the first failure.
  std::optional<ProtocolError> receive_failure;
  std::optional<ProtocolError> send_failure;
  bool closed = false;

  // Runs handlers until the pending operation has completed or `deadline` has passed; at the deadline
  // `cancel` makes the operation complete with operation_aborted. The time-out pattern of Asio's
  // blocking_tcp_client example, with run_one_until because of the work guard.
  template <typename Cancel>
  void drive(const Completion& c, Clock::time_point deadline, Cancel cancel) {
    while (!c.done && io.run_one_until(deadline) != 0) {
    }
    if (c.done) return;
    cancel();
    while (!c.done) io.run_one();
  }

  int fd() { return static_cast<int>(socket.native_handle()); }

  // The frame path talks to the kernel directly. The socket is blocking with SO_RCVTIMEO, so a receive that
  // waits for the peer is one recv system call, as in a plain blocking ping-pong: no speculative read that
  // fails, no epoll round. SO_RCVTIMEO bounds each wait; the deadline itself is kept here (the kernel counts
  // the timeout in scheduler ticks and may return up to one tick early, so a wait that ends before the
  // deadline is resumed for the rest).
  void set_receive_timeout(Clock::duration wait, error_code& ec) {
    const auto us = std::max<std::chrono::microseconds::rep>(
        std::chrono::ceil<std::chrono::microseconds>(wait).count(), 1);  // 0 would mean "wait for ever"
    if (us == receive_timeout_us) return;
    timeval tv{};
    tv.tv_sec = static_cast<decltype(tv.tv_sec)>(us / 1000000);
    tv.tv_usec = static_cast<decltype(tv.tv_usec)>(us % 1000000);
    if (::setsockopt(fd(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv)) != 0) {
      ec = error_code(errno, asio::error::get_system_category());
      return;
    }
    receive_timeout_us = us;
  }

  // Reads at least `at_least` and at most `capacity` bytes, until `deadline` (operation_aborted then). With
  // `wait_at_once` the first call blocks for `first_wait` (the caller's whole timeout, which stays the same
  // from frame to frame, so SO_RCVTIMEO is not set again); otherwise the first call only takes what has
  // arrived (a payload usually comes with its header). Every later wait is bounded by the time left, set
  // just before it: after a partial read the next call takes what is there, and only when that is nothing
  // does it set SO_RCVTIMEO to deadline - now and block.
  Completion read_at_least(std::byte* data, std::size_t at_least, std::size_t capacity, Clock::time_point deadline,
                           bool wait_at_once, Clock::duration first_wait) {
    Completion c;
    bool may_block = wait_at_once;
    if (may_block) set_receive_timeout(first_wait, c.error);
    while (!c.error && c.bytes < at_least) {
      const ssize_t n = ::recv(fd(), data + c.bytes, capacity - c.bytes, may_block ? 0 : MSG_DONTWAIT);
      if (n > 0) {
        c.bytes += static_cast<std::size_t>(n);
        may_block = false;  // the timeout last set may be more than the time left
        continue;
      }
      if (n == 0) {
        c.error = asio::error::eof;
        break;
      }
      const int err = errno;
      if (err == EINTR) {
        may_block = false;
        continue;
      }
      if (err != EAGAIN && err != EWOULDBLOCK) {
        c.error = error_code(err, asio::error::get_system_category());
        break;
      }
      const auto now = Clock::now();
      if (now >= deadline) {
        c.error = asio::error::operation_aborted;
        break;
      }
      may_block = true;
      set_receive_timeout(deadline - now, c.error);
    }
    return c;
  }

  // Writes all `size` bytes: whatever the kernel takes at once goes without waiting (a cycle's frame fits in
  // the socket buffer), and only a full buffer is waited on with poll, until the deadline.
  Completion write_all(const std::byte* data, std::size_t size, Clock::time_point deadline) {
    Completion c;
    while (c.bytes < size) {
      // MSG_NOSIGNAL: a peer that has gone must give EPIPE, not kill the process with SIGPIPE.
      const ssize_t n = ::send(fd(), data + c.bytes, size - c.bytes, MSG_DONTWAIT | MSG_NOSIGNAL);
      if (n >= 0) {
        c.bytes += static_cast<std::size_t>(n);
        continue;
      }
      const int err = errno;
      if (err == EINTR) continue;
      if (err != EAGAIN && err != EWOULDBLOCK) {
        c.error = error_code(err, asio::error::get_system_category());
        return c;
      }
      const auto now = Clock::now();
      if (now >= deadline) {
        c.error = asio::error::operation_aborted;
        return c;
      }
      pollfd p{fd(), POLLOUT, 0};
      const auto ms = std::chrono::ceil<std::chrono::milliseconds>(deadline - now).count();
      if (::poll(&p, 1, static_cast<int>(std::min<decltype(ms)>(ms, 1 << 30))) < 0 && errno != EINTR) {
        c.error = error_code(errno, asio::error::get_system_category());
        return c;
      }
    }
    return c;
  }

  [[noreturn]] void fail_receive(ErrorCode code, std::string message, std::uint64_t cycle = ProtocolError::kNoCycle) {
    receive_failure.emplace(code, std::move(message), cycle);
    throw *receive_failure;
  }
};

StreamTransport::StreamTransport(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {
  // Blocking, so that a receive waiting for the peer is a single recv bounded by SO_RCVTIMEO; calls that
  // must not wait pass MSG_DONTWAIT. (Clearing Asio's non-blocking mode also clears the one its own
  // asynchronous connect left set.)
  impl_->socket.non_blocking(false);
}

StreamTransport::~StreamTransport() { close(); }

std::string StreamTransport::describe() const { return impl_->description; }

void StreamTransport::set_max_payload(std::uint32_t bytes) { impl_->options.max_payload = bytes; }
std::uint32_t StreamTransport::max_payload() const { return impl_->options.max_payload; }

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
  const Completion c = s.write_all(frame.data(), frame.size(), Clock::now() + s.options.send_timeout);
  if (!c.error) return;
  if (c.error == asio::error::operation_aborted) {
    // Part of the frame may be on the wire: the stream is no longer framed in either direction.
    s.send_failure.emplace(ErrorCode::kTimeout,
                           fmt::format("{}: peer took no frame data for {} ms ({} of {} bytes sent)", s.description,
                                       to_ms(s.options.send_timeout), c.bytes, frame.size()));
    s.receive_failure = s.send_failure;
    throw *s.send_failure;
  }
  s.send_failure.emplace(ErrorCode::kPeerClosed,
                         fmt::format("{}: sending a frame failed, peer gone: {}", s.description, c.error.message()));
  throw *s.send_failure;
}

void StreamTransport::receive_frame(std::vector<std::byte>& frame, std::chrono::milliseconds timeout) {
  Impl& s = *impl_;
  if (s.closed) throw ProtocolError(ErrorCode::kInternal, fmt::format("{}: receive_frame after close", s.description));
  if (s.receive_failure) throw *s.receive_failure;
  const auto deadline = Clock::now() + timeout;

  // Frames of one coupling cycle keep their size, so the first read asks for as many bytes as the last
  // frame had: header and payload then come in one system call. The buffer is not grown for that guess
  // (a fresh buffer reads just the header), so nothing is allocated before the header is validated.
  const std::size_t guess = std::clamp<std::size_t>(frame.size(), kHeaderBytes, kHeaderBytes + s.options.max_payload);
  frame.resize(guess);
  std::size_t have = std::min(s.leftover.size(), guess);
  std::copy_n(s.leftover.begin(), have, frame.begin());
  s.leftover.erase(s.leftover.begin(), s.leftover.begin() + static_cast<std::ptrdiff_t>(have));

  if (have < kHeaderBytes) {
    const Completion c = s.read_at_least(frame.data() + have, kHeaderBytes - have, guess - have, deadline, true, timeout);
    have += c.bytes;
    if (c.error) {
      if (c.error == asio::error::operation_aborted) {
        const auto message = fmt::format("{}: no complete frame within {} ms ({} of {} header bytes arrived)",
                                         s.description, to_ms(timeout), have, kHeaderBytes);
        if (have == 0) throw ProtocolError(ErrorCode::kTimeout, message);
        s.fail_receive(ErrorCode::kTimeout, message);
      }
      if (is_peer_gone(c.error) && have == 0) {
        s.fail_receive(ErrorCode::kPeerClosed, fmt::format("{}: peer closed the connection", s.description));
      }
      if (is_peer_gone(c.error)) {
        s.fail_receive(ErrorCode::kTruncated,
                       fmt::format("{}: peer closed the connection after {} of {} header bytes", s.description,
                                   have, kHeaderBytes));
      }
      s.fail_receive(ErrorCode::kPeerClosed,
                     fmt::format("{}: receiving failed: {}", s.description, c.error.message()));
    }
  }

  FrameHeader header;
  try {
    header = decode_frame_header(std::span<const std::byte, kHeaderBytes>(frame.data(), kHeaderBytes),
                                 s.options.max_payload);
  } catch (const ProtocolError& e) {
    s.fail_receive(e.code(), fmt::format("{}: {}", s.description, e.what()), e.cycle());
  }

  const std::size_t total = kHeaderBytes + header.payload_length;
  if (have > total) {
    // The start of the next frame: keep it, in front of anything kept before.
    s.leftover.insert(s.leftover.begin(), frame.begin() + static_cast<std::ptrdiff_t>(total),
                      frame.begin() + static_cast<std::ptrdiff_t>(have));
    have = total;
  }
  // Only now, with the length validated, may the buffer grow.
  frame.resize(total);
  if (have < total && !s.leftover.empty()) {
    const std::size_t kept = std::min(s.leftover.size(), total - have);
    std::copy_n(s.leftover.begin(), kept, frame.begin() + static_cast<std::ptrdiff_t>(have));
    s.leftover.erase(s.leftover.begin(), s.leftover.begin() + static_cast<std::ptrdiff_t>(kept));
    have += kept;
  }
  if (have == total) return;

  const Completion c =
      s.read_at_least(frame.data() + have, total - have, total - have, deadline, false, Clock::duration::zero());
  const std::size_t payload_got = have - kHeaderBytes + c.bytes;
  if (!c.error) return;
  if (c.error == asio::error::operation_aborted) {
    s.fail_receive(ErrorCode::kTimeout,
                   fmt::format("{}: frame incomplete after {} ms ({} of {} payload bytes arrived)", s.description,
                               to_ms(timeout), payload_got, header.payload_length),
                   header.cycle);
  }
  if (is_peer_gone(c.error)) {
    s.fail_receive(ErrorCode::kTruncated,
                   fmt::format("{}: peer closed the connection after {} of {} payload bytes", s.description,
                               payload_got, header.payload_length),
                   header.cycle);
  }
  s.fail_receive(ErrorCode::kPeerClosed, fmt::format("{}: receiving failed: {}", s.description, c.error.message()),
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
    Completion c;
    socket.async_connect(endpoint, [&c](const error_code& ec) {
      c.done = true;
      c.error = ec;
    });
    s.drive(c, deadline, [&socket] {
      error_code ignored;
      socket.close(ignored);
    });
    const error_code result = c.error;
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

  std::unique_ptr<Transport> accept_connection(std::chrono::milliseconds timeout) override {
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
