#pragma once
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace demfdm {

// A solver detected that its state is no longer physical (runaway overlap, non-finite velocity, negative
// zone area, ...). Runners catch it, close their files and exit with kExitRuntimeFailure (1).
// what(): "instability at cycle 1234: ball 77 overlap ratio 0.142 > 0.1"
//         "instability at cycle 12: zone 1045 velocity nan is not finite"
//         "instability at cycle 99: contact overlap ratio 0.3 > 0.1" (no index)
// Numbers are printed with 6 significant digits.
class InstabilityError : public std::runtime_error {
 public:
  // Comparison form: `relation` is e.g. ">", "<", ">=": "<quantity> <value> <relation> <limit>".
  InstabilityError(std::uint64_t cycle, std::string entity_kind, std::optional<std::uint64_t> entity_index,
                   std::string quantity, double value, std::string relation, double limit);
  // Free form: "<quantity> <value> <condition>", e.g. condition "is not finite".
  InstabilityError(std::uint64_t cycle, std::string entity_kind, std::optional<std::uint64_t> entity_index,
                   std::string quantity, double value, std::string condition);

  std::uint64_t cycle() const { return cycle_; }
  const std::string& entity_kind() const { return entity_kind_; }
  const std::optional<std::uint64_t>& entity_index() const { return entity_index_; }
  const std::string& quantity() const { return quantity_; }
  double value() const { return value_; }

 private:
  std::uint64_t cycle_;
  std::string entity_kind_;
  std::optional<std::uint64_t> entity_index_;
  std::string quantity_;
  double value_;
};

}  // namespace demfdm
