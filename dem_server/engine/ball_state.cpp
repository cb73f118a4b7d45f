#include "demfdm/dem/ball_state.hpp"

#include <numbers>

namespace demfdm::dem {

void set_ball_radius(BallState& balls, std::size_t i, double radius, double density, double thickness,
                     double density_scaling) {
  const double mass = density * std::numbers::pi * radius * radius * thickness;
  const double inertial_mass = density_scaling * mass;
  balls.radius[i] = radius;
  balls.mass[i] = mass;
  balls.inv_inertial_mass[i] = 1.0 / inertial_mass;
  balls.inv_inertia[i] = 2.0 / (inertial_mass * radius * radius);  // solid disk I = m r^2 / 2
}

std::size_t append_ball(BallState& balls, std::uint32_t id, double x, double y, double radius, double density,
                        double thickness, double density_scaling, std::uint8_t material) {
  balls.id.push_back(id);
  balls.x.push_back(x);
  balls.y.push_back(y);
  balls.vx.push_back(0.0);
  balls.vy.push_back(0.0);
  balls.omega.push_back(0.0);
  balls.radius.push_back(0.0);
  balls.mass.push_back(0.0);
  balls.inv_inertial_mass.push_back(0.0);
  balls.inv_inertia.push_back(0.0);
  set_ball_radius(balls, balls.x.size() - 1, radius, density, thickness, density_scaling);
  balls.fx.push_back(0.0);
  balls.fy.push_back(0.0);
  balls.moment.push_back(0.0);
  balls.material.push_back(material);
  return balls.x.size() - 1;
}

namespace {
template <typename T>
void permute(std::vector<T>& values, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
  scratch.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = values[order[k]];
  values.swap(scratch);
}
}  // namespace

void permute_balls(BallState& balls, const std::vector<std::uint32_t>& order) {
  std::vector<double> scratch;
  for (auto* v : {&balls.x, &balls.y, &balls.vx, &balls.vy, &balls.omega, &balls.radius, &balls.mass,
                  &balls.inv_inertial_mass, &balls.inv_inertia, &balls.fx, &balls.fy, &balls.moment}) {
    permute(*v, order, scratch);
  }
  std::vector<std::uint32_t> scratch_id;
  permute(balls.id, order, scratch_id);
  std::vector<std::uint8_t> scratch_material;
  permute(balls.material, order, scratch_material);
}

}  // namespace demfdm::dem
