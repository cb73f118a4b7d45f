#pragma once
#include <stdexcept>
#include <string>

namespace demfdm {

// The lock of an output directory: DIR/.lock held with flock(2) for the life of this object. The orchestrator
// (scripts/demfdm) holds it exclusively for a run, resume or sweep; a server given --out takes it as well:
//   shared     the coupled mode: the two sides of one session share their --out;
//   exclusive  a standalone run (`dem_server run`, `fdm_server run`).
// A server whose ancestor (the orchestrator that started it, also through mpirun) holds the lock goes on
// without taking it. The kernel releases a flock when its holder dies, so a dead run's lock is free.
class OutputDirInUse : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OutputDirLock {
 public:
  enum class Mode { kShared, kExclusive };

  // Takes DIR/.lock (DIR must exist). Throws OutputDirInUse naming DIR and the holders' pids when another
  // process holds it and is not our ancestor, or when the lock file cannot be created (naming the error).
  OutputDirLock(const std::string& dir, Mode mode);
  ~OutputDirLock();
  OutputDirLock(const OutputDirLock&) = delete;
  OutputDirLock& operator=(const OutputDirLock&) = delete;

  // True when we hold it ourselves, false when an ancestor holds it for us.
  bool held() const noexcept { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace demfdm
