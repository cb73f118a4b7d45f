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
// With coupling.mode = "concurrent" (SPEC.md capability concurrent_exchange) the FDM computes cycle n+1 while
// the DEM computes cycle n, so FDM cycle n applies the loads of DEM cycle n-2: two cycles old instead of one.
// The interface then answers a wall displacement a cycle later: a spring lagged by two steps, which the
// node-stiffness mass scaling (stiffness_factor) and the local damping have to keep from growing. Measured
// (README, "Concurrent coupling"): both the default and the small cell run stably with the serial defaults,
// and the load-settlement curve moves by less than a 12 % smaller step moves it. The last two replies are kept
// per cycle (loads_) and split when they act, so a checkpoint or snapshot, which waits for the outstanding
// reply, changes nothing.
// The footing is rigid and smooth and covers the whole cell: over the clay it is a prescribed velocity of the
// top nodes; over the column it is the DEM's loading-plate wall, moved with the same velocity. The total
// footing load is the clay's reaction plus the column's (the plate segment's load).
class CoupledFdmSide final : public protocol::FdmSessionHandler {
 public:
  struct Options {
    std::string out_dir;  // empty: write no files (a server started without --out)
    bool progress_lines = true;  // JSON progress lines on stdout (read by scripts/demfdm)
    bool resume = false;         // continue from the checkpoint named by out_dir/checkpoint.toml
  };
  CoupledFdmSide(const UnitCellScene& scene, const ScenarioTable* scenario, Options options);
  ~CoupledFdmSide() override;

  std::uint64_t offered_capabilities() const override;
  std::uint64_t required_capabilities() const override;
  std::uint64_t scenario_hash() const override { return scene_.text_hash; }
  protocol::InterfaceDefinition interface_definition() override;
  void on_interface_ack(const protocol::InterfaceAck& ack, std::uint64_t accepted) override;
  bool prepare_cycle(std::uint64_t cycle, protocol::CycleVelocities& out) override;
  void apply_loads(const protocol::CycleForces& forces) override;
  void on_traffic(const protocol::ChannelTraffic& total, const protocol::ChannelTraffic& cycling) override {
    traffic_ = total;
    cycle_traffic_ = cycling;
  }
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

  // The channel of the session, for its byte counts at a checkpoint (none: the counts of the last on_traffic).
  void attach_channel(const protocol::Channel* channel) { channel_ = channel; }

  double settlement() const { return settlement_; }
  // What finish() wrote to summary.json; none before.
  const std::optional<UnitCellSummary>& written_summary() const { return written_summary_; }
  const fdm::FdmModel& model() const { return cell_.model; }

 private:
  void save_state(std::ostream& out) const;
  void load_state(std::istream& in);
  void resume_from_checkpoint();
  void open_output(const ScenarioTable* scenario);
  double session_wall_time() const;
  struct ProtocolNode {
    std::int32_t grid_node = -1;  // -1: a virtual node (plate, rigid base) moved by the FDM side itself
    double x = 0.0, y = 0.0;      // position of a virtual node
    bool on_plate = false;
  };
  void build_interface();
  // The clay's part of the history row of `cycle`, taken right after its step; record() completes it with
  // the DEM's reply to that cycle (which in concurrent mode arrives after the next cycle's step).
  void measure_clay(std::uint64_t cycle);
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
  // Nodal loads (and node stiffness) of a DEM reply, applied exchange_lag_ cycles after the cycle it answers.
  struct InterfaceLoads {
    bool valid = false;
    std::uint64_t cycle = 0;  // the cycle (from the start of the run) the reply answered
    std::vector<double> fx, fy;
    std::vector<std::int32_t> stiffness_nodes;
    std::vector<double> stiffness_values;
    protocol::CycleForces reply;  // concurrent mode: the reply itself, split again when it acts
  };
  void split_loads(const protocol::CycleForces& reply, InterfaceLoads& loads) const;
  void save_loads(std::ostream& out, const InterfaceLoads& loads) const;
  void load_loads(std::istream& in, InterfaceLoads& loads, std::uint64_t cycle);
  std::vector<std::int32_t> load_nodes_;
  InterfaceLoads loads_[2];       // the last two replies, at index cycle % 2
  std::uint64_t exchange_lag_ = 1;  // 1 serial, 2 concurrent (set from the handshake)
  // Clay part of the history rows of the last two cycles, at index cycle % 2.
  struct ClayPart {
    UnitCellHistoryRow row;
    bool sample = false;  // a row written to the history (not only kept as last_row_)
  };
  ClayPart clay_rows_[2];
  protocol::ChannelTraffic traffic_, cycle_traffic_;
  const protocol::Channel* channel_ = nullptr;
  // The launches before this one, up to the checkpoint it resumes (checkpoint.toml); zero for a fresh run.
  struct EarlierLaunches {
    double wall_time = 0.0;
    std::uint64_t bytes_sent = 0, bytes_received = 0;
  } earlier_;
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
