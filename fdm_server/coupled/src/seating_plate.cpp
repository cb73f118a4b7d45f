#include "demfdm/fdm_coupled/seating_plate.hpp"

#include <algorithm>
#include <cmath>

#include "demfdm/fdm_coupled/state_stream.hpp"

namespace demfdm::fdm_coupled {

double SeatingPlate::step(double column_stress, double k, double dt) {
  if (!active() || !(dt > 0.0) || !std::isfinite(column_stress)) return 0.0;
  if (k > stiffness_ && std::isfinite(k)) stiffness_ = k;
  // No contact reported yet: the plate stays where it is (the column was built up to it).
  if (!(stiffness_ > 0.0)) return velocity_ = 0.0;
  const double mass = stiffness_ * dt * dt;
  const double force = (target_ - column_stress) * area_;
  const double sign = static_cast<double>((velocity_ > 0.0) - (velocity_ < 0.0));
  velocity_ += (force - damping_ * std::abs(force) * sign) * dt / mass;
  return velocity_;
}

bool SeatingPlate::seated(double column_stress) const {
  return !active() || std::abs(column_stress - target_) <= kSeatedTolerance * target_;
}

void SeatingPlate::save(std::ostream& o) const {
  put(o, velocity_);
  put(o, stiffness_);
}

void SeatingPlate::load(std::istream& i) {
  velocity_ = get<double>(i);
  stiffness_ = get<double>(i);
}

}  // namespace demfdm::fdm_coupled
