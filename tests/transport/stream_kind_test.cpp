// What only one kind of stream transport promises: TCP binding and options, Unix socket file handling.
#include <arpa/inet.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "demfdm/protocol/protocol_error.hpp"
#include "demfdm/protocol/stream_transport.hpp"
#include "demfdm/protocol/transport_factory.hpp"
#include "frame_builder.hpp"
#include "transport_kinds.hpp"

namespace demfdm::protocol {
namespace {

using namespace std::chrono_literals;
using transport_test::make_frame;
using transport_test::UnixKind;

int fd_of(Transport& t) { return dynamic_cast<StreamTransport&>(t).native_handle(); }

TEST(TcpTransport, ListenOnLocalhostBindsTheIpv4Loopback) {
  auto listener = listen_on(Address::parse("tcp://localhost:0"));
  const auto bound = listener->bound_address();
  EXPECT_EQ(bound.host(), "127.0.0.1");
  EXPECT_NE(bound.port(), 0);
  auto connected = connect_to(bound, 5s);
  auto accepted = listener->accept(5s);
  sockaddr_in local{};
  socklen_t length = sizeof(local);
  ASSERT_EQ(::getsockname(fd_of(*accepted), reinterpret_cast<sockaddr*>(&local), &length), 0);
  EXPECT_EQ(local.sin_family, AF_INET);
  EXPECT_EQ(ntohl(local.sin_addr.s_addr), INADDR_LOOPBACK);
  EXPECT_EQ(ntohs(local.sin_port), bound.port());
}

TEST(TcpTransport, NoDelayIsSetOnBothEnds) {
  auto listener = listen_on(Address::parse("tcp://127.0.0.1:0"));
  auto connected = connect_to(listener->bound_address(), 5s);
  auto accepted = listener->accept(5s);
  for (Transport* t : {connected.get(), accepted.get()}) {
    int value = 0;
    socklen_t length = sizeof(value);
    ASSERT_EQ(::getsockopt(fd_of(*t), IPPROTO_TCP, TCP_NODELAY, &value, &length), 0);
    EXPECT_NE(value, 0);
  }
}

TEST(TcpTransport, ListenerSetsReuseAddressSoAPortCanBeTakenAgainAtOnce) {
  auto listener = listen_on(Address::parse("tcp://127.0.0.1:0"));
  const auto bound = listener->bound_address();
  auto connected = connect_to(bound, 5s);
  auto accepted = listener->accept(5s);
  // The side that closes first keeps the port in TIME_WAIT; without SO_REUSEADDR binding it fails.
  accepted->close();
  connected->close();
  auto again = listen_on(bound);
  EXPECT_EQ(again->bound_address(), bound);
}

TEST(TcpTransport, Ipv6LoopbackWorksWhereTheHostHasIt) {
  std::unique_ptr<Listener> listener;
  try {
    listener = listen_on(Address::parse("tcp://[::1]:0"));
  } catch (const AddressError& e) {
    GTEST_SKIP() << "no IPv6 loopback here: " << e.what();
  }
  const auto bound = listener->bound_address();
  EXPECT_EQ(bound.host(), "::1");
  EXPECT_EQ(bound.to_string(), fmt::format("tcp://[::1]:{}", bound.port()));
  auto connected = connect_to(bound, 5s);
  auto accepted = listener->accept(5s);
  const auto frame = make_frame(100, 1);
  connected->send_frame(frame);
  std::vector<std::byte> received;
  accepted->receive_frame(received, 5s);
  EXPECT_TRUE(received == frame);
}

TEST(TcpTransport, PortInUseIsAUsageError) {
  auto listener = listen_on(Address::parse("tcp://127.0.0.1:0"));
  EXPECT_THROW((void)listen_on(listener->bound_address()), AddressError);
}

TEST(UnixTransport, SocketFileExistsWhileListeningAndGoesAfterAccept) {
  const auto address = UnixKind::free_address();
  auto listener = listen_on(address);
  EXPECT_TRUE(std::filesystem::is_socket(address.path()));
  auto connected = connect_to(address, 5s);
  auto accepted = listener->accept(5s);
  EXPECT_FALSE(std::filesystem::exists(address.path()));
  // The connection outlives its file.
  const auto frame = make_frame(64, 2);
  connected->send_frame(frame);
  std::vector<std::byte> received;
  accepted->receive_frame(received, 5s);
  EXPECT_TRUE(received == frame);
}

TEST(UnixTransport, ClosingAListenerRemovesItsSocketFile) {
  const auto address = UnixKind::free_address();
  {
    auto listener = listen_on(address);
    EXPECT_TRUE(std::filesystem::exists(address.path()));
  }
  EXPECT_FALSE(std::filesystem::exists(address.path()));
}

TEST(UnixTransport, StaleSocketFileIsReplaced) {
  const auto address = UnixKind::free_address();
  // A socket file left by a crashed run: bound, then closed without unlink.
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un where{};
  where.sun_family = AF_UNIX;
  std::snprintf(where.sun_path, sizeof(where.sun_path), "%s", address.path().c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&where), sizeof(where)), 0);
  ::close(fd);
  ASSERT_TRUE(std::filesystem::is_socket(address.path()));
  auto listener = listen_on(address);
  auto connected = connect_to(address, 5s);
  auto accepted = listener->accept(5s);
  EXPECT_EQ(accepted->describe(), address.to_string());
}

TEST(UnixTransport, RefusesToRemoveAFileThatIsNotASocket) {
  const auto address = UnixKind::free_address();
  { std::ofstream(address.path()) << "precious\n"; }
  EXPECT_THROW((void)listen_on(address), AddressError);
  std::ifstream in(address.path());
  std::string content;
  std::getline(in, content);
  EXPECT_EQ(content, "precious");
  std::filesystem::remove(address.path());
}

TEST(UnixTransport, RelativePathIsRelativeToTheWorkingDirectory) {
  const auto name = fmt::format("demfdm-relative-{}.sock", ::getpid());
  const auto address = Address::parse("unix://" + name);
  auto listener = listen_on(address);
  EXPECT_TRUE(std::filesystem::is_socket(std::filesystem::current_path() / name));
  auto connected = connect_to(address, 5s);
  auto accepted = listener->accept(5s);
  EXPECT_FALSE(std::filesystem::exists(name));
}

}  // namespace
}  // namespace demfdm::protocol
