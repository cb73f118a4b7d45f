// Measurement circles on a pressed triangular lattice, where porosity, average stress and coordination number
// have closed forms: lattice spacing a, contact force f, solid fraction pi r^2 / (sqrt(3)/2 a^2),
// isotropic stress sigma = sqrt(3) f / (a t) (three contacts of branch length a per ball of area sqrt(3)/2 a^2,
// sum over the three directions of n n^T = 3/2 I), six contacts per ball.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "demfdm/dem/measurement.hpp"
#include "test_assemblies.hpp"

namespace demfdm::dem {
namespace {

TEST(Measurement, PressedTriangularLattice) {
  ModelSettings s;
  Model m(s, {testing::gravel(0.5)}, {testing::steel(0.0)});
  const double r = 0.005, squeeze = 0.002;
  testing::add_pressed_lattice(m, 40, 40, r, squeeze);
  m.critical_timestep();  // builds the neighbour list; no motion needed, forces follow from the positions
  const double a = 2.0 * r * (1.0 - squeeze);
  const double f = 0.5 * testing::gravel(0.5).kn * (2.0 * r - a);  // ball stiffnesses in series
  // Circle in the middle of the lattice, 12 spacings in radius.
  const double width = 2.0 * r * (1.0 - 2.0 * squeeze) + a * 39;
  const double height = 2.0 * r * (1.0 - 2.0 * squeeze) + a * std::sqrt(3.0) / 2.0 * 39;
  const MeasurementCircle circle{0.5 * width, 0.5 * height, 12.0 * a};

  const double solid = std::numbers::pi * r * r / (std::sqrt(3.0) / 2.0 * a * a);
  EXPECT_NEAR(porosity(m.balls(), circle), 1.0 - solid, 0.01);

  const auto stress = average_stress(m, circle);
  const double expected = std::sqrt(3.0) * f / (a * m.settings().thickness);
  EXPECT_NEAR(stress[0] / expected, 1.0, 0.05);
  EXPECT_NEAR(stress[3] / expected, 1.0, 0.05);
  EXPECT_NEAR(stress[1] / expected, 0.0, 0.02);
  EXPECT_NEAR(stress[1], stress[2], 1e-9 * expected);  // no shear forces: f is parallel to l
  EXPECT_NEAR(coordination_number(m, circle), 6.0, 1e-12);
}

}  // namespace
}  // namespace demfdm::dem
