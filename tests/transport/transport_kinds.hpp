#pragma once
// How the stream-transport tests open connections of each kind.
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>

#include "demfdm/protocol/transport_factory.hpp"

namespace demfdm::protocol::transport_test {

struct TcpKind {
  static Address listen_address() { return Address::parse("tcp://127.0.0.1:0"); }
  // A port that was free a moment ago (the kernel hands out ephemeral ports in turn, so it stays free).
  static Address free_address() {
    auto listener = listen_on(listen_address());
    auto address = listener->bound_address();
    listener->close();
    return address;
  }
};

struct UnixKind {
  static Address listen_address() { return free_address(); }
  // A fresh socket path in the temporary directory, unique per process and call.
  static Address free_address() {
    static std::atomic<int> counter{0};
    const auto path = std::filesystem::temp_directory_path() /
                      fmt::format("demfdm-transport-{}-{}.sock", ::getpid(), counter++);
    std::filesystem::remove(path);
    return Address::unix_socket(path.string());
  }
};

struct Pair {
  std::unique_ptr<Transport> listening;
  std::unique_ptr<Transport> connecting;
};

// The kernel completes a connection to a listening socket before accept(), so one thread can do both.
template <typename Kind>
Pair open_pair(const TransportOptions& options = {}) {
  auto listener = listen_on(Kind::listen_address(), options);
  Pair pair;
  pair.connecting = connect_to(listener->bound_address(), std::chrono::seconds(5), options);
  pair.listening = listener->accept(std::chrono::seconds(5));
  return pair;
}

}  // namespace demfdm::protocol::transport_test
