// The FDM side's one scenario reader (fdm_server/config): one keyword set per material model in standalone
// and coupled scenes, the refused spellings of earlier versions, and which tables the reader checks.
#include <gtest/gtest.h>

#include <algorithm>

#include <string>

#include "demfdm/common/scenario_error.hpp"
#include "demfdm/common/scenario_table.hpp"
#include "demfdm/fdm_config/fdm_scene.hpp"
#include "demfdm/fdm_config/unit_cell_scene.hpp"

namespace demfdm::fdm_config {
namespace {

// A standalone one-zone scene whose only material has the keys `material` (after model and density).
std::string standalone_scene(const std::string& material) {
  return R"([fdm]
[fdm.grid]
kind = "rectangular"
[[fdm.grid.x_blocks]]
start = 0.0
end = 1.0
zones = 1
[[fdm.grid.y_blocks]]
start = 0.0
end = 1.0
zones = 1
[[fdm.materials]]
density = 2000.0
)" + material + R"(
[fdm.initial_stress]
kind = "uniform"
sxx = -1.0e5
syy = -1.0e5
szz = -1.0e5
[[fdm.stages]]
name = "one"
cycles = 1
)";
}

// A unit-cell scene whose clay is `model` with the table [clay.<model>] holding `parameters`; `extra` is
// appended (more tables or keys), `clay_keys` go into [clay].
std::string unit_cell_scene(const std::string& model, const std::string& parameters, const std::string& extra = "",
                            const std::string& clay_keys = "") {
  return "[cell]\ncell_radius = 0.15\ncolumn_radius = 0.03\nconversion = \"cell_radius\"\nheight = 0.2\n[clay]\nmodel = \"" + model +
         "\"\nconsolidation_stress = 1.0e5\n" + clay_keys + "[clay." + model + "]\n" + parameters +
         "\n[loading]\ntarget_settlement = 0.001\nfooting_velocity = 0.05\n" + extra;
}

std::string error_of(auto&& read) {
  try {
    read();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(material_keys, young_and_poisson_give_the_same_moduli_in_both_scene_kinds) {
  const std::string keys = "young = 3.0e6\npoisson = 0.3\ncohesion = 1.0e4\nfriction_angle = 20.0";
  const auto cell = read_unit_cell_scene(ScenarioTable::from_string(unit_cell_scene("mohr_coulomb", keys), "cell.toml"));
  const auto standalone =
      read_fdm_scene(ScenarioTable::from_string(standalone_scene("model = \"mohr_coulomb\"\n" + keys), "alone.toml"));
  const auto& c = cell.clay.material.mohr_coulomb;
  const auto& a = standalone.model.mohr_coulomb_materials.at(0);
  EXPECT_EQ(c.bulk_modulus, a.bulk_modulus);
  EXPECT_EQ(c.shear_modulus, a.shear_modulus);
  EXPECT_EQ(c.friction_angle, a.friction_angle);
  // K = E / (3 (1 - 2 nu)) = 2.5 MPa, G = E / (2 (1 + nu)) = 1.154 MPa, so E = 9 K G / (3 K + G) is recovered.
  const double K = a.bulk_modulus, G = a.shear_modulus;
  EXPECT_NEAR(9.0 * K * G / (3.0 * K + G), 3.0e6, 1e-6);
  EXPECT_NEAR((3.0 * K - 2.0 * G) / (2.0 * (3.0 * K + G)), 0.3, 1e-12);
}

TEST(material_keys, bulk_and_shear_moduli_are_accepted_in_a_coupled_scene_too) {
  const auto cell = read_unit_cell_scene(
      ScenarioTable::from_string(unit_cell_scene("elastic", "bulk_modulus = 5.0e6\nshear_modulus = 1.5e6"), "c.toml"));
  EXPECT_EQ(cell.clay.material.model, fdm::ConstitutiveModel::elastic);
  EXPECT_EQ(cell.clay.material.elastic.bulk_modulus, 5.0e6);
  EXPECT_EQ(cell.clay.material.elastic.shear_modulus, 1.5e6);
}

TEST(material_keys, a_mixture_of_the_two_elastic_pairs_is_refused) {
  const std::string message = error_of([] {
    read_unit_cell_scene(ScenarioTable::from_string(
        unit_cell_scene("elastic", "young = 3.0e6\npoisson = 0.3\nshear_modulus = 1.5e6"), "mix.toml"));
  });
  EXPECT_NE(message.find("key 'clay.elastic.shear_modulus'"), std::string::npos) << message;
  EXPECT_NE(message.find("either young and poisson or bulk_modulus and shear_modulus"), std::string::npos) << message;
}

TEST(material_keys, cam_clay_keys_are_the_same_in_both_scene_kinds) {
  const std::string keys =
      "lambda = 0.2\nkappa = 0.04\ncritical_state_ratio = 0.9\npoisson = 0.3\nocr = 1.5\ninitial_void_ratio = 1.2\n"
      "pore_fluid_stiffness = 4.0e9";
  const auto cell = read_unit_cell_scene(
      ScenarioTable::from_string(unit_cell_scene("mcc", keys, "", "drainage = \"undrained\"\n"), "cell.toml"));
  const auto standalone =
      read_fdm_scene(ScenarioTable::from_string(standalone_scene("model = \"mcc\"\n" + keys), "alone.toml"));
  const auto& c = cell.clay.material;
  EXPECT_EQ(c.model, fdm::ConstitutiveModel::modified_cam_clay);
  EXPECT_EQ(c.cam_clay.poisson_ratio, standalone.model.cam_clay_materials.at(0).poisson_ratio);
  EXPECT_EQ(c.cam_clay_state.overconsolidation_ratio, 1.5);
  EXPECT_EQ(c.pore_fluid_stiffness, standalone.model.zones.pore_stiffness.at(0));
  // ocr = 1.5 on an isotropic p' = 100 kPa: p_c = 150 kPa in the standalone model.
  EXPECT_NEAR(standalone.model.zones.preconsolidation.at(0), 1.5e5, 1e-6);
}

TEST(material_keys, spellings_of_earlier_versions_are_refused_naming_the_accepted_key) {
  const std::string mcc = "lambda = 0.2\nkappa = 0.04\ncritical_state_ratio = 0.9\ninitial_void_ratio = 1.2\n";
  struct Case {
    std::string old_key, new_key;
  };
  for (const Case& c : {Case{"poisson_ratio", "poisson"}, Case{"overconsolidation_ratio", "ocr"},
                        Case{"pore_stiffness", "pore_fluid_stiffness"}}) {
    const std::string line = c.old_key + " = 0.3\n";
    const std::string in_cell = error_of([&] {
      read_unit_cell_scene(ScenarioTable::from_string(unit_cell_scene("mcc", mcc + "poisson = 0.3\n" + line), "c.toml"));
    });
    EXPECT_NE(in_cell.find("key 'clay.mcc." + c.old_key + "'"), std::string::npos) << in_cell;
    EXPECT_NE(in_cell.find("did you mean 'clay.mcc." + c.new_key + "'"), std::string::npos) << in_cell;
    const std::string standalone = error_of([&] {
      read_fdm_scene(ScenarioTable::from_string(standalone_scene("model = \"mcc\"\n" + mcc + line), "a.toml"));
    });
    EXPECT_NE(standalone.find("key 'fdm.materials[0]." + c.old_key + "'"), std::string::npos) << standalone;
    EXPECT_NE(standalone.find("did you mean 'fdm.materials[0]." + c.new_key + "'"), std::string::npos) << standalone;
  }
  const std::string model = error_of([&] {
    read_fdm_scene(ScenarioTable::from_string(standalone_scene("model = \"modified_cam_clay\"\n" + mcc), "a.toml"));
  });
  EXPECT_NE(model.find("key 'fdm.materials[0].model' = \"modified_cam_clay\""), std::string::npos) << model;
  EXPECT_NE(model.find("did you mean \"mcc\""), std::string::npos) << model;
}

TEST(material_keys, the_reader_refuses_unknown_keys_of_its_own_table_only) {
  const std::string mc = "young = 3.0e6\npoisson = 0.3\ncohesion = 5.0e4";
  // [clay] is the FDM side's: a typo there is refused.
  const std::string typo = error_of([&] {
    read_unit_cell_scene(ScenarioTable::from_string(unit_cell_scene("mohr_coulomb", mc + "\ncohesoin = 1.0"), "t.toml"));
  });
  EXPECT_NE(typo.find("unknown key 'clay.mohr_coulomb.cohesoin'"), std::string::npos) << typo;
  // [loading] is the FDM side's too (the DEM side reads none of it in a run): a typo there is named; another
  // side's table is left alone.
  const std::string loading = error_of([&] {
    read_unit_cell_scene(ScenarioTable::from_string(
        unit_cell_scene("mohr_coulomb", mc, "ramp_setlement = 0.001\n[dem]\nanything = 1\n"), "t.toml"));
  });
  EXPECT_NE(loading.find("unknown key 'loading.ramp_setlement'"), std::string::npos) << loading;
  EXPECT_NO_THROW(read_unit_cell_scene(
      ScenarioTable::from_string(unit_cell_scene("mohr_coulomb", mc, "[dem]\nanything = 1\n"), "t.toml")));
  // A key it reads is checked against its range as well.
  const std::string range = error_of([&] {
    read_unit_cell_scene(ScenarioTable::from_string(unit_cell_scene("mohr_coulomb", mc, "[coupling]\nmode = \"x\"\n"),
                                                    "t.toml"));
  });
  EXPECT_NE(range.find("key 'coupling.mode'"), std::string::npos) << range;
  const auto owned = unit_cell_owned_tables();
  ASSERT_EQ(owned.size(), 5u);
  for (const std::string_view table : {"clay", "cell", "column", "loading", "coupling"}) {
    EXPECT_NE(std::find(owned.begin(), owned.end(), table), owned.end()) << table;
  }
}

// [column] (column_settings.hpp): the stated friction angle of a DEM column, or a continuum column's material.
TEST(material_keys, the_column_table_states_an_angle_or_a_continuum_and_refuses_the_rest) {
  const std::string mc = "young = 3.0e6\npoisson = 0.3\ncohesion = 3.0e4";  // k0 = 0.6 inside it at 100 kPa
  const auto read = [&](const std::string& column) {
    return read_unit_cell_scene(ScenarioTable::from_string(unit_cell_scene("mohr_coulomb", mc, column), "t.toml"));
  };
  EXPECT_FALSE(read("").column.states_friction_angle());  // no table: a DEM column, no band
  const auto dem = read("[column]\nfriction_angle = 42.1\n");
  EXPECT_FALSE(dem.column.is_continuum());
  EXPECT_DOUBLE_EQ(dem.column.friction_angle_deg, 42.1);
  const std::string continuum_table = "[column.continuum]\nyoung = 1.74e8\npoisson = 0.3\nfriction_angle = 42.1\n"
                                      "dilation_angle = 23.84\ncohesion = 0.0\ndensity = 2173.0\n";
  const auto continuum = read("[column]\nmodel = \"continuum\"\n" + continuum_table);
  EXPECT_TRUE(continuum.column.is_continuum());
  EXPECT_NEAR(continuum.column.friction_angle_deg, 42.1, 1e-12);
  EXPECT_DOUBLE_EQ(continuum.column.continuum_density, 2173.0);
  // The coupling check's stand-in DEM side (tests/continuum_column) reads its own [column.elastic].
  const auto stand_in = read("[column]\nmodel = \"elastic_continuum\"\n[column.elastic]\nyoung = 3.0e7\n");
  EXPECT_EQ(stand_in.column.model, ColumnModel::elastic_continuum);
  EXPECT_FALSE(stand_in.column.states_friction_angle());
  struct Refused {
    std::string column, names;
  };
  for (const Refused& r : std::vector<Refused>{
           {"[column]\nfriction_angle = 95.0\n", "key 'column.friction_angle' = 95"},
           {"[column]\nfriction_anlge = 42.0\n", "unknown key 'column.friction_anlge'"},
           {"[column]\nmodel = \"clumps\"\n", "key 'column.model'"},
           {"[column]\nmodel = \"elastic_continuum\"\nfriction_angle = 40.0\n", "key 'column.friction_angle'"},
           {"[column]\nmodel = \"continuum\"\n", "column.continuum"},
           {"[column]\nmodel = \"continuum\"\nfriction_angle = 42.0\n" + continuum_table, "column.friction_angle"},
           {"[column]\nmodel = \"continuum\"\n" + continuum_table + "pore_fluid_stiffness = 1.0e6\n",
            "column.continuum.pore_fluid_stiffness"},
           {"[column]\nmodel = \"continuum\"\n" + continuum_table + "tension = 1.0\n",
            "unknown key 'column.continuum.tension'"}}) {
    const std::string e = error_of([&] { read(r.column); });
    EXPECT_NE(e.find(r.names), std::string::npos) << r.column << " -> " << e;
  }
  // A continuum column needs a column.
  const std::string untreated = error_of([&] {
    read_unit_cell_scene(ScenarioTable::from_string(
        "[cell]\ncell_radius = 0.15\ncolumn_radius = 0.03\nconversion = \"cell_radius\"\nheight = 0.2\ncolumn_length = 0.0\n[clay]\n"
        "model = \"mohr_coulomb\"\n[clay.mohr_coulomb]\n" + mc +
            "\n[loading]\ntarget_settlement = 0.001\nfooting_velocity = 0.05\n[column]\nmodel = \"continuum\"\n" +
            continuum_table, "t.toml"));
  });
  EXPECT_NE(untreated.find("key 'column.model'"), std::string::npos) << untreated;
  EXPECT_NE(untreated.find("cell.column_length > 0"), std::string::npos) << untreated;
}

}  // namespace
}  // namespace demfdm::fdm_config
