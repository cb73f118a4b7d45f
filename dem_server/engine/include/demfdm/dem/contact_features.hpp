#pragma once
#include <array>
#include <cstddef>
#include <utility>

namespace demfdm::dem {

// Optional parts of the contact law and bookkeeping. The ball–ball and ball–wall kernels are instantiated for
// each combination (compile-time dispatch), so a feature a scene leaves off costs nothing in the inner loop.
struct ContactFeatures {
  bool rotation = true;  // spin enters the relative velocity and moments are applied
  bool shear = true;     // tangential spring with history and Coulomb slip
  bool rolling = false;  // rolling resistance (PFC rrlinear)
  bool viscous = false;  // viscous normal/shear dashpots
  bool energy = false;   // accumulate dissipation and work terms
};

inline constexpr std::size_t kContactFeatureCombinations = 32;

// Index of a feature set among the instantiations, one bit per feature. Rolling resistance acts on spins, so it
// is off without rotation.
constexpr std::size_t contact_feature_index(const ContactFeatures& f) {
  const bool rolling = f.rolling && f.rotation;
  return (f.rotation ? 1u : 0u) | (f.shear ? 2u : 0u) | (rolling ? 4u : 0u) | (f.viscous ? 8u : 0u) |
         (f.energy ? 16u : 0u);
}

constexpr ContactFeatures contact_features_of_index(std::size_t index) {
  return {.rotation = (index & 1u) != 0, .shear = (index & 2u) != 0, .rolling = (index & 4u) != 0,
          .viscous = (index & 8u) != 0, .energy = (index & 16u) != 0};
}

// The table of a kernel's instantiations, indexed by contact_feature_index: `Kernel` has a static member
// template `template <ContactFeatures F> static void run(...)`; one run<F> per feature set, chosen once per call.
template <typename Kernel, std::size_t... Index>
constexpr auto contact_kernel_table(std::index_sequence<Index...>) {
  return std::array{&Kernel::template run<contact_features_of_index(Index)>...};
}

template <typename Kernel>
inline constexpr auto kContactKernels =
    contact_kernel_table<Kernel>(std::make_index_sequence<kContactFeatureCombinations>{});

}  // namespace demfdm::dem
