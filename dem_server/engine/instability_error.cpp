#include "demfdm/dem/instability_error.hpp"

#include <fmt/format.h>

namespace demfdm::dem {

InstabilityError::InstabilityError(std::uint64_t cycle, std::string entity, std::string quantity, double value,
                                   double limit, const std::string& detail)
    : std::runtime_error(fmt::format("instability at cycle {}: {} {} {:.6g} > {:.6g}{}", cycle, entity, quantity,
                                     value, limit, detail.empty() ? "" : " (" + detail + ")")),
      cycle_(cycle),
      entity_(std::move(entity)),
      quantity_(std::move(quantity)),
      value_(value),
      limit_(limit) {}

TimestepRefusedError::TimestepRefusedError(double requested, double critical)
    : std::runtime_error(fmt::format(
          "time step {:.6g} s exceeds the critical time step {:.6g} s; reduce it or set force_timestep = true",
          requested, critical)),
      requested_(requested),
      critical_(critical) {}

}  // namespace demfdm::dem
