#pragma once
#include <array>

#include "demfdm/dem/model.hpp"

namespace demfdm::dem {

struct MeasurementCircle {
  double x = 0.0, y = 0.0, radius = 0.0;
};

// Area fraction of the circle not covered by disks (exact circle–circle intersection areas).
double porosity(const BallState& balls, const MeasurementCircle& circle);

// Average stress tensor {s_xx, s_xy, s_yx, s_yy} over the circle, compression positive:
//   sigma_ij = (1/A) sum_c l_i^c f_j^c,
// over contacts whose contact point lies in the circle, f^c the force on the second ball and l^c the branch
// vector from the first ball's centre to the second's (for a wall contact: from the contact point to the ball
// centre, f on the ball). This is PFC's sigma_ij = -(1/V) sum f l with its tension-positive sign flipped;
// divided by the out-of-plane thickness to give Pa.
std::array<double, 4> average_stress(const Model& model, const MeasurementCircle& circle);

// Mean number of contacts (ball and wall) per ball whose centre lies in the circle.
double coordination_number(const Model& model, const MeasurementCircle& circle);

}  // namespace demfdm::dem
