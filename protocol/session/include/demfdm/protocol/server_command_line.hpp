#pragma once
#include <CLI/CLI.hpp>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "demfdm/protocol/channel.hpp"

namespace demfdm::protocol {

// The command line every server and mock shares (SPEC.md section 8; fixed because other tools rely on it):
//   --listen ADDR | --connect ADDR, --token-file PATH, --io-timeout SECONDS (default 30), --scene FILE,
//   --out DIR (where a server writes its own output in a coupled run; without it, it writes no files).
struct ServerOptions {
  std::string listen;
  std::string connect;
  std::string token_file;
  double io_timeout_seconds = 30.0;
  std::string scene;
  std::string out_dir;  // empty: no output files (a conformance run, SPEC.md section 8)
  bool resume = false;  // continue from the last checkpoint in out_dir (the orchestrator's `resume`)

  std::chrono::milliseconds io_timeout() const {
    return std::chrono::milliseconds(static_cast<long long>(io_timeout_seconds * 1000.0));
  }
};

// A usage error found after parsing (exit code 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void add_server_options(CLI::App& app, ServerOptions& options);

// Reads a session token (SPEC.md section 4): the file's first line, surrounding blanks removed, 1 to 256
// bytes. The file must be a regular file that group and others cannot access. Throws UsageError naming the
// file (and its mode) when it is missing, not a regular file, accessible to others, or holds no token; an
// empty `path` (no --token-file) is a UsageError too: the empty token is never valid.
std::string read_token(const std::string& path);

// Creates --out DIR (and parents) if missing; throws UsageError naming the directory when it cannot.
void ensure_out_dir(const std::string& dir);

// Opens the transport of one coupled session when the caller has it at hand already (demfdm_sweep: the MPI
// transport of a pair communicator) instead of the --listen/--connect address of the options.
using TransportOpener = std::function<std::unique_ptr<Transport>()>;

// Listens (accepting one peer within the I/O timeout) or connects (retrying until the timeout), per the
// options; or, given `open_transport`, takes the transport it returns (--listen/--connect are then ignored).
// Throws UsageError when neither or both of --listen/--connect are given or the address is bad.
std::unique_ptr<Channel> open_channel(const ServerOptions& options, const TransportOpener& open_transport = {});

// The one stderr line for a protocol fault: "error: <what>" (with " at cycle N" when the message does not
// already name the cycle).
std::string protocol_error_line(const ProtocolError& error);

// What a server does on a protocol fault: send an ERROR frame unless the peer sent one (or the channel is
// gone), print the `error:` line, and return exit code 3.
int report_protocol_failure(Channel* channel, const ProtocolError& error) noexcept;

}  // namespace demfdm::protocol

namespace demfdm::protocol {

// Parses the command line; returns the exit code to stop with (0 after --help, 2 on a usage error, with the
// message on stderr), or nothing to go on.
std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv);

// The guarded body of every server's and mock's coupled mode: opens the channel per `options`, runs
// `session` on it, and maps every way out to the fixed exit codes, reporting each fault exactly once:
//   0 the session ended in order;
//   1 a numerical or runtime failure (any other std::exception: an ERROR frame `peer_failure` goes to the
//     peer and an `error:` line to stderr);
//   2 a usage error (UsageError, before or while connecting);
//   3 a protocol or peer fault (ProtocolError: report_protocol_failure).
// The channel is opened by open_channel(options, open_transport), except for --listen on tcp:// or unix://:
// then connections are accepted until one completes the handshake (each gets min(io-timeout, 5 s) for its
// handshake frame; one that fails or stalls it is answered with ERROR, closed, and reported by a `warning:`
// line), within the I/O timeout from the start of listening (SPEC.md section 4, "Listening side"). So
// `session` must start with the handshake and do nothing before it that it could not do again.
int run_server_session(const ServerOptions& options, const std::function<void(Channel&)>& session,
                       const TransportOpener& open_transport = {});

}  // namespace demfdm::protocol
