#pragma once
// The implementation under test, as a child process started afresh for one check (--spawn), or nothing
// (--connect: the user started it). Its stderr goes to a file so a check can look for its `error:` line.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace demfdm::conformance {

struct PeerExit {
  bool exited = false;     // false: still running at the deadline (then killed) or never started
  int code = -1;           // exit code when exited normally
  int signal = 0;          // terminating signal, if any
  std::string stderr_text;
};

class PeerProcess {
 public:
  // Starts `/bin/sh -c "COMMAND ARGS..."` with the arguments appended (each single-quoted).
  PeerProcess(const std::string& command, const std::vector<std::string>& args);
  ~PeerProcess();
  PeerProcess(const PeerProcess&) = delete;
  PeerProcess& operator=(const PeerProcess&) = delete;

  // Waits up to `timeout` for the process to end; kills it (SIGKILL) after that. Idempotent.
  PeerExit wait(std::chrono::milliseconds timeout);
  // True while the process runs.
  bool running();

 private:
  int pid_ = -1;
  std::string stderr_path_;
  std::optional<PeerExit> exit_;
};

}  // namespace demfdm::conformance
