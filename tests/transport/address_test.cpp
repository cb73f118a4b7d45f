#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "demfdm/protocol/address.hpp"
#include "demfdm/protocol/transport_factory.hpp"

namespace demfdm::protocol {
namespace {

using ::testing::HasSubstr;

TEST(Address, ParsesTcpIpv4) {
  const auto a = Address::parse("tcp://127.0.0.1:40123");
  EXPECT_EQ(a.kind(), TransportKind::kTcp);
  EXPECT_EQ(a.host(), "127.0.0.1");
  EXPECT_EQ(a.port(), 40123);
}

TEST(Address, ParsesTcpLocalhostAndEphemeralPort) {
  const auto a = Address::parse("tcp://localhost:0");
  EXPECT_EQ(a.host(), "localhost");
  EXPECT_EQ(a.port(), 0);
}

TEST(Address, ParsesTcpBracketedIpv6) {
  const auto a = Address::parse("tcp://[::1]:65535");
  EXPECT_EQ(a.kind(), TransportKind::kTcp);
  EXPECT_EQ(a.host(), "::1");
  EXPECT_EQ(a.port(), 65535);
}

TEST(Address, ParsesUnixAbsoluteAndRelative) {
  const auto abs = Address::parse("unix:///srv/demfdm/coupling.sock");
  EXPECT_EQ(abs.kind(), TransportKind::kUnix);
  EXPECT_EQ(abs.path(), "/srv/demfdm/coupling.sock");
  const auto rel = Address::parse("unix://run/coupling.sock");
  EXPECT_EQ(rel.path(), "run/coupling.sock");
}

TEST(Address, ParsesMpi) {
  const auto other = Address::parse("mpi://");
  EXPECT_EQ(other.kind(), TransportKind::kMpi);
  EXPECT_FALSE(other.mpi_rank().has_value());
  const auto ranked = Address::parse("mpi://3");
  ASSERT_TRUE(ranked.mpi_rank().has_value());
  EXPECT_EQ(*ranked.mpi_rank(), 3);
}

TEST(Address, ToStringRoundTrips) {
  for (const char* text : {"tcp://127.0.0.1:40123", "tcp://localhost:0", "tcp://[::1]:5000", "tcp://[fe80::1:2]:1",
                           "unix:///srv/demfdm/coupling.sock", "unix://rel/path.sock", "mpi://", "mpi://0",
                           "mpi://17"}) {
    const auto a = Address::parse(text);
    EXPECT_EQ(a.to_string(), text);
    EXPECT_EQ(Address::parse(a.to_string()), a) << text;
  }
}

TEST(Address, FactoriesMatchParsedForms) {
  EXPECT_EQ(Address::tcp("::1", 7).to_string(), "tcp://[::1]:7");
  EXPECT_EQ(Address::unix_socket("/srv/x.sock"), Address::parse("unix:///srv/x.sock"));
  EXPECT_EQ(Address::mpi(1), Address::parse("mpi://1"));
}

class BadAddress : public ::testing::TestWithParam<const char*> {};

TEST_P(BadAddress, ThrowsUsageErrorQuotingAddressAndForms) {
  const std::string text = GetParam();
  try {
    (void)Address::parse(text);
    FAIL() << "accepted bad address " << text;
  } catch (const AddressError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, HasSubstr("\"" + text + "\""));
    EXPECT_THAT(message, HasSubstr("tcp://HOST:PORT"));
    EXPECT_THAT(message, HasSubstr("unix:///ABSOLUTE/PATH"));
    EXPECT_THAT(message, HasSubstr("mpi://RANK"));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Forms, BadAddress,
    ::testing::Values("", "127.0.0.1:5000", "http://127.0.0.1:80", "TCP://127.0.0.1:1", "tcp://", "tcp://127.0.0.1",
                      "tcp://127.0.0.1:", "tcp://:5000", "tcp://127.0.0.1:65536", "tcp://127.0.0.1:-1",
                      "tcp://127.0.0.1:+1", "tcp://127.0.0.1:80x", "tcp://256.0.0.1:1", "tcp://1.2.3:1",
                      "tcp://01.2.3.4:1", "tcp://example.org:80", "tcp://::1:80", "tcp://[::1]80", "tcp://[::1:80",
                      "tcp://[zz]:80", "tcp://[]:80", "unix://", "unix:///", "unix:///srv/dir/", "mpi://x",
                      "mpi://-1", "mpi://1.5", "mpi://99999999999"));

TEST(Address, UsageErrorIsAnInvalidArgument) {
  EXPECT_THROW((void)Address::parse("nonsense"), std::invalid_argument);
}

TEST(Address, ConnectingToPortZeroIsAUsageError) {
  EXPECT_THROW((void)connect_to(Address::parse("tcp://127.0.0.1:0"), std::chrono::milliseconds(100)), AddressError);
}

TEST(Address, UnixPathLongerThanTheSocketLimitIsAUsageError) {
  const auto address = Address::unix_socket("/" + std::string(200, 'a'));
  EXPECT_THROW((void)listen_on(address), AddressError);
  EXPECT_THROW((void)connect_to(address, std::chrono::milliseconds(100)), AddressError);
}

}  // namespace
}  // namespace demfdm::protocol
