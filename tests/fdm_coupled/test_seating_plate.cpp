// The seating plate (seating_plate.hpp) on a column of linear stiffness k_c behind contacts 1000 times
// stiffer (the measured ratio in the coupled cell): it must come to its dead load, R = sigma_target A, and stay
// there, without the cycle-by-cycle ringing of a plate driven at a set speed, and in a few hundred cycles,
// not the tens of thousands a contact-stiffness servo needs.
#include <gtest/gtest.h>

#include <cmath>

#include "demfdm/fdm_coupled/seating_plate.hpp"

namespace demfdm::fdm_coupled {
namespace {

struct Outcome {
  int seated_at = -1;     // first cycle within 1 % of the target (and the last time it entered that band)
  double final_stress = 0.0;
  double largest_stress = 0.0;
};

// The plate on a column that answers instantly (quasi-static column: R = k_c u), contact stiffness reported K.
Outcome seat(double column_stiffness, double contact_stiffness, int cycles) {
  const double target = 1.0e5, area = 0.03, dt = 7.3e-7;
  SeatingPlate plate(target, area, 0.7);
  double u = 0.0, stress = 0.0;
  Outcome o;
  for (int c = 1; c <= cycles; ++c) {
    const double v = plate.step(stress, contact_stiffness, dt);
    u += v * dt;
    stress = column_stiffness * u / area;
    o.largest_stress = std::max(o.largest_stress, stress);
    if (plate.seated(stress)) {
      if (o.seated_at < 0) o.seated_at = c;
    } else {
      o.seated_at = -1;
    }
  }
  o.final_stress = stress;
  return o;
}

TEST(seating_plate, comes_to_its_dead_load_behind_stiff_contacts) {
  const double k_column = 7.5e6;  // N/m: E A / L of a 0.4 m column of 100 MPa over 0.03 m^2
  const Outcome o = seat(k_column, 1000.0 * k_column, 20000);
  ASSERT_GT(o.seated_at, 0) << "never seated; final stress " << o.final_stress;
  EXPECT_LT(o.seated_at, 5000);
  EXPECT_NEAR(o.final_stress, 1.0e5, 1.0);
  // Damped: the first overshoot is well below the target's double (an undamped mass would reach it).
  EXPECT_LT(o.largest_stress, 1.6e5);
}

TEST(seating_plate, is_stable_when_the_contacts_are_the_whole_stiffness) {
  const double k = 1.0e10;
  const Outcome o = seat(k, k, 20000);
  ASSERT_GT(o.seated_at, 0) << "never seated; final stress " << o.final_stress;
  EXPECT_NEAR(o.final_stress, 1.0e5, 1.0);
}

TEST(seating_plate, stays_at_rest_without_a_contact_and_when_inactive) {
  SeatingPlate plate(1.0e5, 0.03, 0.7);
  EXPECT_EQ(plate.step(0.0, 0.0, 1e-6), 0.0);  // nothing reported on the plate: it does not move
  SeatingPlate none;
  EXPECT_FALSE(none.active());
  EXPECT_EQ(none.step(5.0e4, 1e9, 1e-6), 0.0);
  EXPECT_TRUE(none.seated(5.0e4));
}

}  // namespace
}  // namespace demfdm::fdm_coupled
