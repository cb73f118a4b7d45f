#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

namespace demfdm::dem {

// Thrown when the run has become numerically meaningless. Carries where and what, so the runner can report it
// and exit with the runtime-failure code.
class InstabilityError : public std::runtime_error {
 public:
  InstabilityError(std::uint64_t cycle, std::string entity, std::string quantity, double value, double limit,
                   const std::string& detail);
  std::uint64_t cycle() const { return cycle_; }
  const std::string& entity() const { return entity_; }
  const std::string& quantity() const { return quantity_; }
  double value() const { return value_; }
  double limit() const { return limit_; }

 private:
  std::uint64_t cycle_;
  std::string entity_, quantity_;
  double value_, limit_;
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
