#include "demfdm/common/instability_error.hpp"

#include <fmt/format.h>

namespace demfdm {

namespace {

std::string entity_text(const std::string& kind, const std::optional<std::uint64_t>& index) {
  return index ? fmt::format("{} {}", kind, *index) : kind;
}

}  // namespace

InstabilityError::InstabilityError(std::uint64_t cycle, std::string entity_kind,
                                   std::optional<std::uint64_t> entity_index, std::string quantity, double value,
                                   std::string relation, double limit)
    : InstabilityError(cycle, std::move(entity_kind), entity_index, std::move(quantity), value,
                       fmt::format("{} {:.6g}", relation, limit)) {}

InstabilityError::InstabilityError(std::uint64_t cycle, std::string entity_kind,
                                   std::optional<std::uint64_t> entity_index, std::string quantity, double value,
                                   std::string condition)
    : std::runtime_error(fmt::format("instability at cycle {}: {} {} {:.6g} {}", cycle,
                                     entity_text(entity_kind, entity_index), quantity, value, condition)),
      cycle_(cycle),
      entity_kind_(std::move(entity_kind)),
      entity_index_(entity_index),
      quantity_(std::move(quantity)),
      value_(value) {}

}  // namespace demfdm
