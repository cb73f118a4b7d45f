#include "demfdm/protocol/address.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <limits>

namespace demfdm::protocol {
namespace {

constexpr std::string_view kForms =
    "tcp://HOST:PORT (HOST: IPv4 literal, localhost or [IPv6]; PORT 0-65535, 0 = any free port when listening), "
    "unix:///ABSOLUTE/PATH, unix://RELATIVE/PATH, mpi:// (the other rank of a 2-rank MPI world), mpi://RANK";

[[noreturn]] void fail(std::string_view text, std::string_view why) {
  throw AddressError(fmt::format("bad transport address \"{}\": {}; accepted forms: {}", text, why, kForms));
}

bool is_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Dotted quad, each part 0..255 without sign; leading zeros refused because some resolvers read them as octal.
bool is_ipv4_literal(std::string_view s) {
  int parts = 0;
  while (true) {
    const auto dot = s.find('.');
    const auto part = s.substr(0, dot);
    if (!is_digits(part) || part.size() > 3 || (part.size() > 1 && part[0] == '0')) return false;
    int value = 0;
    std::from_chars(part.data(), part.data() + part.size(), value);
    if (value > 255) return false;
    ++parts;
    if (dot == std::string_view::npos) break;
    s.remove_prefix(dot + 1);
  }
  return parts == 4;
}

// Character-level check only; the transport hands the literal to the OS parser, which has the last word.
bool looks_like_ipv6_literal(std::string_view s) {
  return s.find(':') != std::string_view::npos && s.size() <= 45 &&
         std::all_of(s.begin(), s.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F') || c == ':' || c == '.';
         });
}

template <typename Int>
bool parse_int(std::string_view s, Int max, Int& out) {
  if (!is_digits(s) || s.size() > 10) return false;
  long long value = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc{} || end != s.data() + s.size() || value > static_cast<long long>(max)) return false;
  out = static_cast<Int>(value);
  return true;
}

Address parse_tcp(std::string_view text, std::string_view rest) {
  std::string_view host;
  std::string_view port_text;
  if (!rest.empty() && rest.front() == '[') {
    const auto close = rest.find(']');
    if (close == std::string_view::npos) fail(text, "IPv6 host lacks the closing ']'");
    host = rest.substr(1, close - 1);
    if (!looks_like_ipv6_literal(host)) fail(text, "text in brackets is not an IPv6 literal");
    rest.remove_prefix(close + 1);
    if (rest.empty() || rest.front() != ':') fail(text, "missing :PORT after the IPv6 host");
    port_text = rest.substr(1);
  } else {
    const auto colon = rest.rfind(':');
    if (colon == std::string_view::npos) fail(text, "missing :PORT");
    host = rest.substr(0, colon);
    port_text = rest.substr(colon + 1);
    if (host.empty()) fail(text, "empty host");
    if (host.find(':') != std::string_view::npos) fail(text, "an IPv6 host must be written in brackets, e.g. [::1]");
    if (host != "localhost" && !is_ipv4_literal(host)) {
      fail(text, fmt::format("host \"{}\" is neither an IPv4 literal, localhost nor [IPv6]", host));
    }
  }
  std::uint16_t port = 0;
  if (!parse_int<std::uint16_t>(port_text, std::numeric_limits<std::uint16_t>::max(), port)) {
    fail(text, fmt::format("port \"{}\" is not a number in 0-65535", port_text));
  }
  return Address::tcp(std::string(host), port);
}

}  // namespace

std::string_view address_forms_help() { return kForms; }

Address Address::tcp(std::string host, std::uint16_t port) {
  Address a;
  a.kind_ = TransportKind::kTcp;
  a.host_ = std::move(host);
  a.port_ = port;
  return a;
}

Address Address::unix_socket(std::string path) {
  Address a;
  a.kind_ = TransportKind::kUnix;
  a.host_ = std::move(path);
  return a;
}

Address Address::mpi(std::optional<int> peer_rank) {
  Address a;
  a.kind_ = TransportKind::kMpi;
  a.mpi_rank_ = peer_rank;
  return a;
}

Address Address::parse(std::string_view text) {
  constexpr std::string_view kTcp = "tcp://";
  constexpr std::string_view kUnix = "unix://";
  constexpr std::string_view kMpi = "mpi://";
  if (text.starts_with(kTcp)) return parse_tcp(text, text.substr(kTcp.size()));
  if (text.starts_with(kUnix)) {
    const auto path = text.substr(kUnix.size());
    if (path.empty() || path == "/") fail(text, "empty socket path");
    if (path.find('\0') != std::string_view::npos) fail(text, "socket path contains a NUL byte");
    if (path.back() == '/') fail(text, "socket path names a directory");
    return unix_socket(std::string(path));
  }
  if (text.starts_with(kMpi)) {
    const auto rank_text = text.substr(kMpi.size());
    if (rank_text.empty()) return mpi();
    int rank = 0;
    if (!parse_int<int>(rank_text, std::numeric_limits<int>::max(), rank)) {
      fail(text, fmt::format("MPI rank \"{}\" is not a non-negative number", rank_text));
    }
    return mpi(rank);
  }
  fail(text, "unknown scheme");
}

std::string Address::to_string() const {
  switch (kind_) {
    case TransportKind::kTcp:
      if (host_.find(':') != std::string::npos) return fmt::format("tcp://[{}]:{}", host_, port_);
      return fmt::format("tcp://{}:{}", host_, port_);
    case TransportKind::kUnix: return fmt::format("unix://{}", host_);
    case TransportKind::kMpi: return mpi_rank_ ? fmt::format("mpi://{}", *mpi_rank_) : std::string("mpi://");
  }
  return {};
}

}  // namespace demfdm::protocol
