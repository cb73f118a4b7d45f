#pragma once
#include <span>
#include <memory>
#include <string>
#include <vector>

#include "demfdm/common/h5_file.hpp"
#include "demfdm/common/history_writer.hpp"
#include "demfdm/common/scenario_table.hpp"
#include "demfdm/common/xdmf_writer.hpp"
#include "demfdm/dem/model.hpp"

namespace demfdm::dem_server {

// Output of a DEM run in one directory: dem.h5 (provenance attributes, /history, /snapshots/NNNNNN with
// balls, contacts with forces and walls, /results attributes), dem.xmf for ParaView (particle series, rewritten
// after each snapshot). Flushed after every snapshot. (Standalone restart files: run_checkpoint.hpp.)
//
// Snapshot datasets (per /snapshots/NNNNNN): balls/{id, position [N,3], radius, velocity [N,3], omega},
// contacts/{first, second, with_wall, point [C,2], normal [C,2], normal_force, shear_force}, walls/{node_position
// [M,2], segment_nodes [S,2], segment_group, force [S,2], moment}.
class DemOutput {
 public:
  DemOutput(const std::string& out_dir, const ScenarioTable& scenario, std::vector<std::string> history_columns);
  void write_snapshot(const dem::Model& model);
  void append_history(std::initializer_list<double> row) { history_->append(row); }
  void append_history(std::span<const double> row) { history_->append(row); }
  void set_result(const std::string& name, double value);
  // DIR/checkpoint.bin: the model alone (Model::save), as the coupled mode writes it on request.
  void write_checkpoint(const dem::Model& model);
  void flush();
  const std::string& directory() const { return out_dir_; }

 private:
  std::string out_dir_;
  H5File file_;
  std::unique_ptr<HistoryWriter> history_;
  // dem.xmf: the balls, the contact network (a line per contact, its forces on the line) and the walls, per
  // snapshot, as three collections ParaView opens side by side (a snapshot without contacts has no network).
  std::vector<XdmfParticleStep> steps_;
  std::vector<XdmfLineStep> contact_steps_;
  std::vector<XdmfLineStep> wall_steps_;
  std::uint64_t snapshot_count_ = 0;
};

}  // namespace demfdm::dem_server
