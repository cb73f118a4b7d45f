#include "demfdm/dem/instability_error.hpp"

#include <limits>

#include <fmt/format.h>

namespace demfdm::dem {

InstabilityError::InstabilityError(std::uint64_t cycle, std::string entity_kind,
                                   std::optional<std::uint64_t> entity_index, std::string quantity, double value,
                                   double limit, const std::string& detail)
    : demfdm::InstabilityError(cycle, std::move(entity_kind), entity_index, std::move(quantity), value,
                               fmt::format("> {:.6g}{}", limit, detail.empty() ? "" : " (" + detail + ")")),
      limit_(limit) {}

InstabilityError::InstabilityError(std::uint64_t cycle, std::string entity_kind,
                                   std::optional<std::uint64_t> entity_index, std::string quantity, double value)
    : demfdm::InstabilityError(cycle, std::move(entity_kind), entity_index, std::move(quantity), value,
                               "is not finite"),
      limit_(std::numeric_limits<double>::quiet_NaN()) {}

std::string InstabilityError::entity() const {
  return entity_index() ? fmt::format("{} {}", entity_kind(), *entity_index()) : entity_kind();
}

TimestepRefusedError::TimestepRefusedError(double requested, double critical)
    : std::runtime_error(fmt::format(
          "time step {:.6g} s exceeds the critical time step {:.6g} s; reduce it or set force_timestep = true",
          requested, critical)),
      requested_(requested),
      critical_(critical) {}

}  // namespace demfdm::dem
