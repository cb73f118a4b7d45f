#pragma once
#include <istream>
#include <ostream>

namespace demfdm::fdm_coupled {

// The plate over the column during the start carries a seating stress (loading.seating_stress), as a plate
// load test seats its plate before the test. By default the clay's surcharge: the column then starts under the
// vertical stress the clay beside it carries, in equilibrium with the clay's K0 push, instead of squeezed
// between a plate at rest and the clay (measured on the column-only cell with the plate at rest: 20 kPa
// vertical against 77 kPa lateral, a column near its passive state before any load).
//
// Why a dead load and not a servo. A kinematic servo (PFC's wall servo, v = alpha (sigma_target - sigma) A /
// (K dt)) is bounded by the plate's own contact stiffness K, some 1000 times the column's behind it: measured,
// 45 000 cycles from 74 to 99 kPa; driven faster (the loading speed) it rings cycle by cycle (one step of
// 0.2 m/s moves the plate's contacts by 48 kPa). The plate here is a body of its own under the dead load
// sigma_target A, stepped as the clay's nodes are (FLAC's static mass scaling: mass k dt^2, central differences
// stable for dt < 2 sqrt(m / k), here dt sqrt(k / m) = 1; local damping alpha as FLAC's):
//     m dv/dt = F,   F = sigma_target A - R,   v += (F - alpha |F| sign(v)) dt / m,   m = K dt^2,
// R the column's reaction on the plate and K its contact stiffness (the DEM's node stiffness of the plate's
// nodes, the largest met so far: the mass never drops, so a contact lost and found again cannot make the
// step unstable). It settles with the column at the column's own rate, as the clay does.
class SeatingPlate {
 public:
  SeatingPlate() = default;
  SeatingPlate(double target_stress, double plate_area, double local_damping)
      : target_(target_stress), area_(plate_area), damping_(local_damping) {}

  bool active() const { return target_ > 0.0 && area_ > 0.0; }
  double target() const { return target_; }
  // The plate's speed for the next cycle (m/s, downward positive), from the column's stress on it (Pa) and
  // its contact stiffness k (N/m, 0 when not reported) of the last reply.
  double step(double column_stress, double k, double dt);
  // Within 1 % of the target: the plate is seated.
  bool seated(double column_stress) const;

  // Checkpoint state: speed and mass.
  void save(std::ostream& out) const;
  void load(std::istream& in);

 private:
  static constexpr double kSeatedTolerance = 0.01;
  double target_ = 0.0, area_ = 0.0, damping_ = 0.7;
  double velocity_ = 0.0;   // m/s, downward positive
  double stiffness_ = 0.0;  // N/m: the largest contact stiffness met (the mass is stiffness_ dt^2)
};

}  // namespace demfdm::fdm_coupled
