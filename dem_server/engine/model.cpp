#include "demfdm/dem/model.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "demfdm/dem/ball_contact_kernel.hpp"
#include "demfdm/dem/contact_law.hpp"
#include "demfdm/dem/critical_timestep.hpp"
#include "demfdm/dem/instability_error.hpp"
#include "demfdm/dem/motion_integrator.hpp"
#include "demfdm/dem/wall_contact_kernel.hpp"

namespace demfdm::dem {

namespace {
void check_density_scaling(double f) {
  if (!(f >= 1.0) || !std::isfinite(f)) {
    throw std::invalid_argument(fmt::format("density scaling {}: must be finite and >= 1", f));
  }
}

// The motion-frequency detector (motion_frequency.hpp). It samples the velocities of the last cycles before each
// periodic check: 10 increments give the lag-one correlation of a velocity that flips every cycle without
// touching the other 90 % of cycles (cost: docs/stability.md).
constexpr std::uint64_t kMotionFrequencyWindow = 10;
// (omega dt)^2 = 2: the velocity's lag-one correlation is negative, a period of fewer than four steps, while the
// central-difference stability limit is (omega dt)^2 = 4. Stable runs stay below about s^2 at s times the
// critical-step estimate (below 1 up to the estimate); a step beyond critical shows 2 ... 4 (docs/stability.md).
constexpr double kMotionFrequencyLimit = 2.0;
// Balls with less than a tenth of the mean kinetic energy over the window are not judged.
constexpr double kMotionFrequencyEnergyShare = 0.1;

}  // namespace

Model::Model(ModelSettings settings, std::vector<BallMaterial> ball_materials,
             std::vector<WallMaterial> wall_materials)
    : settings_(settings), ball_materials_(std::move(ball_materials)), wall_materials_(std::move(wall_materials)) {
  if (ball_materials_.empty()) ball_materials_.emplace_back();
  if (wall_materials_.empty()) wall_materials_.emplace_back();
  if (ball_materials_.size() > 255 || wall_materials_.size() > 255) {
    throw std::invalid_argument("at most 255 ball materials and 255 wall materials");
  }
  check_density_scaling(settings_.density_scaling);
  refresh_materials();
  finalise_topology(walls_);
}

void Model::refresh_materials() {
  pair_table_ = make_pair_table(ball_materials_);
  wall_parameters_.clear();
  for (const WallMaterial& w : wall_materials_) wall_parameters_.push_back(wall_pair_parameters(w));
  needs_rebuild_ = true;
}

std::uint32_t Model::add_ball(double x, double y, double radius, std::uint8_t material) {
  if (!(radius > 0.0) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(radius)) {
    throw std::invalid_argument(fmt::format("ball at ({}, {}) with radius {}: position must be finite and radius > 0",
                                            x, y, radius));
  }
  if (material >= ball_materials_.size()) {
    throw std::invalid_argument(fmt::format("ball material {} does not exist ({} defined)", material,
                                            ball_materials_.size()));
  }
  if (next_id_ == 0xffffffffu) throw std::length_error("ball id space exhausted");
  // Keep the history of existing pairs across the change of ball count.
  if (!history_pending_ && !list_.first.empty() && list_.first.size() == history_.shear_force.size()) {
    pending_history_ = collect_history(balls_, list_, history_);
    history_pending_ = true;
  }
  const std::uint32_t id = next_id_++;
  append_ball(balls_, id, x, y, radius, ball_materials_[material].density, settings_.thickness,
              settings_.density_scaling, material);
  needs_rebuild_ = true;
  reset_stability_references();
  return id;
}

void Model::scale_radii(double factor) {
  if (!(factor > 0.0) || !std::isfinite(factor)) throw std::invalid_argument("scale_radii: factor must be > 0");
  for (std::size_t i = 0; i < balls_.size(); ++i) {
    set_ball_radius(balls_, i, balls_.radius[i] * factor, ball_materials_[balls_.material[i]].density,
                    settings_.thickness, settings_.density_scaling);
  }
  needs_rebuild_ = true;
  reset_stability_references();
}

void Model::set_density_scaling(double f) {
  check_density_scaling(f);
  settings_.density_scaling = f;
  for (std::size_t i = 0; i < balls_.size(); ++i) {
    set_ball_radius(balls_, i, balls_.radius[i], ball_materials_[balls_.material[i]].density, settings_.thickness, f);
  }
  needs_rebuild_ = true;  // the critical step is estimated at the rebuild
  reset_stability_references();
}

void Model::remove_balls(const std::vector<char>& keep) {
  if (keep.size() != balls_.size()) throw std::invalid_argument("remove_balls: mask size differs from ball count");
  std::vector<std::uint32_t> order;
  std::vector<std::uint32_t> new_index(balls_.size(), 0xffffffffu);
  for (std::size_t i = 0; i < balls_.size(); ++i) {
    if (keep[i]) {
      new_index[i] = static_cast<std::uint32_t>(order.size());
      order.push_back(static_cast<std::uint32_t>(i));
    }
  }
  if (order.size() == balls_.size()) return;
  if (!history_pending_ && list_.first.size() == history_.shear_force.size()) {
    pending_history_ = collect_history(balls_, list_, history_);
    history_pending_ = true;
  }
  permute_balls(balls_, order);
  std::vector<char> contact_kept(wall_contacts_.size(), 0);
  for (std::size_t c = 0; c < wall_contacts_.size(); ++c) {
    const std::uint32_t b = new_index[wall_contacts_.ball[c]];
    contact_kept[c] = b != 0xffffffffu;
    wall_contacts_.ball[c] = b;
  }
  wall_contacts_.keep_entries(contact_kept);
  needs_rebuild_ = true;
  reset_stability_references();
}

std::size_t Model::add_wall(const std::string& name, const std::vector<double>& node_x,
                            const std::vector<double>& node_y,
                            const std::vector<std::pair<std::uint32_t, std::uint32_t>>& segments,
                            std::uint8_t material) {
  if (material >= wall_materials_.size()) {
    throw std::invalid_argument(fmt::format("wall '{}': wall material {} does not exist ({} defined)", name,
                                            material, wall_materials_.size()));
  }
  for (std::size_t k = 0; k < node_x.size(); ++k) {
    if (!std::isfinite(node_x[k]) || (k < node_y.size() && !std::isfinite(node_y[k]))) {
      throw std::invalid_argument(fmt::format("wall '{}': node {} is not finite", name, k));
    }
  }
  const std::size_t g = add_wall_group(walls_, name, node_x, node_y, segments, material);
  needs_rebuild_ = true;
  reset_stability_references();
  return g;
}

void Model::remove_wall(std::size_t group) {
  // Wall contacts refer to node and segment indices, which shift; contacts with the removed group end.
  std::vector<std::uint32_t> node_map(walls_.nodes.size()), segment_map(walls_.segment_count());
  {
    std::uint32_t next_node = 0, next_segment = 0;
    std::vector<char> node_gone(walls_.nodes.size(), 0);
    for (std::uint32_t v : walls_.groups.at(group).nodes) node_gone[v] = 1;
    for (std::size_t v = 0; v < node_map.size(); ++v) node_map[v] = node_gone[v] ? 0xffffffffu : next_node++;
    for (std::size_t s = 0; s < segment_map.size(); ++s) {
      segment_map[s] = walls_.group[s] == group ? 0xffffffffu : next_segment++;
    }
  }
  std::vector<char> contact_kept(wall_contacts_.size(), 0);
  for (std::size_t c = 0; c < wall_contacts_.size(); ++c) {
    const std::uint32_t f = wall_contacts_.feature[c];
    const std::uint32_t mapped = (f & 1u) ? node_map[f >> 1] : segment_map[f >> 1];
    contact_kept[c] = mapped != 0xffffffffu;
    wall_contacts_.feature[c] = (mapped << 1) | (f & 1u);
  }
  wall_contacts_.keep_entries(contact_kept);
  remove_wall_group(walls_, group);
  needs_rebuild_ = true;
  reset_stability_references();
}

std::size_t Model::index_of(std::uint32_t id) const {
  if (needs_rebuild_ || index_of_id_.size() != next_id_) {
    for (std::size_t i = 0; i < balls_.id.size(); ++i) {
      if (balls_.id[i] == id) return i;
    }
    return npos;
  }
  return id < index_of_id_.size() ? index_of_id_[id] : npos;
}

void Model::rebuild() {
  if (list_.skin <= 0.0) {
    if (settings_.skin > 0.0) {
      list_.skin = settings_.skin;
    } else if (!balls_.radius.empty()) {
      double sum = 0.0;
      for (double r : balls_.radius) sum += r;
      list_.skin = 0.2 * sum / static_cast<double>(balls_.size());
    } else {
      list_.skin = 1e-3;
    }
  }
  HistoryByIds saved;
  if (history_pending_) {
    saved = std::move(pending_history_);
    history_pending_ = false;
  } else if (list_.first.size() == history_.shear_force.size()) {
    saved = collect_history(balls_, list_, history_);
  }
  if (settings_.spatial_sort && balls_.size() > 1) {
    double rmax = 0.0;
    for (double r : balls_.radius) rmax = std::max(rmax, r);
    const std::vector<std::uint32_t> order = cell_order(balls_, 2.0 * rmax + list_.skin, 4 * balls_.size() + 16);
    std::vector<std::uint32_t> new_index(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) new_index[order[k]] = static_cast<std::uint32_t>(k);
    permute_balls(balls_, order);
    permute_motion_frequency(motion_frequency_, order);
    // Wall contacts keep their order by ball.
    for (auto& b : wall_contacts_.ball) b = new_index[b];
    std::vector<std::size_t> idx(wall_contacts_.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(),
                     [&](std::size_t a, std::size_t b) { return wall_contacts_.ball[a] < wall_contacts_.ball[b]; });
    WallContactList sorted;
    for (std::size_t c : idx) {
      sorted.ball.push_back(wall_contacts_.ball[c]);
      sorted.feature.push_back(wall_contacts_.feature[c]);
      sorted.shear_force.push_back(wall_contacts_.shear_force[c]);
      sorted.rolling_moment.push_back(wall_contacts_.rolling_moment[c]);
      sorted.normal_force.push_back(wall_contacts_.normal_force[c]);
      sorted.overlap.push_back(wall_contacts_.overlap[c]);
      sorted.point_x.push_back(wall_contacts_.point_x[c]);
      sorted.point_y.push_back(wall_contacts_.point_y[c]);
      sorted.normal_x.push_back(wall_contacts_.normal_x[c]);
      sorted.normal_y.push_back(wall_contacts_.normal_y[c]);
    }
    wall_contacts_ = std::move(sorted);
  }
  build_neighbour_list(balls_, walls_, list_);
  restore_history(balls_, list_, saved, history_);
  index_of_id_.assign(next_id_, static_cast<std::uint32_t>(0xffffffffu));
  for (std::size_t i = 0; i < balls_.size(); ++i) index_of_id_[balls_.id[i]] = static_cast<std::uint32_t>(i);
  critical_timestep_ = dem::critical_timestep(balls_, list_, pair_table_, walls_, wall_parameters_,
                                              settings_.features.rotation);
  needs_rebuild_ = false;
}

double Model::critical_timestep() {
  if (needs_rebuild_) rebuild();
  return critical_timestep_;
}

void Model::update_wall_velocities(double dt) {
  WallNodes& nd = walls_.nodes;
  for (WallGroup& g : walls_.groups) {
    if (g.motion == WallMotion::kPrescribed) {
      for (std::uint32_t v : g.nodes) {
        nd.vx[v] = g.velocity_x - g.angular_velocity * (nd.y[v] - g.centre_y);
        nd.vy[v] = g.velocity_y + g.angular_velocity * (nd.x[v] - g.centre_x);
      }
    } else if (g.motion == WallMotion::kServo) {
      // PFC2D servo: G = alpha A / (kn N_c dt); kn N_c is the summed contact stiffness on the wall.
      double stiffness = 0.0, length = 0.0;
      for (std::uint32_t s : g.segments) {
        stiffness += walls_.stiffness_sum[s];
        length += std::hypot(nd.x[walls_.node_b[s]] - nd.x[walls_.node_a[s]],
                             nd.y[walls_.node_b[s]] - nd.y[walls_.node_a[s]]);
      }
      if (g.stress_length > 0.0) length = g.stress_length;
      const double area = length * settings_.thickness;
      double speed;
      if (stiffness > 0.0) {
        const double gain = g.servo_relaxation * area / (stiffness * dt);
        speed = gain * (g.servo_target_stress - g.measured_stress);
      } else {
        speed = g.servo_target_stress > 0.0 ? g.servo_max_speed : 0.0;  // no contact yet: approach
      }
      speed = std::clamp(speed, -g.servo_max_speed, g.servo_max_speed);
      for (std::uint32_t v : g.nodes) {
        nd.vx[v] = speed * g.servo_direction_x;
        nd.vy[v] = speed * g.servo_direction_y;
      }
    }
  }
}

void Model::measure_wall_groups() {
  const WallNodes& nd = walls_.nodes;
  for (WallGroup& g : walls_.groups) {
    double fx = 0.0, fy = 0.0, length = 0.0;
    for (std::uint32_t s : g.segments) {
      fx += walls_.force_x[s];
      fy += walls_.force_y[s];
      length += std::hypot(nd.x[walls_.node_b[s]] - nd.x[walls_.node_a[s]],
                           nd.y[walls_.node_b[s]] - nd.y[walls_.node_a[s]]);
    }
    g.force_x = fx;
    g.force_y = fy;
    // The balls push the wall outwards, against the direction into the sample.
    g.normal_force = -(fx * g.servo_direction_x + fy * g.servo_direction_y);
    if (g.stress_length > 0.0) length = g.stress_length;
    g.measured_stress = length > 0.0 ? g.normal_force / (length * settings_.thickness) : 0.0;
  }
}

double Model::cycle() { return cycle(0.0); }

double Model::choose_timestep(double requested_dt) const {
  double dt = requested_dt > 0.0 ? requested_dt : settings_.timestep;
  if (dt > 0.0) {
    if (dt > critical_timestep_ && !settings_.force_timestep) throw TimestepRefusedError(dt, critical_timestep_);
  } else {
    dt = settings_.safety_factor * critical_timestep_;
    if (!std::isfinite(dt) || dt <= 0.0) throw std::runtime_error("no critical time step: the model has no balls");
  }
  return dt;
}

Model::ForcePhase Model::contact_forces(double dt) {
  const ContactFeatures& features = settings_.features;
  ForcePhase f;
  ball_contact_forces(balls_, list_, history_, pair_table_, dt, features, f.balls);
  wall_contact_forces(balls_, walls_, list_, wall_parameters_, wall_contacts_, wall_contacts_scratch_, wall_scratch_,
                      dt, features, f.walls);
  std::swap(wall_contacts_, wall_contacts_scratch_);
  measure_wall_groups();
  return f;
}

MotionResult Model::motion(double dt) {
  MotionResult motion;
  integrate_motion(balls_, settings_.gravity_x, settings_.gravity_y, settings_.density_scaling,
                   settings_.local_damping, dt, settings_.features.rotation, settings_.features.energy, list_, motion);
  WallNodes& nd = walls_.nodes;
  bool walls_moving = false;
  for (std::size_t v = 0; v < nd.size(); ++v) {
    if (nd.vx[v] != 0.0 || nd.vy[v] != 0.0) walls_moving = true;
    nd.x[v] += nd.vx[v] * dt;
    nd.y[v] += nd.vy[v] * dt;
  }
  for (WallGroup& g : walls_.groups) {
    if (g.motion == WallMotion::kPrescribed) {
      g.centre_x += g.velocity_x * dt;
      g.centre_y += g.velocity_y * dt;
    }
  }
  walls_moved_since_check_ = walls_moved_since_check_ || walls_moving;
  const double skin = list_.skin;
  const double ball_move = std::sqrt(motion.max_displacement_squared);
  const double node_move = std::sqrt(max_node_displacement_squared(walls_.nodes, list_));
  if (2.0 * ball_move > skin || ball_move + node_move > skin) needs_rebuild_ = true;
  ++cycle_;
  time_ += dt;
  sample_motion_frequency_if_due(dt);
  if (settings_.features.energy) {
    budget_.local_damping += motion.local_damping_dissipation;
    budget_.body_work += motion.body_work;
  }
  return motion;
}

void Model::account_forces(const ForcePhase& f) {
  if (settings_.features.energy) {
    budget_.friction += f.balls.friction_dissipation + f.walls.friction_dissipation;
    budget_.viscous += f.balls.viscous_dissipation + f.walls.viscous_dissipation;
    budget_.wall_work += f.walls.wall_work;
  }
  report_.ball_contacts = f.balls.contact_count;
  report_.wall_contacts = f.walls.contact_count;
  report_.max_overlap_ratio = std::max(f.balls.worst_overlap_ratio, f.walls.worst_overlap_ratio);
}

void Model::check_motion(const MotionResult& motion) const {
  if (motion.finite) return;
  for (std::size_t i = 0; i < balls_.size(); ++i) {
    const double values[] = {balls_.x[i], balls_.y[i], balls_.vx[i], balls_.vy[i], balls_.omega[i]};
    const char* names[] = {"x", "y", "vx", "vy", "omega"};
    for (int q = 0; q < 5; ++q) {
      if (!std::isfinite(values[q])) throw InstabilityError(cycle_, "ball", balls_.id[i], names[q], values[q]);
    }
  }
}

void Model::check_overlaps(const ForcePhase& f) const {
  const double ball_worst = f.balls.worst_overlap_ratio, wall_worst = f.walls.worst_overlap_ratio;
  if (ball_worst <= settings_.max_overlap_ratio && wall_worst <= settings_.max_overlap_ratio) return;
  if (ball_worst >= wall_worst) {
    throw InstabilityError(cycle_, "ball", balls_.id[f.balls.worst_first], "overlap ratio", ball_worst,
                           settings_.max_overlap_ratio, fmt::format("contact with ball {}", balls_.id[f.balls.worst_second]));
  }
  const std::uint32_t feature = f.walls.worst_second;
  const std::string what = (feature & 1u) ? fmt::format("wall node {}", feature >> 1)
                                          : fmt::format("wall segment {}", feature >> 1);
  throw InstabilityError(cycle_, "ball", balls_.id[f.walls.worst_first], "overlap ratio", wall_worst,
                         settings_.max_overlap_ratio, "contact with " + what);
}

void Model::check_stability_if_due() {
  if (settings_.stability_check_interval > 0 && cycle_ % settings_.stability_check_interval == 0) {
    check_motion_frequency();
    check_energy_growth();
  }
}

void Model::sample_motion_frequency_if_due(double dt) {
  // Only a step beyond the critical estimate is watched: within it the scheme is stable by the estimate, and a
  // stiff rattler's legitimately fast motion (measured: (omega dt)^2 = 2.03 in the gravel calibration without
  // rolling resistance at 0.8 of the estimate) must not stop a run. A step beyond it is one the guard refused
  // unless dem.force_timestep (or the coupled step) let it through: there the detector decides.
  if (!(dt > critical_timestep_)) {
    motion_frequency_.clear();
    return;
  }
  // The samples are the velocities after the cycles interval - window ... interval (window + 1 samples).
  const std::uint64_t interval = settings_.stability_check_interval;
  if (interval < kMotionFrequencyWindow + 1) return;
  const std::uint64_t phase = cycle_ % interval;
  if (phase == 0 || phase >= interval - kMotionFrequencyWindow) {
    sample_motion_frequency(balls_, settings_.features.rotation, motion_frequency_);
  }
}

void Model::check_motion_frequency() {
  // A window broken by a change of the assembly (or a checkpoint load) is incomplete: no verdict.
  const bool complete = motion_frequency_.samples == kMotionFrequencyWindow + 1;
  const MotionFrequencyPeak peak = complete ? highest_motion_frequency(motion_frequency_, kMotionFrequencyEnergyShare)
                                            : MotionFrequencyPeak{};
  motion_frequency_.clear();
  if (peak.ball == static_cast<std::size_t>(-1) || !(peak.omega_dt_squared > kMotionFrequencyLimit)) return;
  throw InstabilityError(
      cycle_, "ball", balls_.id[peak.ball], "(omega dt)^2 of its motion", peak.omega_dt_squared,
      kMotionFrequencyLimit,
      fmt::format("over cycles {}-{} its velocity reverses from cycle to cycle: a period of under 4 steps; "
                  "central differences are stable for omega dt < 2",
                  cycle_ - kMotionFrequencyWindow, cycle_));
}

double Model::cycle(double requested_dt) {
  if (forces_pending_) {
    throw std::logic_error("Model::cycle after measure_forces / cycle_forces_last: the pending forces would act twice");
  }
  if (needs_rebuild_) rebuild();
  const double dt = choose_timestep(requested_dt);
  timestep_ = dt;
  update_wall_velocities(dt);
  const ForcePhase forces = contact_forces(dt);
  const MotionResult moved = motion(dt);
  account_forces(forces);
  report_.timestep = dt;
  check_motion(moved);
  check_overlaps(forces);
  check_stability_if_due();
  return dt;
}

void Model::measure_forces() {
  if (forces_pending_) return;  // the forces at the present positions are already measured
  if (needs_rebuild_) rebuild();
  // The shear increments use the step of the motion that led here (none yet: its velocities are zero anyway).
  const double dt = timestep_ > 0.0 ? timestep_ : choose_timestep(0.0);
  const ForcePhase forces = contact_forces(dt);
  account_forces(forces);
  forces_pending_ = true;
  check_overlaps(forces);
}

double Model::cycle_forces_last(double requested_dt) {
  if (!forces_pending_) measure_forces();
  const double dt = choose_timestep(requested_dt);
  timestep_ = dt;
  update_wall_velocities(dt);
  const MotionResult moved = motion(dt);
  forces_pending_ = false;
  check_motion(moved);
  if (needs_rebuild_) rebuild();
  const ForcePhase forces = contact_forces(dt);
  forces_pending_ = true;
  account_forces(forces);
  report_.timestep = dt;
  check_overlaps(forces);
  check_stability_if_due();
  return dt;
}

void Model::check_energy_growth() {
  // Between two checks, mechanical energy (kinetic + strain) can only grow by the external work done (walls,
  // gravity); dissipation only lowers it. Growth beyond that means the integration is unstable. The external
  // work is known when energy tracking is on, or is zero when there is no gravity and no wall moved.
  const bool external_work_known = settings_.features.energy;
  const bool no_external_work = settings_.gravity_x == 0.0 && settings_.gravity_y == 0.0 && !walls_moved_since_check_;
  walls_moved_since_check_ = false;
  if (!external_work_known && !no_external_work) {
    energy_reference_valid_ = false;
    return;
  }
  const EnergyState e = energy_state();
  const double mechanical = e.kinetic + e.strain;
  const double work = external_work_known ? budget_.wall_work + budget_.body_work : 0.0;
  if (energy_reference_valid_) {
    const double work_since = work - energy_work_reference_;
    const double limit = energy_reference_ + work_since +
                         settings_.energy_growth_tolerance * (energy_reference_ + std::fabs(work_since)) + 1e-300;
    if (mechanical > limit) {
      throw InstabilityError(cycle_, "assembly", std::nullopt, "kinetic + strain energy (J)", mechanical, limit,
                             fmt::format("grew by more than the external work {:.6g} J since cycle {}", work_since,
                                         cycle_ - settings_.stability_check_interval));
    }
  }
  energy_reference_ = mechanical;
  energy_work_reference_ = work;
  energy_reference_valid_ = true;
}

void Model::run(std::uint64_t cycles) {
  for (std::uint64_t c = 0; c < cycles; ++c) cycle();
}

std::uint64_t Model::settle(double ratio, std::uint64_t max_cycles, std::uint64_t interval) {
  std::uint64_t done = 0;
  while (done < max_cycles) {
    const std::uint64_t n = std::min(interval, max_cycles - done);
    run(n);
    done += n;
    if (unbalanced_force_ratio() < ratio) break;
  }
  return done;
}

// The kinetic energy of the INERTIAL masses (f m, f I with density scaling f): the energy whose change the law of
// motion equates with the work of the forces, so the budget (energy_budget.hpp) and the energy-growth check close
// with it. With f > 1 the velocities are those of the scaled dynamics, so the true-mass value would be no more
// physical and would not balance; with f = 1 the two are the same.
double Model::kinetic_energy() const {
  double kinetic = 0.0;
  for (std::size_t i = 0; i < balls_.size(); ++i) {
    kinetic += 0.5 / balls_.inv_inertial_mass[i] * (balls_.vx[i] * balls_.vx[i] + balls_.vy[i] * balls_.vy[i]);
    if (settings_.features.rotation) kinetic += 0.5 / balls_.inv_inertia[i] * balls_.omega[i] * balls_.omega[i];
  }
  return kinetic;
}

EnergyState Model::energy_state() const {
  EnergyState e;
  e.kinetic = kinetic_energy();
  if (list_.first.size() == history_.shear_force.size()) {
    for (std::size_t p = 0; p < list_.first.size(); ++p) {
      const std::uint32_t i = list_.first[p], j = list_.second[p];
      const double d = std::hypot(balls_.x[j] - balls_.x[i], balls_.y[j] - balls_.y[i]);
      const double overlap = balls_.radius[i] + balls_.radius[j] - d;
      if (overlap <= 0.0) continue;
      const PairParameters& pp = pair_table_.at(balls_.material[i], balls_.material[j]);
      const double rbar = rolling_radius(balls_.radius[i], balls_.radius[j], balls_.radius[i] + balls_.radius[j]);
      add_contact_strain_energy(e.strain, pp, overlap, history_.shear_force[p], rbar, history_.rolling_moment[p]);
    }
  }
  for (std::size_t c = 0; c < wall_contacts_.size(); ++c) {
    const std::uint32_t f = wall_contacts_.feature[c];
    const std::uint32_t s = (f & 1u) ? walls_.node_segment_list[walls_.node_segment_start[f >> 1]] : (f >> 1);
    const PairParameters& pp = wall_parameters_[walls_.material[s]];
    // Overlap at the current positions (the list holds the one of the last force evaluation, a step old).
    const std::uint32_t b = wall_contacts_.ball[c];
    double px, py;
    if (f & 1u) {
      px = walls_.nodes.x[f >> 1];
      py = walls_.nodes.y[f >> 1];
    } else {
      const double ax = walls_.nodes.x[walls_.node_a[s]], ay = walls_.nodes.y[walls_.node_a[s]];
      const double ex = walls_.nodes.x[walls_.node_b[s]] - ax, ey = walls_.nodes.y[walls_.node_b[s]] - ay;
      const double len2 = ex * ex + ey * ey;
      const double t = len2 > 0.0 ? std::clamp(((balls_.x[b] - ax) * ex + (balls_.y[b] - ay) * ey) / len2, 0.0, 1.0) : 0.0;
      px = ax + t * ex;
      py = ay + t * ey;
    }
    const double overlap = std::max(0.0, balls_.radius[b] - std::hypot(balls_.x[b] - px, balls_.y[b] - py));
    // Against a wall the rolling radius is the ball's.
    add_contact_strain_energy(e.strain, pp, overlap, wall_contacts_.shear_force[c], balls_.radius[b],
                              wall_contacts_.rolling_moment[c]);
  }
  return e;
}

ContactReport Model::contacts() const {
  ContactReport out;
  if (list_.first.size() == history_.shear_force.size()) {
    for (std::size_t p = 0; p < list_.first.size(); ++p) {
      const std::uint32_t i = list_.first[p], j = list_.second[p];
      const double dx = balls_.x[j] - balls_.x[i], dy = balls_.y[j] - balls_.y[i];
      const double d = std::hypot(dx, dy);
      const double overlap = balls_.radius[i] + balls_.radius[j] - d;
      if (overlap <= 0.0) continue;
      const PairParameters& pp = pair_table_.at(balls_.material[i], balls_.material[j]);
      const double nx = dx / d, ny = dy / d;
      double fn = normal_elastic_force(pp, overlap);
      if (settings_.features.viscous) {
        const double mstar = 1.0 / (balls_.inv_inertial_mass[i] + balls_.inv_inertial_mass[j]);
        const double vn = (balls_.vx[j] - balls_.vx[i]) * nx + (balls_.vy[j] - balls_.vy[i]) * ny;
        fn -= normal_damping_coefficient(pp, mstar) * vn;
      }
      const double ci = balls_.radius[i] - 0.5 * overlap;
      out.first.push_back(i);
      out.second.push_back(j);
      out.with_wall.push_back(0);
      out.point_x.push_back(balls_.x[i] + ci * nx);
      out.point_y.push_back(balls_.y[i] + ci * ny);
      out.normal_x.push_back(nx);
      out.normal_y.push_back(ny);
      out.normal_force.push_back(fn);
      out.shear_force.push_back(history_.shear_force[p]);
      out.overlap.push_back(overlap);
    }
  }
  for (std::size_t c = 0; c < wall_contacts_.size(); ++c) {
    out.first.push_back(wall_contacts_.ball[c]);
    out.second.push_back(wall_contacts_.feature[c]);
    out.with_wall.push_back(1);
    out.point_x.push_back(wall_contacts_.point_x[c]);
    out.point_y.push_back(wall_contacts_.point_y[c]);
    out.normal_x.push_back(wall_contacts_.normal_x[c]);
    out.normal_y.push_back(wall_contacts_.normal_y[c]);
    out.normal_force.push_back(wall_contacts_.normal_force[c]);
    out.shear_force.push_back(wall_contacts_.shear_force[c]);
    out.overlap.push_back(wall_contacts_.overlap[c]);
  }
  return out;
}

// Sum over balls of |contact + body force| with the forces re-evaluated at the present positions with dt = 0 (no
// shear increments). The pass could still clip a stored shear force to the Coulomb limit at the new positions, so
// the histories are restored afterwards, as are the wall results of the last cycle: measuring must not change
// the run.
double Model::reevaluated_net_force_sum() {
  const std::vector<double> shear = history_.shear_force, rolling = history_.rolling_moment;
  const std::vector<double> fx = walls_.force_x, fy = walls_.force_y, mz = walls_.moment, ks = walls_.stiffness_sum;
  const std::vector<double> kn = walls_.node_stiffness;
  const std::vector<std::uint32_t> count = walls_.contact_count;
  ContactFeatures features = settings_.features;
  features.energy = false;
  ContactPassResult contact;
  std::fill(balls_.fx.begin(), balls_.fx.end(), 0.0);
  std::fill(balls_.fy.begin(), balls_.fy.end(), 0.0);
  std::fill(balls_.moment.begin(), balls_.moment.end(), 0.0);
  ball_contact_forces(balls_, list_, history_, pair_table_, 0.0, features, contact);
  // The pass's own wall contacts are discarded: the scratch list is overwritten by the next cycle anyway.
  wall_contact_forces(balls_, walls_, list_, wall_parameters_, wall_contacts_, wall_contacts_scratch_, wall_scratch_,
                      0.0, features, contact);
  const double net_sum = pending_net_force_sum();
  std::fill(balls_.fx.begin(), balls_.fx.end(), 0.0);
  std::fill(balls_.fy.begin(), balls_.fy.end(), 0.0);
  std::fill(balls_.moment.begin(), balls_.moment.end(), 0.0);
  walls_.force_x = fx;
  walls_.force_y = fy;
  walls_.moment = mz;
  walls_.stiffness_sum = ks;
  walls_.node_stiffness = kn;
  walls_.contact_count = count;
  history_.shear_force = shear;
  history_.rolling_moment = rolling;
  return net_sum;
}

// Sum over balls of |force in the accumulators + body force|. Forces last (cycle_forces_last) these are the
// contact forces at the present positions, read as they are (re-evaluating would zero them before the motion
// they are for).
double Model::pending_net_force_sum() const {
  double net_sum = 0.0;
  for (std::size_t i = 0; i < balls_.size(); ++i) {
    net_sum += std::hypot(balls_.fx[i] + balls_.mass[i] * settings_.gravity_x,
                          balls_.fy[i] + balls_.mass[i] * settings_.gravity_y);
  }
  return net_sum;
}

double Model::unbalanced_force_ratio() {
  if (needs_rebuild_) rebuild();
  if (balls_.size() == 0) return 0.0;
  const double net_sum = forces_pending_ ? pending_net_force_sum() : reevaluated_net_force_sum();
  const ContactReport report = contacts();
  // Summed in ascending order, not the contact list's: a list rebuilt at another cycle (a resumed run rebuilds
  // at once) lists the same contacts in another order, and the diagnostic must not differ in its last bit.
  std::vector<double> magnitude(report.size());
  for (std::size_t c = 0; c < report.size(); ++c) magnitude[c] = std::hypot(report.normal_force[c], report.shear_force[c]);
  std::sort(magnitude.begin(), magnitude.end());
  double contact_sum = 0.0;
  for (const double f : magnitude) contact_sum += f;
  if (report.size() == 0 || contact_sum == 0.0) return net_sum > 0.0 ? 1.0 : 0.0;
  return (net_sum / static_cast<double>(balls_.size())) / (contact_sum / static_cast<double>(report.size()));
}

}  // namespace demfdm::dem
