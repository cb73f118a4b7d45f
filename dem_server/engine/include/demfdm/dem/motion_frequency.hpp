#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "demfdm/dem/ball_state.hpp"

namespace demfdm::dem {

// The frequency of each ball's own motion, measured in time steps: the detector of a step beyond the
// central-difference stability limit that the dynamics itself shows, whatever the critical-step estimate said.
//
// The central-difference scheme integrates a mode of angular frequency omega with the half-step velocities
// obeying v(n+1) + v(n-1) = (2 - (omega dt)^2) v(n) (Belytschko, Liu & Moran, "Nonlinear Finite Elements for
// Continua and Structures", 2000, sec. 6.3); it is stable for omega dt < 2, where the amplification reaches -1
// and the mode flips sign every step. Over a window of consecutive half-step velocities v(0) ... v(K) of one
// ball (translation and spin, weighted by mass and moment of inertia)
//     q = sum_n |v(n) - v(n-1)|^2 / sum_n (|v(n)|^2 + |v(n-1)|^2) / 2 = 2 (1 - rho),  0 <= q <= 4,
// with rho the lag-one correlation of the velocity. For a resolved mode q = 4 sin^2(omega~ dt / 2) = (omega dt)^2
// (omega~ the scheme's discrete frequency); for a mixture it is the kinetic-energy-weighted mean over the
// velocity's spectrum (Parseval), so steady flow gives q ~ 0 and a velocity that reverses every step q = 4.
// q > 2 means rho < 0: the velocity is anti-correlated from one step to the next, a period of fewer than four
// steps, which no resolved motion has. At the DEM's own automatic step, dt = s sqrt(m / sum(kn + ks)), the
// measured q of stable runs stays below about s^2 (docs/stability.md), i.e. below 1 up to the critical estimate.
struct MotionFrequencyWindow {
  std::vector<double> last_vx, last_vy, last_omega;  // the previous sample, by ball index
  std::vector<double> change;  // per ball: sum over the window of m |dv|^2 + I dw^2
  std::vector<double> level;   // per ball: sum of m (|v(n)|^2 + |v(n-1)|^2) / 2 + I (w(n)^2 + w(n-1)^2) / 2
  std::uint32_t samples = 0;   // velocity samples taken; the window holds samples - 1 increments

  void clear() { samples = 0; }
};

// Adds the balls' present velocities (v(t + dt/2) after a law-of-motion step) to the window. The first sample
// only records; a window whose ball count changed restarts.
void sample_motion_frequency(const BallState& balls, bool rotation, MotionFrequencyWindow& window);

// Reorders the per-ball arrays as permute_balls does (new index k holds old ball order[k]).
void permute_motion_frequency(MotionFrequencyWindow& window, const std::vector<std::uint32_t>& order);

struct MotionFrequencyPeak {
  double omega_dt_squared = 0.0;  // q of the ball below
  std::size_t ball = static_cast<std::size_t>(-1);  // array index; -1: no ball qualified
};

// The ball with the largest q among those whose kinetic energy over the window is at least `min_energy_share`
// of the mean per ball: a ball (almost) at rest, whose velocity is made by single contact events, carries no
// energy that could make a run wrong.
MotionFrequencyPeak highest_motion_frequency(const MotionFrequencyWindow& window, double min_energy_share);

}  // namespace demfdm::dem
