#include "demfdm/fdm_coupled/checkpoint_pairs.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "demfdm/common/text_hash.hpp"
#include "demfdm/protocol/server_command_line.hpp"

namespace demfdm::fdm_coupled {

std::string CheckpointPairs::index_path() const { return (std::filesystem::path(out_dir_) / "checkpoint.toml").string(); }

std::string CheckpointPairs::write_fdm_file(std::uint64_t cycle, const std::function<void(std::ostream&)>& write) const {
  const auto dir = std::filesystem::path(out_dir_);
  const std::string name = fmt::format("fdm_checkpoint_cycle-{:010d}.bin", cycle);
  {
    std::ofstream out(dir / (name + ".tmp"), std::ios::binary);
    write(out);
    if (!out) throw std::runtime_error("cannot write " + (dir / name).string());
  }
  std::filesystem::rename(dir / (name + ".tmp"), dir / name);
  return name;
}

void CheckpointPairs::commit(std::uint64_t cycle, const std::string& fdm_name, const std::string& dem_path,
                             std::uint64_t scenario_hash, const RunTotals& totals) {
  const std::string dem_name = std::filesystem::path(dem_path).filename().string();
  {
    std::ofstream index(index_path() + ".tmp");
    index << "# The last complete checkpoint pair of this run (scripts/demfdm resume DIR continues from it).\n"
          << "cycle = " << cycle << "\n"
          << "fdm = \"" << fdm_name << "\"\n"
          << "dem = \"" << dem_name << "\"\n"
          << "# The scenario it continues (FNV-1a 64 of the scenario text): a resume with another one is refused.\n"
          << "scenario_hash = \"" << hash_hex(scenario_hash) << "\"\n"
          << "# The run so far, over all its launches (the summary of a resumed run adds its own).\n"
          << fmt::format("wall_time_s = {}\nbytes_sent = {}\nbytes_received = {}\n", totals.wall_time,
                         totals.bytes_sent, totals.bytes_received);
    if (!index) throw std::runtime_error("cannot write " + index_path() + ".tmp");
  }
  std::filesystem::rename(index_path() + ".tmp", index_path());
  const auto dir = std::filesystem::path(out_dir_);
  written_.push_back({fdm_name, dem_name});
  while (written_.size() > 2) {
    std::error_code ec;
    std::filesystem::remove(dir / written_.front().first, ec);
    std::filesystem::remove(dir / written_.front().second, ec);
    written_.erase(written_.begin());
  }
}

CheckpointPairs::ResumePoint CheckpointPairs::fdm_file_to_resume(std::uint64_t scenario_hash,
                                                                 const std::string& scenario_source) const {
  if (out_dir_.empty()) throw protocol::UsageError("--resume needs --out DIR (the run's directory)");
  const auto path = index_path();
  toml::table index;
  try {
    index = toml::parse_file(path);
  } catch (const std::exception& e) {
    throw protocol::UsageError(fmt::format("cannot resume: no readable checkpoint index '{}' ({})", path, e.what()));
  }
  const auto fdm_name = index["fdm"].value<std::string>();
  if (!fdm_name) throw protocol::UsageError(fmt::format("cannot resume: '{}' names no fdm checkpoint", path));
  if (const auto recorded = index["scenario_hash"].value<std::string>();
      recorded && *recorded != hash_hex(scenario_hash)) {
    throw protocol::UsageError(fmt::format("cannot resume: {} is not the scenario the checkpoint was written with "
                                           "(scenario hash {}, checkpoint's {})",
                                           scenario_source, hash_hex(scenario_hash), *recorded));
  }
  ResumePoint point;
  point.fdm_path = (std::filesystem::path(out_dir_) / *fdm_name).string();
  point.earlier.wall_time = index["wall_time_s"].value_or(0.0);
  point.earlier.bytes_sent = static_cast<std::uint64_t>(index["bytes_sent"].value_or(std::int64_t{0}));
  point.earlier.bytes_received = static_cast<std::uint64_t>(index["bytes_received"].value_or(std::int64_t{0}));
  return point;
}

}  // namespace demfdm::fdm_coupled
