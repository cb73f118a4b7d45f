#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace demfdm::dem {

// Wall nodes in structure-of-arrays form. Segments reference two node indices; this is how the coupled run
// drives the interface: FDM grid-node velocities become wall-node velocities.
struct WallNodes {
  std::vector<double> x, y;    // (m)
  std::vector<double> vx, vy;  // velocity over the coming step (m/s)
  std::size_t size() const { return x.size(); }
};

// How a wall group's nodes get their velocity each cycle.
enum class WallMotion : std::uint8_t {
  kExternal,   // node velocities set from outside (coupling) or left as they are
  kPrescribed, // rigid motion: translation (vx, vy) plus rotation omega about a moving centre
  kServo,      // PFC servo: v = G (sigma_target - sigma_measured) along `servo_direction`
};

struct WallGroup {
  std::string name;
  std::vector<std::uint32_t> segments;
  std::vector<std::uint32_t> nodes;
  WallMotion motion = WallMotion::kExternal;
  // kPrescribed
  double velocity_x = 0.0, velocity_y = 0.0, angular_velocity = 0.0;
  double centre_x = 0.0, centre_y = 0.0;
  // kServo (PFC2D manual, "servo-control": u = G (sigma_measured - sigma_required),
  // G = alpha A / (k_n N_c dt) with relaxation factor alpha)
  double servo_target_stress = 0.0;   // compression positive (Pa)
  double servo_direction_x = 0.0, servo_direction_y = 0.0;  // unit vector pointing into the sample
  double servo_relaxation = 0.5;      // alpha
  double servo_max_speed = 1.0;       // |v| cap (m/s)
  double stress_length = 0.0;         // length the normal force is spread over for measured_stress
                                      // (0: the group's segment length; a biaxial test sets the sample size)
  // Measured after each cycle:
  double measured_stress = 0.0;       // normal force on the group / (length * thickness)
  double normal_force = 0.0;          // force the balls push with, along -servo_direction (N)
  double force_x = 0.0, force_y = 0.0;
};

// Segments, their groups and the per-cycle results the coupling reads back.
struct WallSystem {
  WallNodes nodes;
  std::vector<std::uint32_t> node_a, node_b;  // per segment
  std::vector<std::uint8_t> material;         // per segment, index into the wall material table
  std::vector<std::uint32_t> group;           // per segment
  std::vector<WallGroup> groups;
  // Per segment, after each cycle: force the balls exert on it and its moment about the segment midpoint.
  std::vector<double> force_x, force_y, moment;
  std::vector<std::uint32_t> contact_count;
  std::vector<double> stiffness_sum;          // per segment: sum of contact kn
  std::vector<double> node_stiffness;         // per node: contact kn split by contact position
  // Node -> incident segments (CSR), rebuilt by finalise_topology().
  std::vector<std::uint32_t> node_segment_start, node_segment_list;

  std::size_t segment_count() const { return node_a.size(); }
};

// Builds node incidence and sizes the per-segment arrays; call after adding or removing segments.
void finalise_topology(WallSystem& walls);

// Adds a group of nodes and segments (segments as pairs of local node indices); returns the group index.
std::size_t add_wall_group(WallSystem& walls, const std::string& name, const std::vector<double>& node_x,
                           const std::vector<double>& node_y,
                           const std::vector<std::pair<std::uint32_t, std::uint32_t>>& local_segments,
                           std::uint8_t material);

// Removes a group (its nodes and segments); indices of later groups' nodes and segments shift down.
void remove_wall_group(WallSystem& walls, std::size_t group_index);

}  // namespace demfdm::dem
