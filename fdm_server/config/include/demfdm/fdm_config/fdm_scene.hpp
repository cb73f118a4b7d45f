#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "demfdm/common/scenario_table.hpp"
#include "demfdm/fdm/model.hpp"

namespace demfdm::fdm_config {

// A set of boundary nodes named in a scene: nodes on the line x = at, y = at or radius = at (within a
// relative tolerance), optionally limited to from <= other coordinate <= to.
struct NodeSelection {
  std::string name;
  std::string on;  // "x", "y" or "radius"
  double at = 0.0;
  double from = -1e300;
  double to = 1e300;
};

struct VelocityChange {
  std::string boundary;  // name of a [[fdm.boundary]]
  std::uint8_t components = 0;
  double vx = 0.0, vy = 0.0;
};

// One stage of a standalone run: set velocities, then either a fixed number of cycles or a solve to a ratio.
struct Stage {
  std::string name;
  std::vector<VelocityChange> velocities;
  std::int64_t cycles = 0;      // > 0: step this many cycles
  double solve_ratio = 0.0;     // > 0: solve to this unbalanced force ratio
  std::int64_t max_cycles = 1'000'000;
};

struct OutputSpec {
  std::int64_t history_interval = 100;   // cycles
  std::int64_t snapshot_interval = 0;    // cycles; 0: first and last state only
};

// A standalone FDM scene: the model built from [fdm] and the run plan.
struct FdmScene {
  fdm::FdmModel model;
  std::vector<NodeSelection> boundaries;
  std::vector<std::vector<std::int32_t>> boundary_nodes;  // resolved, per boundary
  std::vector<Stage> stages;
  OutputSpec output;
  std::string text;          // scene text (stored as an attribute)
  std::uint64_t text_hash = 0;
};

// Reads the scene; every error is a demfdm::ScenarioError naming the file, the key, the value and what is
// allowed (unknown keys included).
FdmScene read_fdm_scene(const ScenarioTable& root);

}  // namespace demfdm::fdm_config
