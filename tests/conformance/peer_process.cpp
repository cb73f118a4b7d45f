#include "peer_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace demfdm::conformance {
namespace {

std::string single_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace

PeerProcess::PeerProcess(const std::string& command, const std::vector<std::string>& args) {
  std::string line = command;
  for (const auto& a : args) {
    line += ' ';  // appended in two steps: GCC 12 flags `" " + std::string` with a false -Wrestrict
    line += single_quoted(a);
  }
  std::string path_template =
      (std::filesystem::temp_directory_path() / "demfdm_conformance_stderr_XXXXXX").string();
  const int fd = mkstemp(path_template.data());
  if (fd < 0) throw std::runtime_error("cannot create a temporary file for the peer's stderr");
  stderr_path_ = path_template;

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fd, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  // Own process group, so a kill reaches whatever the shell started.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  const char* argv[] = {"/bin/sh", "-c", line.c_str(), nullptr};
  const int rc = posix_spawn(&pid_, "/bin/sh", &actions, &attr, const_cast<char* const*>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(fd);
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("cannot start peer command: " + line);
  }
}

PeerProcess::~PeerProcess() {
  wait(std::chrono::milliseconds(0));
  if (!stderr_path_.empty()) ::unlink(stderr_path_.c_str());
}

bool PeerProcess::running() {
  if (exit_ || pid_ < 0) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == 0) return true;
  PeerExit e;
  if (r == pid_) {
    e.exited = WIFEXITED(status);
    e.code = e.exited ? WEXITSTATUS(status) : -1;
    e.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  }
  std::ifstream f(stderr_path_);
  std::stringstream s;
  s << f.rdbuf();
  e.stderr_text = s.str();
  exit_ = e;
  return false;
}

PeerExit PeerProcess::wait(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= deadline) {
      ::kill(-pid_, SIGKILL);
      ::kill(pid_, SIGKILL);
      int status = 0;
      waitpid(pid_, &status, 0);
      PeerExit e;
      e.exited = false;
      e.signal = SIGKILL;
      std::ifstream f(stderr_path_);
      std::stringstream s;
      s << f.rdbuf();
      e.stderr_text = s.str();
      exit_ = e;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return exit_.value_or(PeerExit{});
}

}  // namespace demfdm::conformance
