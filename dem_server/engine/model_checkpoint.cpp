// Checkpoint of a Model: every array and scalar that the next cycle reads, so a restarted run continues
// bitwise identically. Binary, little-endian hosts only (checked), with a magic tag and a format version.
#include <algorithm>
#include <bit>
#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "demfdm/dem/model.hpp"

namespace demfdm::dem {

namespace {

static_assert(std::endian::native == std::endian::little, "checkpoints are written little-endian");
// Format 4: ModelSettings.density_scaling. scripts/demfdm_orchestrator/resume_check.py checks these bytes too.
constexpr char kMagic[8] = {'D', 'E', 'M', 'C', 'K', 'P', 'T', '4'};
constexpr std::uint64_t kMaxArray = std::uint64_t{1} << 34;  // refuse absurd lengths from a corrupt file

class Writer {
 public:
  explicit Writer(std::ostream& out) : out_(out) {}
  template <typename T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <typename T>
  void vec(const std::vector<T>& v) {
    pod(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) out_.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
  }
  void str(const std::string& s) {
    pod(static_cast<std::uint64_t>(s.size()));
    out_.write(s.data(), static_cast<std::streamsize>(s.size()));
  }

 private:
  std::ostream& out_;
};

class Reader {
 public:
  // Knows how many bytes are left, so a corrupt length is refused before anything is allocated.
  explicit Reader(std::istream& in) : in_(in) {
    const auto here = in.tellg();
    in.seekg(0, std::ios::end);
    const auto end = in.tellg();
    in.seekg(here);
    remaining_ = (here >= 0 && end >= here) ? static_cast<std::uint64_t>(end - here) : kMaxArray;
  }
  template <typename T>
  void pod(T& v) {
    in_.read(reinterpret_cast<char*>(&v), sizeof(T));
    if (!in_) throw std::runtime_error("checkpoint: truncated file");
    remaining_ -= std::min<std::uint64_t>(remaining_, sizeof(T));
  }
  template <typename T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    pod(n);
    if (n > kMaxArray / sizeof(T) || n * sizeof(T) > remaining_) {
      throw std::runtime_error("checkpoint: corrupt array length");
    }
    remaining_ -= n * sizeof(T);
    v.resize(n);
    if (n > 0) in_.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
    if (!in_) throw std::runtime_error("checkpoint: truncated file");
  }
  void str(std::string& s) {
    std::uint64_t n = 0;
    pod(n);
    if (n > (1u << 20) || n > remaining_) throw std::runtime_error("checkpoint: corrupt string length");
    remaining_ -= n;
    s.resize(n);
    in_.read(s.data(), static_cast<std::streamsize>(n));
    if (!in_) throw std::runtime_error("checkpoint: truncated file");
  }

 private:
  std::istream& in_;
  std::uint64_t remaining_ = 0;
};

// Field by field: the struct has padding, whose bytes are indeterminate and must not reach the file.
template <typename IO, typename Settings>
void settings_io(IO& io, Settings& s) {
  io.pod(s.gravity_x); io.pod(s.gravity_y); io.pod(s.thickness); io.pod(s.local_damping); io.pod(s.skin);
  io.pod(s.timestep); io.pod(s.safety_factor); io.pod(s.density_scaling); io.pod(s.force_timestep); io.pod(s.spatial_sort);
  io.pod(s.features.rotation); io.pod(s.features.shear); io.pod(s.features.rolling); io.pod(s.features.viscous);
  io.pod(s.features.energy);
  io.pod(s.max_overlap_ratio); io.pod(s.stability_check_interval); io.pod(s.energy_growth_tolerance);
}

template <typename IO, typename Balls>
void balls_io(IO& io, Balls& b) {
  io.vec(b.id);
  io.vec(b.x); io.vec(b.y); io.vec(b.vx); io.vec(b.vy); io.vec(b.omega);
  io.vec(b.radius); io.vec(b.mass); io.vec(b.inv_inertial_mass); io.vec(b.inv_inertia);
  io.vec(b.fx); io.vec(b.fy); io.vec(b.moment); io.vec(b.material);
}

template <typename IO, typename Walls>
void walls_io(IO& io, Walls& w) {
  io.vec(w.nodes.x); io.vec(w.nodes.y); io.vec(w.nodes.vx); io.vec(w.nodes.vy);
  io.vec(w.node_a); io.vec(w.node_b); io.vec(w.material); io.vec(w.group);
  io.vec(w.force_x); io.vec(w.force_y); io.vec(w.moment); io.vec(w.contact_count);
  io.vec(w.stiffness_sum); io.vec(w.node_stiffness);
  io.vec(w.node_segment_start); io.vec(w.node_segment_list);
}

template <typename IO, typename Group>
void group_io(IO& io, Group& g) {
  io.str(g.name);
  io.vec(g.segments); io.vec(g.nodes);
  io.pod(g.motion);
  io.pod(g.velocity_x); io.pod(g.velocity_y); io.pod(g.angular_velocity); io.pod(g.centre_x); io.pod(g.centre_y);
  io.pod(g.servo_target_stress); io.pod(g.servo_direction_x); io.pod(g.servo_direction_y);
  io.pod(g.servo_relaxation); io.pod(g.servo_max_speed); io.pod(g.stress_length);
  io.pod(g.measured_stress); io.pod(g.normal_force); io.pod(g.force_x); io.pod(g.force_y);
}

template <typename IO, typename List>
void wall_contacts_io(IO& io, List& c) {
  WallContactList::for_each_column(c, [&io](auto& column) { io.vec(column); });
}

template <typename IO, typename List>
void neighbours_io(IO& io, List& l) {
  io.pod(l.skin);
  io.vec(l.first); io.vec(l.second); io.vec(l.wall_ball); io.vec(l.wall_segment);
  io.vec(l.x_at_build); io.vec(l.y_at_build); io.vec(l.node_x_at_build); io.vec(l.node_y_at_build);
  io.pod(l.build_count);
}

}  // namespace

void Model::save(std::ostream& out) const {
  Writer w(out);
  out.write(kMagic, sizeof kMagic);
  settings_io(w, settings_);
  w.vec(ball_materials_);
  w.vec(wall_materials_);
  balls_io(w, balls_);
  walls_io(w, walls_);
  w.pod(static_cast<std::uint64_t>(walls_.groups.size()));
  for (const WallGroup& g : walls_.groups) group_io(w, g);
  neighbours_io(w, list_);
  w.vec(history_.shear_force);
  w.vec(history_.rolling_moment);
  wall_contacts_io(w, wall_contacts_);
  w.vec(pending_history_.key);
  w.vec(pending_history_.shear_force);
  w.vec(pending_history_.rolling_moment);
  w.pod(history_pending_);
  w.vec(index_of_id_);
  w.pod(next_id_);
  w.pod(needs_rebuild_);
  w.pod(cycle_);
  w.pod(time_);
  w.pod(timestep_);
  w.pod(critical_timestep_);
  w.pod(report_);
  w.pod(budget_);
  w.pod(walls_moved_since_check_);
  w.pod(energy_reference_valid_);
  w.pod(energy_reference_);
  w.pod(energy_work_reference_);
  w.pod(forces_pending_);
  if (!out) throw std::runtime_error("checkpoint: write failed");
}

Model Model::load(std::istream& in) {
  char magic[8] = {};
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof kMagic) != 0) {
    throw std::runtime_error("checkpoint: not a DEM checkpoint of this format version");
  }
  Reader r(in);
  ModelSettings settings;
  settings_io(r, settings);
  std::vector<BallMaterial> ball_materials;
  std::vector<WallMaterial> wall_materials;
  r.vec(ball_materials);
  r.vec(wall_materials);
  Model m(settings, ball_materials, wall_materials);
  balls_io(r, m.balls_);
  walls_io(r, m.walls_);
  std::uint64_t groups = 0;
  r.pod(groups);
  if (groups > (1u << 20)) throw std::runtime_error("checkpoint: corrupt wall group count");
  m.walls_.groups.resize(groups);
  for (WallGroup& g : m.walls_.groups) group_io(r, g);
  neighbours_io(r, m.list_);
  r.vec(m.history_.shear_force);
  r.vec(m.history_.rolling_moment);
  wall_contacts_io(r, m.wall_contacts_);
  r.vec(m.pending_history_.key);
  r.vec(m.pending_history_.shear_force);
  r.vec(m.pending_history_.rolling_moment);
  r.pod(m.history_pending_);
  r.vec(m.index_of_id_);
  r.pod(m.next_id_);
  r.pod(m.needs_rebuild_);
  r.pod(m.cycle_);
  r.pod(m.time_);
  r.pod(m.timestep_);
  r.pod(m.critical_timestep_);
  r.pod(m.report_);
  r.pod(m.budget_);
  r.pod(m.walls_moved_since_check_);
  r.pod(m.energy_reference_valid_);
  r.pod(m.energy_reference_);
  r.pod(m.energy_work_reference_);
  r.pod(m.forces_pending_);
  const std::size_t n = m.balls_.x.size();
  for (const auto* v : {&m.balls_.y, &m.balls_.vx, &m.balls_.vy, &m.balls_.omega, &m.balls_.radius, &m.balls_.mass,
                        &m.balls_.inv_inertial_mass, &m.balls_.inv_inertia, &m.balls_.fx, &m.balls_.fy, &m.balls_.moment}) {
    if (v->size() != n) throw std::runtime_error("checkpoint: inconsistent ball arrays");
  }
  if (m.balls_.id.size() != n || m.balls_.material.size() != n) throw std::runtime_error("checkpoint: inconsistent ball arrays");
  for (std::uint8_t mat : m.balls_.material) {
    if (mat >= ball_materials.size()) throw std::runtime_error("checkpoint: ball material out of range");
  }
  for (std::uint32_t p : m.list_.first) if (p >= n) throw std::runtime_error("checkpoint: neighbour index out of range");
  for (std::uint32_t p : m.list_.second) if (p >= n) throw std::runtime_error("checkpoint: neighbour index out of range");
  return m;
}

}  // namespace demfdm::dem
