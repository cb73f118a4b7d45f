#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "demfdm/dem/model.hpp"
#include "demfdm/dem/random_stream.hpp"

namespace demfdm::dem_server {

// A standalone run's restart file: the scenario it belongs to (hash), the scene, where the loading phase began,
// the random stream, the scene's own loop state and the complete model (Model::save). Restarting from it
// continues the loading phase bitwise identically.
struct RunCheckpoint {
  std::string scene;
  std::uint64_t scenario_hash = 0;
  std::uint64_t loading_start_cycle = 0;
  std::string random_state;        // std::mt19937_64 text state
  std::vector<double> scene_state;
  std::string model_bytes;         // Model::save
};

RunCheckpoint make_run_checkpoint(const std::string& scene, std::uint64_t scenario_hash,
                                  std::uint64_t loading_start_cycle, const dem::RandomStream& random,
                                  std::vector<double> scene_state, const dem::Model& model);
void write_run_checkpoint(const std::string& path, const RunCheckpoint& checkpoint);
// Throws std::runtime_error naming the file when it is missing, truncated or not a run checkpoint.
RunCheckpoint read_run_checkpoint(const std::string& path);
dem::Model model_of(const RunCheckpoint& checkpoint);
void restore_random(const RunCheckpoint& checkpoint, dem::RandomStream& random);

}  // namespace demfdm::dem_server
