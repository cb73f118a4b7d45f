#pragma once

namespace demfdm {

// Conversion of the axisymmetric stone-column unit cell (cell radius R, column radius r_c) into the equivalent
// plane-strain unit cell (cell half-width B, column half-width b_c) used by the 2D coupled model.
//
// Geometry (Hird, Pyrah & Russell 1992, Geotechnique 42(3); Indraratna & Redana 2000, Can. Geotech. J. 37):
// the plane-strain cell keeps the area replacement ratio of the axisymmetric one,
//     a_s = r_c^2 / R^2 = b_c / B,
// with B = R unless another width is chosen. Tan, Tjahyono & Oo (2008, J. Geotech. Geoenviron. Eng. 134(2))
// recommend this equal-area-ratio column width for elasto-plastic analyses. With the equal-area-ratio
// conversion the material parameters of column and soil are used unchanged: the composite stiffness of the
// cell follows from the geometry (tests/support, exact_unit_cell.hpp, has the linear-elastic closed form).
//
// Every function throws std::invalid_argument for non-finite, non-positive or inconsistent input
// (column not narrower than the cell).

struct AxisymmetricUnitCell {
  double cell_radius = 0.0;    // R (m)
  double column_radius = 0.0;  // r_c (m)
};

struct PlaneStrainUnitCell {
  double cell_half_width = 0.0;    // B (m)
  double column_half_width = 0.0;  // b_c (m)
};

// a_s = r_c^2 / R^2.
double area_replacement_ratio(const AxisymmetricUnitCell& cell);
// a_s = b_c / B.
double area_replacement_ratio(const PlaneStrainUnitCell& cell);

// B = R, b_c = a_s B = r_c^2 / R.
PlaneStrainUnitCell equal_area_ratio_plane_strain_cell(const AxisymmetricUnitCell& cell);
// Same a_s with a chosen half-width B: b_c = a_s B.
PlaneStrainUnitCell equal_area_ratio_plane_strain_cell(const AxisymmetricUnitCell& cell, double cell_half_width);
// The conversion that keeps the column's real width (Tan, Tjahyono & Oo 2008 discuss it beside B = R): b_c = r_c
// and B = r_c / a_s = R^2 / r_c, the same a_s. The exact elastic plane-strain unit cell depends on a_s alone, so
// the composite stiffness is that of the B = R cell; the column keeps as many grains across as the laboratory's.
PlaneStrainUnitCell column_width_plane_strain_cell(const AxisymmetricUnitCell& cell);
// Inverse: the axisymmetric cell of radius R with the same a_s, r_c = R sqrt(b_c / B).
AxisymmetricUnitCell equal_area_ratio_axisymmetric_cell(const PlaneStrainUnitCell& cell, double cell_radius);

// Permeability matching for consolidation only (not used by the undrained analysis): the ratio k_pl / k_ax
// of the plane-strain soil permeability to the axisymmetric one that gives the same average degree of
// consolidation by radial flow to a column of radius r_w = r_c, without smear, after Hird et al. (1992):
//     k_pl / k_ax = 2 B^2 / (3 R^2 [ln(R / r_w) - 3/4])
// which for B = R is Indraratna & Redana's (2000) k_hp / k_h = 0.67 / (ln n - 0.75), n = R / r_w.
// The drain-theory approximation ln n - 3/4 needs n > e^(3/4) (about 2.12); smaller n is rejected. (The
// exact Barron form F(n) = n^2 / (n^2 - 1) ln n - (3 n^2 - 1) / (4 n^2), quoted by Tan et al. 2008, is about
// 3 % larger at n = 7.5; Hird et al. and Indraratna & Redana use the approximation, and so does this function.)
double hird_plane_strain_permeability_ratio(const AxisymmetricUnitCell& cell, double cell_half_width);

}  // namespace demfdm
