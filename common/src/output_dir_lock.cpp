#include "demfdm/common/output_dir_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include <fmt/format.h>

namespace demfdm {
namespace {

// Pids holding a flock on the file `fd` is open on, from /proc/locks ("1: FLOCK  ADVISORY  WRITE 12030
// fe:00:10953911 0 EOF": device major and minor in hex, then the inode). Empty when unknown.
std::vector<long> flock_holders(int fd) {
  struct stat st{};
  std::vector<long> pids;
  if (fstat(fd, &st) != 0) return pids;
  std::ifstream locks("/proc/locks");
  std::string line;
  while (std::getline(locks, line)) {
    std::istringstream fields(line);
    std::string index, kind, advisory, access, where;
    long pid = 0;
    if (!(fields >> index >> kind >> advisory >> access >> pid >> where) || kind != "FLOCK") continue;
    unsigned major_id = 0, minor_id = 0;
    unsigned long long inode = 0;
    if (std::sscanf(where.c_str(), "%x:%x:%llu", &major_id, &minor_id, &inode) != 3) continue;
    if (major_id == major(st.st_dev) && minor_id == minor(st.st_dev) && inode == st.st_ino) pids.push_back(pid);
  }
  return pids;
}

long parent_of(long pid) {
  // /proc/PID/stat: "pid (comm) state ppid ..."; comm may hold spaces and parentheses: read after the last ')'.
  std::ifstream f(fmt::format("/proc/{}/stat", pid));
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream rest(text.substr(close + 1));
  std::string state;
  long ppid = 0;
  rest >> state >> ppid;
  return ppid;
}

bool is_ancestor(long pid) {
  for (long p = parent_of(getpid()); p > 1; p = parent_of(p)) {
    if (p == pid) return true;
  }
  return false;
}

}  // namespace

OutputDirLock::OutputDirLock(const std::string& dir, Mode mode) {
  const std::string path = dir + "/.lock";
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw OutputDirInUse(fmt::format("cannot create the lock file '{}' of output directory '{}': {}", path, dir,
                                     std::strerror(errno)));
  }
  if (::flock(fd, (mode == Mode::kShared ? LOCK_SH : LOCK_EX) | LOCK_NB) == 0) {
    fd_ = fd;
    return;
  }
  const int error = errno;
  const std::vector<long> holders = flock_holders(fd);
  ::close(fd);
  if (error != EWOULDBLOCK) {
    throw OutputDirInUse(fmt::format("cannot lock '{}': {}", path, std::strerror(error)));
  }
  for (const long pid : holders) {
    if (is_ancestor(pid)) return;  // the orchestrator that started us holds it for the run
  }
  std::string who = holders.empty() ? "another process" : holders.size() == 1 ? "pid " : "pids ";
  for (std::size_t i = 0; i < holders.size(); ++i) who += fmt::format("{}{}", i ? ", " : "", holders[i]);
  throw OutputDirInUse(fmt::format("output directory '{}' is in use by another run ({}); wait for it to end or "
                                   "choose another directory", dir, who));
}

OutputDirLock::~OutputDirLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace demfdm
