#pragma once
#include <cstdint>
#include <vector>

namespace demfdm::dem {

// Every current contact with its forces, for measurement and output. For ball–ball contacts `first`/`second`
// are ball indices and the force is the one on `second` (normal from first to second); for ball–wall contacts
// `first` is the ball, `second` the wall feature (2 s edge, 2 v + 1 node) and the force is the one on the ball
// (normal from the wall to the ball).
struct ContactReport {
  std::vector<std::uint32_t> first, second;
  std::vector<std::uint8_t> with_wall;
  std::vector<double> point_x, point_y, normal_x, normal_y;
  std::vector<double> normal_force, shear_force;  // elastic + viscous normal part; shear along t = (-ny, nx)
  std::vector<double> overlap;
  std::size_t size() const { return first.size(); }
};

}  // namespace demfdm::dem
