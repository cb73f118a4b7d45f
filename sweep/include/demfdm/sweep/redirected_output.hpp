#pragma once
#include <string>

namespace demfdm::sweep {

// While alive, this process's stdout and stderr (file descriptors 1 and 2, so also what the servers print
// with printf) go to the file `path` (created or truncated): each variant's side writes its own DIR/<variant>/
// dem.log or fdm.log, as in a single run. The destructor flushes and restores both.
class RedirectedOutput {
 public:
  explicit RedirectedOutput(const std::string& path);  // throws std::runtime_error naming the file
  ~RedirectedOutput();
  RedirectedOutput(const RedirectedOutput&) = delete;
  RedirectedOutput& operator=(const RedirectedOutput&) = delete;

 private:
  int saved_stdout_ = -1;
  int saved_stderr_ = -1;
};

}  // namespace demfdm::sweep
