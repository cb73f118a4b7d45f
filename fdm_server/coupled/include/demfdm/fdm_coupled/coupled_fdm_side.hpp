#pragma once
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "demfdm/fdm_coupled/clay_unit_cell.hpp"
#include "demfdm/fdm_coupled/unit_cell_results.hpp"
#include "demfdm/fdm_coupled/unit_cell_scene.hpp"
#include "demfdm/common/h5_file.hpp"
#include "demfdm/fdm_server/fdm_grid_output.hpp"
#include "demfdm/protocol/fdm_session.hpp"

namespace demfdm::fdm_coupled {

// The FDM side of the coupled unit cell (the seed paper's FLAC side). Cycle order, after Itasca's PFC-FLAC
// coupling (one cycle lag, both sides on the same step):
//   FDM cycle n: apply the wall loads the DEM returned for cycle n-1 as nodal forces (split per segment so
//                force and moment are kept) -> step the clay (large strain, step imposed from the DEM's
//                critical step) -> send the interface node velocities (and periodically positions)
//   DEM cycle n: move the walls by v dt -> cycle the particles -> return each wall segment's load
// The footing is rigid and smooth and covers the whole cell: over the clay it is a prescribed velocity of the
// top nodes; over the column it is the DEM's loading-plate wall, moved with the same velocity. The total
// footing load is the clay's reaction plus the column's (the plate segment's load).
class CoupledFdmSide final : public protocol::FdmSessionHandler {
 public:
  struct Options {
    std::string out_dir = ".";
    bool progress_lines = true;  // JSON progress lines on stdout (read by scripts/demfdm)
    bool resume = false;         // continue from the checkpoint named by out_dir/checkpoint.toml
  };
  CoupledFdmSide(const UnitCellScene& scene, const ScenarioTable* scenario, Options options);
  ~CoupledFdmSide() override;

  std::uint64_t offered_capabilities() const override;
  std::uint64_t scenario_hash() const override { return scene_.text_hash; }
  protocol::InterfaceDefinition interface_definition() override;
  void on_interface_ack(const protocol::InterfaceAck& ack, std::uint64_t accepted) override;
  bool prepare_cycle(std::uint64_t cycle, protocol::CycleVelocities& out) override;
  void apply_loads(const protocol::CycleForces& forces) override;
  std::optional<std::string> snapshot_due(std::uint64_t cycle) override;
  // Every coupling.checkpoint_interval cycles: the DEM side writes its checkpoint, then (on its ACK) this side
  // writes its own and out_dir/checkpoint.toml naming the pair, replaced atomically, so a crash at any moment
  // leaves the last complete pair to resume from.
  std::optional<std::string> checkpoint_due(std::uint64_t cycle) override;
  void on_checkpoint_ack(const protocol::CheckpointAck& ack) override;
  bool interrupted() const override;
  void finish(protocol::ShutdownReason reason) override;

  // Runs the cell without a DEM side (untreated clay, or a column-less check): same loop, no loads.
  void run_alone(double time_step);

  double settlement() const { return settlement_; }
  // What finish() wrote to summary.json; none before.
  const std::optional<UnitCellSummary>& written_summary() const { return written_summary_; }
  const fdm::FdmModel& model() const { return cell_.model; }

 private:
  void save_state(std::ostream& out) const;
  void load_state(std::istream& in);
  void resume_from_checkpoint();
  struct ProtocolNode {
    std::int32_t grid_node = -1;  // -1: a virtual node (plate, rigid base) moved by the FDM side itself
    double x = 0.0, y = 0.0;      // position of a virtual node
    bool on_plate = false;
  };
  void build_interface();
  void record(std::uint64_t cycle);
  void maybe_progress(std::uint64_t cycle, bool force);
  UnitCellSummary summarize(const std::string& completion) const;
  std::vector<double> side_x() const;
  std::vector<double> side_y() const;

  UnitCellScene scene_;
  Options options_;
  ClayUnitCell cell_;
  std::unique_ptr<UnitCellResults> results_;
  std::unique_ptr<H5File> grid_file_;                         // fdm.h5: the clay's grid fields
  std::unique_ptr<fdm_server::FdmGridOutput> grid_output_;
  protocol::InterfaceDefinition definition_;
  std::vector<ProtocolNode> nodes_;
  std::vector<std::size_t> side_nodes_;   // protocol node indices of the column side, bottom to top
  std::vector<std::size_t> grid_segments_;  // segments between two grid nodes (loads applied to the clay)
  std::size_t plate_segment_ = 0;
  std::uint64_t accepted_ = 0;
  double dt_ = 0.0;
  double time_ = 0.0;
  double footing_velocity_ = 0.0;  // current, m/s, positive downward
  double settlement_ = 0.0;
  bool loading_ = false;
  std::int64_t held_cycles_ = 0;
  // Loads of the last DEM reply, applied in the next cycle.
  std::vector<std::int32_t> load_nodes_;
  std::vector<double> load_fx_, load_fy_;
  bool have_loads_ = false;
  std::vector<std::int32_t> stiffness_nodes_;
  std::vector<double> stiffness_values_;
  protocol::DemSummary dem_summary_;
  double column_load_ = 0.0;
  double segment_fx_ = 0.0, segment_fy_ = 0.0, applied_fx_ = 0.0, applied_fy_ = 0.0;
  std::size_t next_snapshot_ = 0;
  std::uint64_t snapshots_written_ = 0;
  double max_ratio_loading_ = 0.0;
  double max_mean_ratio_loading_ = 0.0;
  UnitCellHistoryRow last_row_;
  std::chrono::steady_clock::time_point started_, last_progress_;
  std::uint64_t cycles_ = 0;
  std::uint64_t cycle_offset_ = 0;  // cycles before this session (a resumed run)
  std::vector<std::pair<std::string, std::string>> written_checkpoints_;  // (fdm, dem) files of this session
  bool finished_ = false;
  std::optional<UnitCellSummary> written_summary_;
};

}  // namespace demfdm::fdm_coupled
