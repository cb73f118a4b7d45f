#pragma once
#include <stdexcept>
#include <string>

namespace demfdm {

// A scenario file (or built-in scene) that cannot be used as given: unreadable, malformed TOML, a value of the
// wrong type, out of range or not in the allowed set, a missing required key or a key nobody reads.
// what() is the full user-facing text, always starting with "scenario error: " and naming the source
// (file path or built-in scene name); runners print it and exit with kExitUsageError (2).
class ScenarioError : public std::runtime_error {
 public:
  // `detail` is the text after "scenario error: ", e.g. "scenarios/x.toml: missing required key 'fdm.grid.height'".
  explicit ScenarioError(const std::string& detail) : std::runtime_error("scenario error: " + detail) {}
};

}  // namespace demfdm
