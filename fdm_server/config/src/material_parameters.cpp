#include "demfdm/fdm_config/material_parameters.hpp"

#include <fmt/format.h>

#include <array>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace demfdm::fdm_config {
namespace {

// Scenario spellings of earlier versions and the one accepted now: standalone scenes spelled the Cam clay
// keys out, coupled scenes used the short forms users edit most; one set for both.
constexpr std::array<std::pair<std::string_view, std::string_view>, 3> kRenamedKeys{{
    {"poisson_ratio", "poisson"},
    {"overconsolidation_ratio", "ocr"},
    {"pore_stiffness", "pore_fluid_stiffness"},
}};
constexpr std::string_view kRenamedModel = "modified_cam_clay";
constexpr std::string_view kCamClayModel = "mcc";

// Moduli: above any soil or rock (steel is 2e11 Pa), so a unit slip (MPa given as Pa * 1e6) is caught.
const RealRange kModulus = RealRange::open(0.0, 1e13);
// Poisson's ratio of an isotropic elastic solid: K > 0 and G > 0 need -1 < nu < 1/2.
const RealRange kPoisson = RealRange::open(-1.0, 0.5);

void refuse_renamed_keys(const ScenarioTable& t) {
  for (const auto& [old_key, new_key] : kRenamedKeys) {
    if (t.contains(old_key)) {
      const std::string accepted = t.path().empty() ? std::string(new_key) : t.path() + "." + std::string(new_key);
      throw t.error(old_key, fmt::format("is not a key (did you mean '{}'? one spelling in standalone and coupled "
                                         "scenes)", accepted));
    }
  }
}

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// Bulk and shear modulus from Young's modulus and Poisson's ratio (isotropic elasticity; plane strain uses the
// 3D moduli): K = E / (3 (1 - 2 nu)), G = E / (2 (1 + nu)).
fdm::ElasticProperties moduli_from_young_poisson(double young, double poisson) {
  return {young / (3.0 * (1.0 - 2.0 * poisson)), young / (2.0 * (1.0 + poisson))};
}

// Either (young, poisson) or (bulk_modulus, shear_modulus): one pair, never a mixture.
fdm::ElasticProperties read_elastic_moduli(const ScenarioTable& t) {
  const bool by_bulk = t.contains("bulk_modulus") || t.contains("shear_modulus");
  const bool by_young = t.contains("young") || t.contains("poisson");
  if (by_bulk && by_young) {
    throw t.error(t.contains("bulk_modulus") ? "bulk_modulus" : "shear_modulus",
                  "is given together with 'young'/'poisson': give the elastic moduli as either young and poisson "
                  "or bulk_modulus and shear_modulus");
  }
  if (by_bulk) return {t.real("bulk_modulus", kModulus), t.real("shear_modulus", kModulus)};
  const double young = t.real("young", kModulus);
  return moduli_from_young_poisson(young, t.real("poisson", kPoisson));
}

fdm::MohrCoulombProperties read_mohr_coulomb(const ScenarioTable& t) {
  fdm::MohrCoulombProperties p;
  const fdm::ElasticProperties e = read_elastic_moduli(t);
  p.bulk_modulus = e.bulk_modulus;
  p.shear_modulus = e.shear_modulus;
  p.cohesion = t.real("cohesion", RealRange::closed(0.0, 1e10));
  // The engine's return needs N_phi = (1 + sin phi) / (1 - sin phi) finite: phi below 86 degrees.
  const double phi = t.real("friction_angle", 0.0, RealRange::closed_open(0.0, 85.0));
  p.friction_angle = radians(phi);
  p.dilation_angle = radians(t.real("dilation_angle", 0.0, RealRange::closed(0.0, phi)));
  p.tension_limit = t.real("tension_limit", 0.0, RealRange::closed(0.0, 1e10));
  return p;
}

void read_cam_clay(const ScenarioTable& t, MaterialParameters& m) {
  fdm::CamClayProperties& p = m.cam_clay;
  p.lambda = t.real("lambda", RealRange::open(0.0, 5.0));
  p.kappa = t.real("kappa", RealRange::open(0.0, p.lambda));
  p.critical_state_ratio = t.real("critical_state_ratio", RealRange::open(0.0, 3.0));
  p.poisson_ratio = t.real("poisson", kPoisson);
  p.minimum_mean_stress = t.real("minimum_mean_stress", 1.0, RealRange::positive());
  CamClayInitialState& s = m.cam_clay_state;
  s.overconsolidation_ratio = t.real("ocr", 1.0, RealRange::closed(1.0, 100.0));
  s.nc_line_volume = t.real("nc_line_volume", 0.0, RealRange::closed(0.0, 10.0));
  s.initial_void_ratio = t.real("initial_void_ratio", 0.0, RealRange::closed(0.0, 10.0));
  if (s.nc_line_volume == 0.0 && s.initial_void_ratio == 0.0) {
    throw t.error("initial_void_ratio", "is missing: Cam clay needs initial_void_ratio > 0 or nc_line_volume > 0");
  }
}

}  // namespace

std::string_view material_model_name(fdm::ConstitutiveModel model) {
  switch (model) {
    case fdm::ConstitutiveModel::elastic: return "elastic";
    case fdm::ConstitutiveModel::mohr_coulomb: return "mohr_coulomb";
    case fdm::ConstitutiveModel::modified_cam_clay: return kCamClayModel;
  }
  return "?";
}

fdm::ConstitutiveModel read_material_model(const ScenarioTable& table, std::string_view key,
                                           std::optional<fdm::ConstitutiveModel> default_model) {
  if (table.contains(key) && table.string(key, std::vector<std::string>{}) == kRenamedModel) {
    throw table.error(key, fmt::format("= \"{}\" is not a model name (did you mean \"{}\"? one spelling in "
                                       "standalone and coupled scenes)", kRenamedModel, kCamClayModel));
  }
  const std::string name =
      default_model ? table.string(key, material_model_name(*default_model), {"elastic", "mohr_coulomb", kCamClayModel})
                    : table.string(key, {"elastic", "mohr_coulomb", kCamClayModel});
  for (const auto model : {fdm::ConstitutiveModel::elastic, fdm::ConstitutiveModel::mohr_coulomb,
                           fdm::ConstitutiveModel::modified_cam_clay}) {
    if (name == material_model_name(model)) return model;
  }
  throw table.error(key, "names no model");  // not reached: the getter allows only the names above
}

MaterialParameters read_material_parameters(const ScenarioTable& table, fdm::ConstitutiveModel model) {
  refuse_renamed_keys(table);
  MaterialParameters m;
  m.model = model;
  switch (model) {
    case fdm::ConstitutiveModel::elastic: m.elastic = read_elastic_moduli(table); break;
    case fdm::ConstitutiveModel::mohr_coulomb: m.mohr_coulomb = read_mohr_coulomb(table); break;
    case fdm::ConstitutiveModel::modified_cam_clay: read_cam_clay(table, m); break;
  }
  m.pore_fluid_stiffness = table.real("pore_fluid_stiffness", 0.0, RealRange::closed(0.0, 1e12));
  return m;
}

}  // namespace demfdm::fdm_config
