#pragma once
#include <fmt/format.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace demfdm {

// A solver detected that its state is no longer physical (runaway overlap, non-finite velocity, negative
// zone area, ...). Runners catch it, close their files and exit with kExitRuntimeFailure (1).
// what(): "instability at cycle 1234: ball 77 overlap ratio 0.142 > 0.1"
//         "instability at cycle 12: zone 1045 velocity nan is not finite"
//         "instability at cycle 99: contact overlap ratio 0.3 > 0.1" (no index)
// Numbers are printed with 6 significant digits. Header-only so that the engines, which throw it, need no
// library beyond fmt.
class InstabilityError : public std::runtime_error {
 public:
  // Comparison form: `relation` is e.g. ">", "<", ">=": "<quantity> <value> <relation> <limit>".
  InstabilityError(std::uint64_t cycle, std::string entity_kind, std::optional<std::uint64_t> entity_index,
                   std::string quantity, double value, std::string relation, double limit)
      : InstabilityError(cycle, std::move(entity_kind), entity_index, std::move(quantity), value,
                         fmt::format("{} {:.6g}", relation, limit)) {}
  // Free form: "<quantity> <value> <condition>", e.g. condition "is not finite".
  InstabilityError(std::uint64_t cycle, std::string entity_kind, std::optional<std::uint64_t> entity_index,
                   std::string quantity, double value, std::string condition)
      : std::runtime_error(fmt::format("instability at cycle {}: {} {} {:.6g} {}", cycle,
                                       entity_text(entity_kind, entity_index), quantity, value, condition)),
        cycle_(cycle),
        entity_kind_(std::move(entity_kind)),
        entity_index_(entity_index),
        quantity_(std::move(quantity)),
        value_(value) {}

  std::uint64_t cycle() const { return cycle_; }
  const std::string& entity_kind() const { return entity_kind_; }
  const std::optional<std::uint64_t>& entity_index() const { return entity_index_; }
  const std::string& quantity() const { return quantity_; }
  double value() const { return value_; }

 private:
  // "ball 77", or the kind alone when there is no index.
  static std::string entity_text(const std::string& kind, const std::optional<std::uint64_t>& index) {
    return index ? fmt::format("{} {}", kind, *index) : kind;
  }

  std::uint64_t cycle_;
  std::string entity_kind_;
  std::optional<std::uint64_t> entity_index_;
  std::string quantity_;
  double value_;
};

}  // namespace demfdm
