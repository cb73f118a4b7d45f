#pragma once

namespace demfdm {
// Exit codes shared by every executable (fixed by the protocol issue; other tools rely on them).
enum ExitCode : int {
  kExitSuccess = 0,        // run completed
  kExitRuntimeFailure = 1, // numerical or runtime failure, e.g. instability detected
  kExitUsageError = 2,     // bad command line or scenario
  kExitProtocolError = 3,  // protocol violation or peer failure
};
}  // namespace demfdm
