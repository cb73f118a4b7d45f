#include "demfdm/fdm_coupled/bore_support.hpp"

#include <algorithm>
#include <stdexcept>

#include "demfdm/fdm_coupled/state_stream.hpp"

namespace demfdm::fdm_coupled {

BoreSupport::BoreSupport(std::vector<std::int32_t> nodes, std::int64_t release_cycles)
    : nodes_(std::move(nodes)), release_cycles_(release_cycles) {
  if (release_cycles < 0) throw std::invalid_argument("bore support: release_cycles must be >= 0");
  reaction_x_.assign(nodes_.size(), 0.0);
  reaction_y_.assign(nodes_.size(), 0.0);
}

void BoreSupport::hold(fdm::FdmModel& m) {
  if (!active()) return;
  own_fixity_.resize(nodes_.size());
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const auto i = static_cast<std::size_t>(nodes_[k]);
    own_fixity_[k] = m.nodes.fixity[i];
    // Held where it stands: the face is at rest at the start (the bed is in its K0 equilibrium), so a fixed
    // component's prescribed velocity is that of a plain fixity.
    if (!(m.nodes.fixity[i] & fdm::fixity::x)) m.nodes.fixed_vx[i] = 0.0;
    if (!(m.nodes.fixity[i] & fdm::fixity::y)) m.nodes.fixed_vy[i] = 0.0;
    m.nodes.fixity[i] = fdm::fixity::both;
  }
}

void BoreSupport::take_reactions(fdm::FdmModel& m) {
  if (!active() || own_fixity_.size() != nodes_.size()) return;
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    const auto i = static_cast<std::size_t>(nodes_[k]);
    // A fixed node's fx, fy is its unbalanced force, which the fixity cancels (measurement.hpp, support_force):
    // the support's force is its opposite. A component the face had fixed of its own (the base's rollers)
    // keeps that fixity and needs no applied force.
    reaction_x_[k] = (own_fixity_[k] & fdm::fixity::x) ? 0.0 : -m.nodes.fx[i];
    reaction_y_[k] = (own_fixity_[k] & fdm::fixity::y) ? 0.0 : -m.nodes.fy[i];
    m.nodes.fixity[i] = own_fixity_[k];
  }
}

void BoreSupport::blend(std::uint64_t cycle, const std::vector<double>& fx, const std::vector<double>& fy,
                        std::vector<double>& out_fx, std::vector<double>& out_fy) const {
  const double w =
      std::min(1.0, static_cast<double>(cycle - 1) / static_cast<double>(std::max<std::int64_t>(1, release_cycles_)));
  const std::size_t n = nodes_.size();
  out_fx.resize(n);
  out_fy.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double dem_x = k < fx.size() ? fx[k] : 0.0, dem_y = k < fy.size() ? fy[k] : 0.0;
    out_fx[k] = (1.0 - w) * reaction_x_[k] + w * dem_x;
    out_fy[k] = (1.0 - w) * reaction_y_[k] + w * dem_y;
  }
}

void BoreSupport::save(std::ostream& o) const {
  put_vector(o, reaction_x_);
  put_vector(o, reaction_y_);
}

void BoreSupport::load(std::istream& i) {
  get_vector(i, reaction_x_, nodes_.size());
  get_vector(i, reaction_y_, nodes_.size());
  if (reaction_x_.size() != nodes_.size() || reaction_y_.size() != nodes_.size()) {
    throw std::runtime_error("coupled FDM checkpoint: the bore support's reactions do not match the interface");
  }
}

}  // namespace demfdm::fdm_coupled
