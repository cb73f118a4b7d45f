#include "demfdm/fdm_coupled/coupled_fdm_side.hpp"

#include "demfdm/fdm_coupled/bulging_profile.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <filesystem>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "demfdm/common/run_metadata.hpp"
#include "demfdm/common/text_hash.hpp"
#include "demfdm/common/stop_signal.hpp"
#include "demfdm/fdm/boundary_conditions.hpp"
#include "demfdm/fdm/checkpoint.hpp"
#include "demfdm/fdm/coupling.hpp"
#include "demfdm/fdm/measurement.hpp"
#include "demfdm/fdm/segment_load.hpp"
#include "demfdm/protocol/server_command_line.hpp"
#include "demfdm/fdm/solver.hpp"

namespace demfdm::fdm_coupled {

using protocol::BoundaryKind;

CoupledFdmSide::CoupledFdmSide(const UnitCellScene& scene, const ScenarioTable* scenario, Options options)
    : scene_(scene), options_(std::move(options)), cell_(build_clay_unit_cell(scene)) {
  build_interface();
  // A resume reads and checks its whole checkpoint before any file of out_dir changes: a refused resume
  // leaves the directory as it was.
  if (options_.resume) resume_from_checkpoint();
  if (!options_.out_dir.empty()) open_output(scenario);  // without --out: no files (SPEC.md section 8)
  started_ = last_progress_ = std::chrono::steady_clock::now();
}

void CoupledFdmSide::open_output(const ScenarioTable* scenario) {
  const auto dir = std::filesystem::path(options_.out_dir);
  if (options_.resume) {
    // Keep the interrupted run's files: their history up to the checkpoint is copied into the new ones.
    for (const char* f : {"results", "fdm"}) {
      if (std::filesystem::exists(dir / (std::string(f) + ".h5"))) {
        std::filesystem::rename(dir / (std::string(f) + ".h5"), dir / (std::string(f) + ".before_resume.h5"));
      }
    }
  }
  results_ = std::make_unique<UnitCellResults>(options_.out_dir, scene_, scenario);
  grid_file_ = std::make_unique<H5File>(H5File::create((dir / "fdm.h5").string()));
  if (scenario) stamp_run_metadata(*grid_file_, *scenario, "fdm");
  grid_output_ = std::make_unique<fdm_server::FdmGridOutput>(*grid_file_, (dir / "fdm.xdmf").string(), "fdm.h5",
                                                             cell_.model);
  grid_output_->snapshot(cell_.model);
  // The history up to the checkpoint comes along into the new results.h5; the old file is kept beside it.
  if (options_.resume) results_->copy_history_until(options_.out_dir, static_cast<double>(cycle_offset_));
}

CoupledFdmSide::~CoupledFdmSide() = default;

std::uint64_t CoupledFdmSide::offered_capabilities() const {
  std::uint64_t c = protocol::capability::kSnapshot;
  // Checkpoints need a directory to land in.
  if (scene_.coupling.checkpoint_interval > 0 && results_) c |= protocol::capability::kCheckpoint;
  if (scene_.coupling.use_node_stiffness) c |= protocol::capability::kNodeStiffness;
  if (scene_.coupling.mode == CouplingMode::concurrent) c |= protocol::capability::kConcurrentExchange;
  return c;
}

// coupling.mode = "concurrent" is not quietly run serial against a DEM side that cannot overlap.
std::uint64_t CoupledFdmSide::required_capabilities() const {
  return scene_.coupling.mode == CouplingMode::concurrent ? protocol::capability::kConcurrentExchange : 0;
}

// Protocol nodes: the clay's interface nodes walked so that the column lies on the left of every segment
// (SPEC.md 5.4), i.e. from the base (or the tip on the axis) up the column side, then the loading plate's two
// virtual nodes over the column, the symmetry axis and, for an end-bearing column, the rigid base's corner.
void CoupledFdmSide::build_interface() {
  if (!scene_.cell.has_column()) return;
  const auto& mesh = cell_.mesh;
  const auto& grid = cell_.mesh.grid;
  auto& d = definition_;
  d.thickness = scene_.cell.thickness;
  d.time_step = 1.0;
  auto add = [&](ProtocolNode n, std::uint32_t id) {
    nodes_.push_back(n);
    d.node_id.push_back(id);
    d.node_x.push_back(n.grid_node >= 0 ? grid.x[n.grid_node] : n.x);
    d.node_y.push_back(n.grid_node >= 0 ? grid.y[n.grid_node] : n.y);
    return nodes_.size() - 1;
  };
  auto segment = [&](std::size_t a, std::size_t b, BoundaryKind k) {
    d.segment_a.push_back(static_cast<std::uint32_t>(a));
    d.segment_b.push_back(static_cast<std::uint32_t>(b));
    d.segment_boundary.push_back(k);
    return d.segment_a.size() - 1;
  };
  // mesh.interface_nodes runs from the top of the side down (and along the base to the axis): reverse it.
  std::vector<std::int32_t> chain(mesh.interface_nodes.rbegin(), mesh.interface_nodes.rend());
  for (auto g : chain) add({g, 0, 0, false}, static_cast<std::uint32_t>(g));
  const double b = scene_.cell.plane_strain.column_half_width;
  const double h = scene_.cell.height;
  for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
    const bool on_side = std::abs(grid.x[chain[k]] - b) < 1e-12 * (1 + b) &&
                         std::abs(grid.x[chain[k + 1]] - b) < 1e-12 * (1 + b);
    grid_segments_.push_back(segment(k, k + 1, on_side ? BoundaryKind::kColumnSide : BoundaryKind::kColumnBase));
    if (on_side) {
      if (side_nodes_.empty() || side_nodes_.back() != k) side_nodes_.push_back(k);
      side_nodes_.push_back(k + 1);
    }
  }
  const auto virtual_id = [&](std::uint32_t k) { return static_cast<std::uint32_t>(grid.node_count()) + k; };
  const auto plate_right = add({-1, b, h, true}, virtual_id(0));
  const auto plate_left = add({-1, 0.0, h, true}, virtual_id(1));
  plate_segment_ = segment(plate_right, plate_left, BoundaryKind::kLoadingPlate);
  if (scene_.cell.end_bearing()) {
    const auto corner = add({-1, 0.0, 0.0, false}, virtual_id(2));
    segment(plate_left, corner, BoundaryKind::kSymmetryAxis);
    segment(corner, 0, BoundaryKind::kRigidBase);
  } else {
    segment(plate_left, 0, BoundaryKind::kSymmetryAxis);
  }
  // Every grid node of the chain receives loads.
  load_nodes_.assign(chain.begin(), chain.end());
  for (auto& l : loads_) {
    l.fx.assign(chain.size(), 0.0);
    l.fy.assign(chain.size(), 0.0);
  }
}

protocol::InterfaceDefinition CoupledFdmSide::interface_definition() {
  if (!scene_.cell.has_column()) {
    throw std::runtime_error("this scene has no column (cell.column_length = 0): run it with `fdm_server run`");
  }
  return definition_;
}

void CoupledFdmSide::on_interface_ack(const protocol::InterfaceAck& ack, std::uint64_t accepted) {
  accepted_ = accepted;
  exchange_lag_ = (accepted & protocol::capability::kConcurrentExchange) != 0 ? 2 : 1;
  const double limit = ack.critical_time_step;
  if (cycle_offset_ > 0) {
    // A resumed run keeps its step (the DEM side reports half its critical step, so up to twice that is safe).
    if (dt_ > 2.0 * limit) {
      throw std::runtime_error(fmt::format("cannot resume: the run's time step {} s exceeds the dem side's critical "
                                           "step {} s", dt_, 2.0 * limit));
    }
    return;
  }
  if (scene_.coupling.time_step > 0.0) {
    if (scene_.coupling.time_step > limit) {
      throw std::runtime_error(fmt::format(
          "{}: coupling.time_step = {} s exceeds the dem side's critical time step {} s; lower it or set 0 (auto)",
          scene_.source, scene_.coupling.time_step, limit));
    }
    dt_ = scene_.coupling.time_step;
  } else {
    dt_ = std::min(scene_.coupling.time_step_safety * limit, scene_.coupling.max_time_step);
  }
}

bool CoupledFdmSide::interrupted() const { return stop_requested(); }

bool CoupledFdmSide::prepare_cycle(std::uint64_t session_cycle, protocol::CycleVelocities& out) {
  // Cycles count from the start of the run; a resumed session's cycle 1 is the checkpoint's cycle + 1.
  const std::uint64_t cycle = cycle_offset_ + session_cycle;
  const bool reached = settlement_ >= scene_.loading.target_settlement - 1e-15;
  if (reached && held_cycles_++ >= scene_.loading.hold_cycles) return false;
  auto& m = cell_.model;
  const bool load_now = !reached && static_cast<std::int64_t>(cycle) > scene_.loading.settle_cycles;
  double v = load_now ? scene_.loading.footing_velocity : 0.0;
  if (load_now && scene_.loading.ramp_settlement > 0.0) {
    // Smooth start: the speed rises linearly in time over the first ramp_settlement of settlement
    // (t_ramp = 2 s_ramp / v). A footing started at full speed sends a compression wave into the clay with
    // the impact stress rho v c (c the clay's P-wave speed), tens of kPa at 0.3 m/s, against a static
    // footing stress of that order in the first millimetres; the ramp keeps the start quasi-static too.
    const double t_ramp = 2.0 * scene_.loading.ramp_settlement / scene_.loading.footing_velocity;
    const double t_loading = static_cast<double>(static_cast<std::int64_t>(cycle) - scene_.loading.settle_cycles) * dt_;
    v *= std::min(1.0, t_loading / t_ramp);
  }
  // The last loading cycle lands exactly on the target settlement.
  if (v * dt_ > scene_.loading.target_settlement - settlement_) v = (scene_.loading.target_settlement - settlement_) / dt_;
  if (v != footing_velocity_ || session_cycle == 1) {
    fdm::set_footing_velocity(m, cell_.mesh.top_nodes, -v);
    footing_velocity_ = v;
  }
  loading_ = load_now;

  // Positions at the start of the cycle, sent periodically so the DEM walls cannot drift.
  const bool send_positions =
      !nodes_.empty() &&
      (session_cycle == 1 || cycle % static_cast<std::uint64_t>(scene_.coupling.position_interval) == 0);
  out.has_positions = send_positions;
  const std::size_t n = nodes_.size();
  if (send_positions) {
    out.x.resize(n);
    out.y.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& p = nodes_[i];
      out.x[i] = p.grid_node >= 0 ? m.nodes.x[p.grid_node] : p.x;
      out.y[i] = p.grid_node >= 0 ? m.nodes.y[p.grid_node] : p.y;
    }
  }

  // The reply to cycle - 1 (serial) or cycle - 2 (concurrent); none yet in the first cycle(s).
  if (cycle > exchange_lag_) {
    auto& loads = loads_[(cycle - exchange_lag_) % 2];
    if (loads.valid && loads.cycle == cycle - exchange_lag_) {
      if (exchange_lag_ == 2) split_loads(loads.reply, loads);
      fdm::add_interface_forces(m, load_nodes_, loads.fx, loads.fy);
      if (!loads.stiffness_nodes.empty()) {
        fdm::set_interface_stiffness(m, loads.stiffness_nodes, loads.stiffness_values);
      }
    }
  }
  fdm::step_coupled(m, dt_);
  ++cycles_;

  out.time_step = dt_;
  out.time = time_;
  out.vx.resize(n);
  out.vy.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& p = nodes_[i];
    if (p.grid_node >= 0) {
      out.vx[i] = m.nodes.vx[p.grid_node];
      out.vy[i] = m.nodes.vy[p.grid_node];
    } else {
      out.vx[i] = 0.0;
      out.vy[i] = p.on_plate ? -v : 0.0;
      p.y += out.vy[i] * dt_;
    }
  }
  time_ += dt_;
  settlement_ += v * dt_;
  measure_clay(cycle);
  if (nodes_.empty()) record(cycle);  // no reply will come
  return true;
}

// Splits each clay segment's load to its two nodes (force and moment kept: segment_load.hpp) on the present
// geometry, per metre out of plane, and takes the node stiffness.
void CoupledFdmSide::split_loads(const protocol::CycleForces& f, InterfaceLoads& loads) const {
  const auto& m = cell_.model;
  auto& fx = loads.fx;
  auto& fy = loads.fy;
  std::fill(fx.begin(), fx.end(), 0.0);
  std::fill(fy.begin(), fy.end(), 0.0);
  for (auto j : grid_segments_) {
    const auto a = definition_.segment_a[j], b = definition_.segment_b[j];
    const auto ga = nodes_[a].grid_node, gb = nodes_[b].grid_node;
    const auto pair = fdm::split_segment_load(m.nodes.x[ga], m.nodes.y[ga], m.nodes.x[gb], m.nodes.y[gb], f.fx[j],
                                              f.fy[j], f.moment[j]);
    fx[a] += pair.ax;
    fy[a] += pair.ay;
    fx[b] += pair.bx;
    fy[b] += pair.by;
  }
  // The coupling forces are per metre out of plane in the FDM; the DEM's loads are over its thickness t.
  const double per_metre = 1.0 / definition_.thickness;
  for (std::size_t i = 0; i < fx.size(); ++i) {
    fx[i] *= per_metre;
    fy[i] *= per_metre;
  }
  loads.stiffness_nodes.clear();
  loads.stiffness_values.clear();
  if (f.has_stiffness) {
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (nodes_[i].grid_node < 0) continue;
      loads.stiffness_nodes.push_back(nodes_[i].grid_node);
      loads.stiffness_values.push_back(scene_.coupling.stiffness_factor * f.node_stiffness[i] * per_metre);
    }
  }
}

void CoupledFdmSide::apply_loads(const protocol::CycleForces& f) {
  const std::uint64_t cycle = cycle_offset_ + f.cycle;
  auto& loads = loads_[cycle % 2];
  split_loads(f, loads);
  loads.valid = true;
  loads.cycle = cycle;
  // Concurrent: the split is made again on the geometry at the start of the cycle the loads act in
  // (prepare_cycle), so it does not matter whether the reply came before or after the next cycle's step
  // (it comes before at a checkpoint or snapshot).
  if (exchange_lag_ == 2) loads.reply = f;
  segment_fx_ = segment_fy_ = 0.0;
  for (auto j : grid_segments_) {
    segment_fx_ += f.fx[j];
    segment_fy_ += f.fy[j];
  }
  applied_fx_ = applied_fy_ = 0.0;
  for (std::size_t i = 0; i < loads.fx.size(); ++i) {
    applied_fx_ += loads.fx[i];
    applied_fy_ += loads.fy[i];
  }
  applied_fx_ *= definition_.thickness;
  applied_fy_ *= definition_.thickness;
  column_load_ = f.fy[plate_segment_];
  dem_summary_ = f.summary;
  record(cycle);
}

void CoupledFdmSide::measure_clay(std::uint64_t cycle) {
  const auto& m = cell_.model;
  const double t = scene_.cell.thickness;
  auto& part = clay_rows_[cycle % 2];
  UnitCellHistoryRow& r = part.row;
  r = UnitCellHistoryRow{};
  r.cycle = static_cast<double>(cycle);
  r.time = time_;
  r.settlement = settlement_;
  r.load_clay = fdm::footing_reaction(m, cell_.mesh.top_nodes) * t;
  part.sample = cycle % static_cast<std::uint64_t>(scene_.coupling.history_interval) == 0 || cycle <= 1 ||
                (settlement_ >= scene_.loading.target_settlement - 1e-15 && held_cycles_ >= scene_.loading.hold_cycles);
  // The unbalanced force ratio costs a pass over the grid: only on the rows written.
  if (part.sample) {
    r.unbalanced_force_ratio = fdm::unbalanced_force_ratio(m);
    r.mean_unbalanced_force_ratio = fdm::unbalanced_force_ratio(m, fdm::RatioKind::mean);
    if (loading_) {
      max_ratio_loading_ = std::max(max_ratio_loading_, r.unbalanced_force_ratio);
      max_mean_ratio_loading_ = std::max(max_mean_ratio_loading_, r.mean_unbalanced_force_ratio);
    }
  }
}

void CoupledFdmSide::record(std::uint64_t cycle) {
  const double t = scene_.cell.thickness;
  const double B = scene_.cell.plane_strain.cell_half_width;
  const double b = scene_.cell.plane_strain.column_half_width;
  const auto& part = clay_rows_[cycle % 2];
  const bool sample = part.sample;
  UnitCellHistoryRow r = part.row;
  r.load_column = column_load_;
  r.stress_clay = r.load_clay / ((B - b) * t);
  r.stress_column = b > 0.0 ? r.load_column / (b * t) : std::numeric_limits<double>::quiet_NaN();
  r.stress_total = (r.load_clay + r.load_column) / (B * t);
  if (!sample) {
    r.unbalanced_force_ratio = last_row_.unbalanced_force_ratio;
    r.mean_unbalanced_force_ratio = last_row_.mean_unbalanced_force_ratio;
  }
  r.dem_unbalanced_force_ratio = dem_summary_.unbalanced_force_ratio;
  r.max_overlap_ratio = dem_summary_.max_overlap_ratio;
  r.dem_kinetic_energy = dem_summary_.kinetic_energy;
  r.interface_force_x = applied_fx_;
  r.interface_force_y = applied_fy_;
  r.segment_force_x = segment_fx_;
  r.segment_force_y = segment_fy_;
  last_row_ = r;
  if (sample && results_) results_->append(r);
  maybe_progress(cycle, false);
}

void CoupledFdmSide::maybe_progress(std::uint64_t cycle, bool force) {
  if (!options_.progress_lines) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && now - last_progress_ < std::chrono::milliseconds(250)) return;
  last_progress_ = now;
  std::printf(
      "{\"event\": \"progress\", \"cycle\": %llu, \"settlement\": %.9g, \"target\": %.9g, \"stress_total\": %.9g, "
      "\"loading\": %s}\n",
      static_cast<unsigned long long>(cycle), last_row_.settlement, scene_.loading.target_settlement,
      last_row_.stress_total,
      loading_ ? "true" : "false");
  std::fflush(stdout);
}

std::optional<std::string> CoupledFdmSide::snapshot_due(std::uint64_t session_cycle) {
  const std::uint64_t cycle = cycle_offset_ + session_cycle;
  const auto& s = scene_.coupling.snapshot_settlements;
  if (next_snapshot_ >= s.size() || settlement_ + 1e-15 < s[next_snapshot_]) return std::nullopt;
  while (next_snapshot_ < s.size() && settlement_ + 1e-15 >= s[next_snapshot_]) ++next_snapshot_;
  if (results_) {
    results_->interface_profile(snapshots_written_++, settlement_, cycle, side_x(), side_y());
    grid_output_->snapshot(cell_.model);
  }
  return fmt::format("settlement-{:.3f}mm", settlement_ * 1000.0);
}

std::vector<double> CoupledFdmSide::side_x() const {
  std::vector<double> x;
  for (auto i : side_nodes_) x.push_back(cell_.model.nodes.x[nodes_[i].grid_node]);
  return x;
}
std::vector<double> CoupledFdmSide::side_y() const {
  std::vector<double> y;
  for (auto i : side_nodes_) y.push_back(cell_.model.nodes.y[nodes_[i].grid_node]);
  return y;
}

double CoupledFdmSide::session_wall_time() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

UnitCellSummary CoupledFdmSide::summarize(const std::string& completion) const {
  UnitCellSummary s;
  s.final_settlement = settlement_;
  s.stress_total = last_row_.stress_total;
  s.stress_column = last_row_.stress_column;
  s.stress_clay = last_row_.stress_clay;
  s.stress_concentration_ratio = scene_.cell.has_column() && s.stress_clay != 0.0
                                     ? s.stress_column / s.stress_clay
                                     : std::numeric_limits<double>::quiet_NaN();
  // Bulging: outward displacement of the column side (x - b) against depth below the current top, averaged over
  // coupling.bulging_window (bulging_profile.hpp says why node values alone are not the measure).
  const BulgingSummary bulge = summarize_bulging(window_averaged_bulging(
      side_x(), side_y(), scene_.cell.plane_strain.column_half_width, scene_.coupling.bulging_window));
  s.max_bulging = bulge.max_bulging;
  s.depth_of_max_bulging = bulge.depth_of_max_bulging;
  s.bulging_depth = bulge.bulging_depth;
  // A resumed run's summary counts the whole run: its cycles from the start, and the wall time and bytes of the
  // launches before this one up to the checkpoint it continues (recorded in checkpoint.toml) plus this one's.
  s.cycles = cycle_offset_ + cycles_;
  s.wall_time = earlier_.wall_time + session_wall_time();
  s.max_unbalanced_force_ratio_loading = max_ratio_loading_;
  s.max_mean_unbalanced_force_ratio_loading = max_mean_ratio_loading_;
  s.completion = completion;
  s.coupling_mode = exchange_lag_ == 2 ? "concurrent" : "serial";
  s.bytes_sent = earlier_.bytes_sent + traffic_.bytes_sent;
  s.bytes_received = earlier_.bytes_received + traffic_.bytes_received;
  if (cycles_ > 0) {
    s.bytes_sent_per_cycle = static_cast<double>(cycle_traffic_.bytes_sent) / static_cast<double>(cycles_);
    s.bytes_received_per_cycle = static_cast<double>(cycle_traffic_.bytes_received) / static_cast<double>(cycles_);
  }
  s.receive_wait_time = cycle_traffic_.receive_seconds;
  return s;
}

void CoupledFdmSide::finish(protocol::ShutdownReason reason) {
  if (finished_) return;
  finished_ = true;
  const std::string completion = reason == protocol::ShutdownReason::kComplete      ? "complete"
                                 : reason == protocol::ShutdownReason::kInterrupted ? "interrupted"
                                                                                     : "failed";
  written_summary_ = summarize(completion);
  if (results_) {
    if (!side_nodes_.empty()) {
      results_->interface_profile(snapshots_written_++, settlement_, cycles_, side_x(), side_y());
    }
    grid_output_->snapshot(cell_.model);
    grid_file_->flush();
    results_->write_summary(*written_summary_);
  }
  maybe_progress(cycles_, true);
  if (options_.progress_lines) {
    std::printf("{\"event\": \"done\", \"cycle\": %llu, \"settlement\": %.9g, \"completion\": \"%s\"}\n",
                static_cast<unsigned long long>(cycles_), settlement_, completion.c_str());
    std::fflush(stdout);
  }
}

void CoupledFdmSide::run_alone(double time_step) {
  dt_ = time_step;
  protocol::CycleVelocities scratch;
  std::uint64_t cycle = 0;
  while (!stop_requested() && prepare_cycle(cycle + 1, scratch)) {
    ++cycle;
    (void)snapshot_due(cycle);
    if (!nodes_.empty()) {
      protocol::CycleForces none;
      none.cycle = cycle;
      none.fx.assign(definition_.segment_count(), 0.0);
      none.fy.assign(definition_.segment_count(), 0.0);
      none.moment.assign(definition_.segment_count(), 0.0);
      apply_loads(none);
    }
  }
  finish(stop_requested() ? protocol::ShutdownReason::kInterrupted : protocol::ShutdownReason::kComplete);
}

}  // namespace demfdm::fdm_coupled

// ------------------------------------------------------------------------------------------ checkpoints

namespace demfdm::fdm_coupled {
namespace {

constexpr char kStateMagic[16] = {'D', 'E', 'M', 'F', 'D', 'M', '-', 'F', 'D', 'M', 'S', 'I', 'D', 'E', '-', '1'};

template <typename T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
void put_vector(std::ostream& o, const std::vector<T>& v) {
  put<std::uint64_t>(o, v.size());
  o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <typename T>
T get(std::istream& i) {
  T v{};
  i.read(reinterpret_cast<char*>(&v), sizeof(T));
  if (!i) throw std::runtime_error("coupled FDM checkpoint is truncated");
  return v;
}
template <typename T>
void get_vector(std::istream& i, std::vector<T>& v, std::uint64_t limit) {
  const auto n = get<std::uint64_t>(i);
  if (n > limit) throw std::runtime_error("coupled FDM checkpoint holds an array longer than its grid allows");
  v.resize(n);
  i.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!i) throw std::runtime_error("coupled FDM checkpoint is truncated");
}

std::string checkpoint_index_path(const std::string& dir) {
  return (std::filesystem::path(dir) / "checkpoint.toml").string();
}

}  // namespace

std::optional<std::string> CoupledFdmSide::checkpoint_due(std::uint64_t session_cycle) {
  const auto interval = static_cast<std::uint64_t>(scene_.coupling.checkpoint_interval);
  const std::uint64_t cycle = cycle_offset_ + session_cycle;
  if (interval == 0 || cycle % interval != 0) return std::nullopt;
  return fmt::format("cycle-{:010d}", cycle);
}

void CoupledFdmSide::on_checkpoint_ack(const protocol::CheckpointAck& ack) {
  if (!ack.ok) {
    std::fprintf(stderr, "warning: the dem side could not write its checkpoint: %s\n", ack.text.c_str());
    return;
  }
  const std::uint64_t cycle = cycle_offset_ + ack.cycle;
  const auto dir = std::filesystem::path(options_.out_dir);
  const std::string name = fmt::format("fdm_checkpoint_cycle-{:010d}.bin", cycle);
  const protocol::ChannelTraffic traffic = channel_ ? channel_->traffic() : traffic_;
  {
    std::ofstream out(dir / (name + ".tmp"), std::ios::binary);
    fdm::write_checkpoint(cell_.model, out);
    save_state(out);
    if (!out) throw std::runtime_error("cannot write " + (dir / name).string());
  }
  std::filesystem::rename(dir / (name + ".tmp"), dir / name);
  results_->flush();
  // The index names the complete pair; replacing it is the commit point.
  {
    std::ofstream index(checkpoint_index_path(options_.out_dir) + ".tmp");
    index << "# The last complete checkpoint pair of this run (scripts/demfdm resume DIR continues from it).\n"
          << "cycle = " << cycle << "\n"
          << "fdm = \"" << name << "\"\n"
          << "dem = \"" << std::filesystem::path(ack.text).filename().string() << "\"\n"
          << "# The scenario it continues (FNV-1a 64 of the scenario text): a resume with another one is refused.\n"
          << "scenario_hash = \"" << hash_hex(scene_.text_hash) << "\"\n"
          << "# The run so far, over all its launches (the summary of a resumed run adds its own).\n"
          << fmt::format("wall_time_s = {}\nbytes_sent = {}\nbytes_received = {}\n",
                         earlier_.wall_time + session_wall_time(), earlier_.bytes_sent + traffic.bytes_sent,
                         earlier_.bytes_received + traffic.bytes_received);
    if (!index) throw std::runtime_error("cannot write " + checkpoint_index_path(options_.out_dir) + ".tmp");
  }
  std::filesystem::rename(checkpoint_index_path(options_.out_dir) + ".tmp", checkpoint_index_path(options_.out_dir));
  // Keep the last two pairs (the previous one in case the newest turns out unreadable).
  written_checkpoints_.push_back({name, std::filesystem::path(ack.text).filename().string()});
  while (written_checkpoints_.size() > 2) {
    std::error_code ec;
    std::filesystem::remove(dir / written_checkpoints_.front().first, ec);
    std::filesystem::remove(dir / written_checkpoints_.front().second, ec);
    written_checkpoints_.erase(written_checkpoints_.begin());
  }
}

void CoupledFdmSide::save_state(std::ostream& o) const {
  o.write(kStateMagic, sizeof(kStateMagic));
  put(o, cycle_offset_ + cycles_);
  put(o, dt_);
  put(o, time_);
  put(o, footing_velocity_);
  put(o, settlement_);
  put<std::uint8_t>(o, loading_ ? 1 : 0);
  put(o, held_cycles_);
  // The reply to the checkpoint's cycle; in concurrent mode also the one before (appended at the end).
  const std::uint64_t cycle = cycle_offset_ + cycles_;
  save_loads(o, loads_[cycle % 2]);
  put(o, dem_summary_);
  put(o, column_load_);
  put(o, segment_fx_);
  put(o, segment_fy_);
  put(o, applied_fx_);
  put(o, applied_fy_);
  put<std::uint64_t>(o, next_snapshot_);
  put(o, snapshots_written_);
  put(o, max_ratio_loading_);
  put(o, max_mean_ratio_loading_);
  put(o, last_row_);
  put<std::uint64_t>(o, nodes_.size());
  for (const auto& p : nodes_) {
    put(o, p.x);
    put(o, p.y);
  }
  if (exchange_lag_ == 2) {
    // The replies themselves: they are split again when they act (apply_loads).
    for (const auto* l : {&loads_[(cycle + 1) % 2], &loads_[cycle % 2]}) {
      put<std::uint8_t>(o, l->valid ? 1 : 0);
      put_vector(o, l->reply.fx);
      put_vector(o, l->reply.fy);
      put_vector(o, l->reply.moment);
      put<std::uint8_t>(o, l->reply.has_stiffness ? 1 : 0);
      put_vector(o, l->reply.node_stiffness);
    }
  }
}

void CoupledFdmSide::save_loads(std::ostream& o, const InterfaceLoads& l) const {
  put<std::uint8_t>(o, l.valid ? 1 : 0);
  put_vector(o, l.fx);
  put_vector(o, l.fy);
  put_vector(o, l.stiffness_nodes);
  put_vector(o, l.stiffness_values);
}

void CoupledFdmSide::load_loads(std::istream& i, InterfaceLoads& l, std::uint64_t cycle) {
  const std::uint64_t limit = static_cast<std::uint64_t>(cell_.model.grid.node_count()) + 16;
  l.valid = get<std::uint8_t>(i) != 0;
  l.cycle = cycle;
  get_vector(i, l.fx, limit);
  get_vector(i, l.fy, limit);
  get_vector(i, l.stiffness_nodes, limit);
  get_vector(i, l.stiffness_values, limit);
  if (l.fx.size() != load_nodes_.size() || l.fy.size() != load_nodes_.size()) {
    throw std::runtime_error("coupled FDM checkpoint belongs to another interface (node counts differ)");
  }
}

void CoupledFdmSide::load_state(std::istream& i) {
  char magic[sizeof(kStateMagic)];
  i.read(magic, sizeof(magic));
  if (!i || !std::equal(magic, magic + sizeof(magic), kStateMagic)) {
    throw std::runtime_error("not a coupled FDM checkpoint (bad magic)");
  }
  cycle_offset_ = get<std::uint64_t>(i);
  cycles_ = 0;
  dt_ = get<double>(i);
  time_ = get<double>(i);
  footing_velocity_ = get<double>(i);
  settlement_ = get<double>(i);
  loading_ = get<std::uint8_t>(i) != 0;
  held_cycles_ = get<std::int64_t>(i);
  load_loads(i, loads_[cycle_offset_ % 2], cycle_offset_);
  dem_summary_ = get<protocol::DemSummary>(i);
  column_load_ = get<double>(i);
  segment_fx_ = get<double>(i);
  segment_fy_ = get<double>(i);
  applied_fx_ = get<double>(i);
  applied_fy_ = get<double>(i);
  next_snapshot_ = static_cast<std::size_t>(get<std::uint64_t>(i));
  snapshots_written_ = get<std::uint64_t>(i);
  max_ratio_loading_ = get<double>(i);
  max_mean_ratio_loading_ = get<double>(i);
  last_row_ = get<UnitCellHistoryRow>(i);
  const auto n = get<std::uint64_t>(i);
  if (n != nodes_.size()) {
    throw std::runtime_error("coupled FDM checkpoint belongs to another interface (node counts differ)");
  }
  for (auto& p : nodes_) {
    p.x = get<double>(i);
    p.y = get<double>(i);
  }
  // Written by a concurrent run: the replies to the checkpoint's cycle and the one before (both still to act).
  if (scene_.coupling.mode == CouplingMode::concurrent) {
    if (cycle_offset_ == 0) throw std::runtime_error("coupled FDM checkpoint of cycle 0 cannot be resumed");
    const std::uint64_t limit = static_cast<std::uint64_t>(definition_.node_count()) + 16;
    for (const std::uint64_t c : {cycle_offset_ - 1, cycle_offset_}) {
      auto& l = loads_[c % 2];
      l.valid = get<std::uint8_t>(i) != 0;
      l.cycle = c;
      get_vector(i, l.reply.fx, limit);
      get_vector(i, l.reply.fy, limit);
      get_vector(i, l.reply.moment, limit);
      l.reply.has_stiffness = get<std::uint8_t>(i) != 0;
      get_vector(i, l.reply.node_stiffness, limit);
      if (l.reply.fx.size() != definition_.segment_count() || l.reply.fy.size() != l.reply.fx.size() ||
          l.reply.moment.size() != l.reply.fx.size() ||
          (l.reply.has_stiffness && l.reply.node_stiffness.size() != definition_.node_count())) {
        throw std::runtime_error("coupled FDM checkpoint belongs to another interface (segment counts differ)");
      }
    }
  }
  if (i.peek() != std::char_traits<char>::eof()) {
    throw std::runtime_error(fmt::format("coupled FDM checkpoint has data past its end: was it written in another "
                                         "coupling.mode than this run's (\"{}\")?",
                                         scene_.coupling.mode == CouplingMode::concurrent ? "concurrent" : "serial"));
  }
}

void CoupledFdmSide::resume_from_checkpoint() {
  if (options_.out_dir.empty()) throw protocol::UsageError("--resume needs --out DIR (the run's directory)");
  const auto index_path = checkpoint_index_path(options_.out_dir);
  toml::table index;
  try {
    index = toml::parse_file(index_path);
  } catch (const std::exception& e) {
    throw protocol::UsageError(fmt::format("cannot resume: no readable checkpoint index '{}' ({})", index_path, e.what()));
  }
  const auto fdm_name = index["fdm"].value<std::string>();
  if (!fdm_name) throw protocol::UsageError(fmt::format("cannot resume: '{}' names no fdm checkpoint", index_path));
  if (const auto recorded = index["scenario_hash"].value<std::string>();
      recorded && *recorded != hash_hex(scene_.text_hash)) {
    throw protocol::UsageError(fmt::format("cannot resume: {} is not the scenario the checkpoint was written with "
                                           "(scenario hash {}, checkpoint's {})",
                                           scene_.source, hash_hex(scene_.text_hash), *recorded));
  }
  earlier_.wall_time = index["wall_time_s"].value_or(0.0);
  earlier_.bytes_sent = static_cast<std::uint64_t>(index["bytes_sent"].value_or(std::int64_t{0}));
  earlier_.bytes_received = static_cast<std::uint64_t>(index["bytes_received"].value_or(std::int64_t{0}));
  std::ifstream in(std::filesystem::path(options_.out_dir) / *fdm_name, std::ios::binary);
  if (!in) throw protocol::UsageError(fmt::format("cannot resume: cannot open '{}'", *fdm_name));
  try {
    cell_.model = fdm::read_checkpoint(in);
    load_state(in);
  } catch (const std::exception& e) {
    throw protocol::UsageError(fmt::format("cannot resume: '{}' is unreadable: {}", *fdm_name, e.what()));
  }
}

}  // namespace demfdm::fdm_coupled
