#include "demfdm/unit_cell/plane_strain_conversion.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace demfdm {
namespace {

// Sivakumar et al. (2004) unit cell: 300 mm diameter cell, columns of 40 mm and 60 mm diameter.
constexpr double kSivakumarCellRadius = 0.15;

TEST(PlaneStrainConversion, SivakumarCellAreaRatios) {
  const AxisymmetricUnitCell narrow{kSivakumarCellRadius, 0.02};
  const AxisymmetricUnitCell wide{kSivakumarCellRadius, 0.03};
  EXPECT_NEAR(area_replacement_ratio(narrow), 0.017778, 1e-6);  // (0.02 / 0.15)^2 = 4 / 225
  EXPECT_NEAR(area_replacement_ratio(wide), 0.04, 1e-15);       // (0.03 / 0.15)^2
  const PlaneStrainUnitCell narrow_ps = equal_area_ratio_plane_strain_cell(narrow);
  EXPECT_EQ(narrow_ps.cell_half_width, kSivakumarCellRadius);                // B = R
  EXPECT_NEAR(narrow_ps.column_half_width, 0.02 * 0.02 / 0.15, 1e-15);       // b_c = r_c^2 / R = 2.667 mm
  const PlaneStrainUnitCell wide_ps = equal_area_ratio_plane_strain_cell(wide);
  EXPECT_NEAR(wide_ps.column_half_width, 0.006, 1e-15);
  EXPECT_NEAR(area_replacement_ratio(wide_ps), 0.04, 1e-15);
}

TEST(PlaneStrainConversion, ColumnWidthCellKeepsRcAndTheAreaRatio) {
  for (const double r_c : {0.02, 0.03, 0.05}) {
    const AxisymmetricUnitCell cell{kSivakumarCellRadius, r_c};
    const PlaneStrainUnitCell ps = column_width_plane_strain_cell(cell);
    EXPECT_EQ(ps.column_half_width, r_c);
    EXPECT_NEAR(ps.cell_half_width, kSivakumarCellRadius * kSivakumarCellRadius / r_c, 1e-15);
    EXPECT_NEAR(area_replacement_ratio(ps), area_replacement_ratio(cell), 1e-15);
  }
  EXPECT_THROW(column_width_plane_strain_cell({0.15, 0.15}), std::invalid_argument);
}

TEST(PlaneStrainConversion, AreaRatioPreservedForAnyWidth) {
  for (const double r_c : {0.01, 0.05, 0.1, 0.149}) {
    const AxisymmetricUnitCell cell{0.15, r_c};
    for (const double b : {0.05, 0.15, 1.0}) {
      const PlaneStrainUnitCell ps = equal_area_ratio_plane_strain_cell(cell, b);
      EXPECT_NEAR(area_replacement_ratio(ps), area_replacement_ratio(cell), 1e-14) << r_c << " " << b;
      EXPECT_EQ(ps.cell_half_width, b);
    }
  }
}

TEST(PlaneStrainConversion, RoundTripReturnsTheOriginalCell) {
  const AxisymmetricUnitCell cell{0.75, 0.2};
  const PlaneStrainUnitCell ps = equal_area_ratio_plane_strain_cell(cell);
  const AxisymmetricUnitCell back = equal_area_ratio_axisymmetric_cell(ps, cell.cell_radius);
  EXPECT_NEAR(back.cell_radius, cell.cell_radius, 1e-15);
  EXPECT_NEAR(back.column_radius, cell.column_radius, 1e-15);
  const PlaneStrainUnitCell again = equal_area_ratio_plane_strain_cell(back);
  EXPECT_NEAR(again.column_half_width, ps.column_half_width, 1e-15);
}

TEST(PlaneStrainConversion, HirdPermeabilityMatchingAgreesWithIndraratnaRedana) {
  // With B = R, Hird et al. reduce to k_hp / k_h = (2/3) / (ln n - 3/4), quoted by Indraratna & Redana
  // (2000) with 2/3 rounded to 0.67.
  for (const double r_c : {0.02, 0.03, 0.05}) {
    const AxisymmetricUnitCell cell{kSivakumarCellRadius, r_c};
    const double n = kSivakumarCellRadius / r_c;
    const double ratio = hird_plane_strain_permeability_ratio(cell, kSivakumarCellRadius);
    EXPECT_NEAR(ratio, 2.0 / (3.0 * (std::log(n) - 0.75)), 1e-14);
    EXPECT_NEAR(ratio, 0.67 / (std::log(n) - 0.75), 0.006 * ratio);
  }
  // n = 7.5 (Sivakumar, 40 mm column): 2 / (3 (ln 7.5 - 0.75)) = 0.5270.
  EXPECT_NEAR(hird_plane_strain_permeability_ratio({0.15, 0.02}, 0.15), 0.52704, 1e-5);
}

TEST(PlaneStrainConversion, PermeabilityRatioScalesWithWidthSquared) {
  const AxisymmetricUnitCell cell{1.0, 0.1};
  const double at_r = hird_plane_strain_permeability_ratio(cell, 1.0);
  EXPECT_NEAR(hird_plane_strain_permeability_ratio(cell, 2.0), 4.0 * at_r, 1e-14);
  EXPECT_NEAR(hird_plane_strain_permeability_ratio(cell, 0.5), 0.25 * at_r, 1e-15);
}

TEST(PlaneStrainConversion, BadInputIsRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(area_replacement_ratio(AxisymmetricUnitCell{0.15, 0.15}), std::invalid_argument);  // r_c = R
  EXPECT_THROW(area_replacement_ratio(AxisymmetricUnitCell{0.15, 0.2}), std::invalid_argument);
  EXPECT_THROW(area_replacement_ratio(AxisymmetricUnitCell{0.15, 0.0}), std::invalid_argument);
  EXPECT_THROW(area_replacement_ratio(AxisymmetricUnitCell{-0.15, 0.02}), std::invalid_argument);
  EXPECT_THROW(area_replacement_ratio(AxisymmetricUnitCell{nan, 0.02}), std::invalid_argument);
  EXPECT_THROW(area_replacement_ratio(AxisymmetricUnitCell{inf, 0.02}), std::invalid_argument);
  EXPECT_THROW(area_replacement_ratio(PlaneStrainUnitCell{0.1, 0.1}), std::invalid_argument);
  EXPECT_THROW(equal_area_ratio_plane_strain_cell({0.15, 0.02}, 0.0), std::invalid_argument);
  EXPECT_THROW(equal_area_ratio_plane_strain_cell({0.15, 0.02}, nan), std::invalid_argument);
  EXPECT_THROW(equal_area_ratio_axisymmetric_cell({0.15, 0.02}, -1.0), std::invalid_argument);
  // n = R / r_c = 2 < e^0.75: the drain formula has no meaning there.
  EXPECT_THROW(hird_plane_strain_permeability_ratio({0.1, 0.05}, 0.1), std::invalid_argument);
  try {
    area_replacement_ratio(AxisymmetricUnitCell{0.15, 0.2});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("r_c = 0.2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace demfdm
