#pragma once
#include <cstdint>

namespace demfdm::fdm {

// Plastic state flags of a zone (FLAC's plot of "plasticity indicators"): "now" bits are set when any
// sub-triangle yielded in the last cycle, "past" bits once it ever yielded.
namespace plastic_state {
inline constexpr std::uint8_t shear_now = 1;
inline constexpr std::uint8_t tension_now = 2;
inline constexpr std::uint8_t shear_past = 4;
inline constexpr std::uint8_t tension_past = 8;
inline constexpr std::uint8_t now_mask = shear_now | tension_now;
}  // namespace plastic_state

}  // namespace demfdm::fdm
