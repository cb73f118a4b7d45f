#include "demfdm/protocol/server_command_line.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "demfdm/core/exit_codes.hpp"
#include "demfdm/protocol/address.hpp"
#include "demfdm/protocol/transport_factory.hpp"

namespace demfdm::protocol {

void add_server_options(CLI::App& app, ServerOptions& o) {
  auto* listen = app.add_option("--listen", o.listen, "serve on ADDR (tcp://HOST:PORT, unix:///PATH, mpi://)");
  auto* connect = app.add_option("--connect", o.connect, "connect to a peer listening on ADDR");
  listen->excludes(connect);
  app.add_option("--token-file", o.token_file, "file holding the session token (both sides must use the same)");
  app.add_option("--io-timeout", o.io_timeout_seconds, "seconds a silent peer is tolerated (default 30)")
      ->check(CLI::Range(0.05, 86400.0));
  app.add_option("--scene", o.scene, "scenario file (default: the built-in default scene)");
  app.add_option("--out", o.out_dir, "directory for this side's output files (default: .)");
  app.add_flag("--resume", o.resume, "continue from the last checkpoint in --out (DIR/checkpoint.toml)");
}

std::string read_token(const std::string& path) {
  if (path.empty()) return {};
  std::ifstream f(path);
  if (!f) throw UsageError(fmt::format("cannot read token file '{}'", path));
  std::string line;
  std::getline(f, line);
  const auto b = line.find_first_not_of(" \t\r\n");
  const auto e = line.find_last_not_of(" \t\r\n");
  std::string token = b == std::string::npos ? std::string() : line.substr(b, e - b + 1);
  if (token.size() > kMaxShortString) {
    throw UsageError(fmt::format("token in '{}' is {} bytes long; at most {} are allowed", path, token.size(),
                                 kMaxShortString));
  }
  return token;
}

void ensure_out_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw UsageError(fmt::format("cannot create output directory '{}': {}", dir, ec.message()));
}

std::unique_ptr<Channel> open_channel(const ServerOptions& o, const TransportOpener& open_transport) {
  if (open_transport) return std::make_unique<Channel>(open_transport(), o.io_timeout());
  if (o.listen.empty() == o.connect.empty()) {
    throw UsageError("give exactly one of --listen ADDR or --connect ADDR");
  }
  std::unique_ptr<Transport> transport;
  try {
    if (!o.listen.empty()) {
      transport = accept_one(Address::parse(o.listen), o.io_timeout());
    } else {
      transport = connect_to(Address::parse(o.connect), o.io_timeout());
    }
  } catch (const AddressError& e) {
    throw UsageError(e.what());
  }
  return std::make_unique<Channel>(std::move(transport), o.io_timeout());
}

std::string protocol_error_line(const ProtocolError& e) {
  std::string what = e.what();
  if (e.has_cycle() && e.cycle() > 0 && what.find("cycle") == std::string::npos) {
    what += fmt::format(" at cycle {}", e.cycle());
  }
  return "error: " + what;
}

int report_protocol_failure(Channel* channel, const ProtocolError& e) noexcept {
  const bool from_peer = dynamic_cast<const PeerReportedError*>(&e) != nullptr;
  const bool link_gone = e.code() == ErrorCode::kPeerClosed || e.code() == ErrorCode::kTruncated;
  if (channel && !from_peer && !link_gone) {
    channel->try_send_error(e.code(), e.has_cycle() ? e.cycle() : 0, e.what());
  }
  std::fprintf(stderr, "%s\n", protocol_error_line(e).c_str());
  std::fflush(stderr);
  return kExitProtocolError;
}

}  // namespace demfdm::protocol

namespace demfdm::protocol {

std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return kExitSuccess;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return kExitSuccess;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "error: %s\nRun with --help for usage.\n", e.what());
    return kExitUsageError;
  }
  return std::nullopt;
}

int run_server_session(const ServerOptions& options, const std::function<void(Channel&)>& session,
                       const TransportOpener& open_transport) {
  std::unique_ptr<Channel> channel;
  try {
    channel = open_channel(options, open_transport);
    session(*channel);
    return kExitSuccess;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsageError;
  } catch (const ProtocolError& e) {
    return report_protocol_failure(channel.get(), e);
  } catch (const std::exception& e) {
    if (channel) channel->try_send_error(ErrorCode::kPeerFailure, 0, e.what());
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitRuntimeFailure;
  }
}

}  // namespace demfdm::protocol
