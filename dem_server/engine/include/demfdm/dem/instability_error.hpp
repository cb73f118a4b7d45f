#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "demfdm/core/instability_error.hpp"

namespace demfdm::dem {

// The DEM's instability: the project-wide demfdm::InstabilityError (runners map it to exit code 1) plus the
// limit that was exceeded. what(): "instability at cycle 1234: ball 77 overlap ratio 0.142 > 0.1 (contact with
// ball 80)".
class InstabilityError : public demfdm::InstabilityError {
 public:
  // "<kind> <index> <quantity> <value> > <limit> (<detail>)"
  InstabilityError(std::uint64_t cycle, std::string entity_kind, std::optional<std::uint64_t> entity_index,
                   std::string quantity, double value, double limit, const std::string& detail);
  // "<kind> <index> <quantity> <value> is not finite"
  InstabilityError(std::uint64_t cycle, std::string entity_kind, std::optional<std::uint64_t> entity_index,
                   std::string quantity, double value);
  // "ball 77", "assembly"
  std::string entity() const;
  double limit() const { return limit_; }

 private:
  double limit_;
};

// Thrown when a fixed time step exceeds the critical one and force_timestep is not set.
class TimestepRefusedError : public std::runtime_error {
 public:
  TimestepRefusedError(double requested, double critical);
  double requested() const { return requested_; }
  double critical() const { return critical_; }

 private:
  double requested_, critical_;
};

}  // namespace demfdm::dem
