#include "demfdm/unit_cell/plane_strain_conversion.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace demfdm {

namespace {

void check_length(const char* name, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw std::invalid_argument(fmt::format("unit cell {} = {} not allowed; need a finite value > 0", name, value));
  }
}

void check_cell(const AxisymmetricUnitCell& cell) {
  check_length("radius R", cell.cell_radius);
  check_length("column radius r_c", cell.column_radius);
  if (!(cell.column_radius < cell.cell_radius)) {
    throw std::invalid_argument(fmt::format("unit cell column radius r_c = {} not allowed; need r_c < R = {}",
                                            cell.column_radius, cell.cell_radius));
  }
}

void check_cell(const PlaneStrainUnitCell& cell) {
  check_length("half-width B", cell.cell_half_width);
  check_length("column half-width b_c", cell.column_half_width);
  if (!(cell.column_half_width < cell.cell_half_width)) {
    throw std::invalid_argument(fmt::format("unit cell column half-width b_c = {} not allowed; need b_c < B = {}",
                                            cell.column_half_width, cell.cell_half_width));
  }
}

}  // namespace

double area_replacement_ratio(const AxisymmetricUnitCell& cell) {
  check_cell(cell);
  const double ratio = cell.column_radius / cell.cell_radius;
  return ratio * ratio;
}

double area_replacement_ratio(const PlaneStrainUnitCell& cell) {
  check_cell(cell);
  return cell.column_half_width / cell.cell_half_width;
}

PlaneStrainUnitCell equal_area_ratio_plane_strain_cell(const AxisymmetricUnitCell& cell) {
  return equal_area_ratio_plane_strain_cell(cell, cell.cell_radius);
}

PlaneStrainUnitCell equal_area_ratio_plane_strain_cell(const AxisymmetricUnitCell& cell, double cell_half_width) {
  // Hird et al. (1992), Indraratna & Redana (2000), Tan et al. (2008): b_c / B = r_c^2 / R^2.
  const double a_s = area_replacement_ratio(cell);
  check_length("half-width B", cell_half_width);
  return {cell_half_width, a_s * cell_half_width};
}

PlaneStrainUnitCell column_width_plane_strain_cell(const AxisymmetricUnitCell& cell) {
  // b_c = r_c, B = b_c / a_s = R^2 / r_c (computed as R (R / r_c) to keep R = r_c n exact for whole n).
  check_cell(cell);
  return {cell.cell_radius * (cell.cell_radius / cell.column_radius), cell.column_radius};
}

AxisymmetricUnitCell equal_area_ratio_axisymmetric_cell(const PlaneStrainUnitCell& cell, double cell_radius) {
  const double a_s = area_replacement_ratio(cell);
  check_length("radius R", cell_radius);
  return {cell_radius, cell_radius * std::sqrt(a_s)};
}

double hird_plane_strain_permeability_ratio(const AxisymmetricUnitCell& cell, double cell_half_width) {
  check_cell(cell);
  check_length("half-width B", cell_half_width);
  // Hird, Pyrah & Russell (1992): k_pl / k_ax = 2 B^2 / (3 R^2 [ln(R / r_w) - 3/4]), no smear.
  const double n = cell.cell_radius / cell.column_radius;
  const double log_term = std::log(n) - 0.75;
  if (!(log_term > 0.0)) {
    throw std::invalid_argument(fmt::format(
        "permeability matching needs R / r_c > exp(3/4) = 2.117; got R / r_c = {} (R = {}, r_c = {})", n,
        cell.cell_radius, cell.column_radius));
  }
  const double b_over_r = cell_half_width / cell.cell_radius;
  return 2.0 * b_over_r * b_over_r / (3.0 * log_term);
}

}  // namespace demfdm
