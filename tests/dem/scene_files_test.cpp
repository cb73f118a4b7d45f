// The shipped DEM scenes (scenarios/dem_*.toml) run end to end and give plausible results.
#include <filesystem>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "demfdm/common/h5_file.hpp"
#include "demfdm/dem_server/run_standalone.hpp"

namespace demfdm::dem_server {
namespace {

namespace fs = std::filesystem;

class SceneFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = fs::temp_directory_path() / ("dem_scene_test_" + std::to_string(rd()));
  }
  void TearDown() override { fs::remove_all(dir_); }
  H5File run(const std::string& name) {
    StandaloneOptions o{std::string(DEMFDM_SCENARIO_DIR) + "/" + name, dir_.string(), true, {}};
    EXPECT_TRUE(run_standalone(o));
    return H5File::open_read_only((dir_ / "dem.h5").string());
  }
  fs::path dir_;
};

// Dense disk assembly, mu = 0.5, no rolling resistance: a plausibility band, not an exact answer. Disks roll
// freely, so their peak friction angle stays well below that of real gravel; the dense sample must dilate.
TEST_F(SceneFile, BiaxialGivesPlausibleFrictionAndDilatancy) {
  H5File f = run("dem_biaxial.toml");
  const double phi = f.read_real_attribute("/results", "peak_friction_angle_deg");
  const double psi = f.read_real_attribute("/results", "dilatancy_angle_deg");
  EXPECT_GT(phi, 15.0);
  EXPECT_LT(phi, 35.0);
  EXPECT_GT(psi, 0.0);
  EXPECT_LT(psi, phi);
}

TEST_F(SceneFile, ColumnInBoxIsBuiltAndCarriesThePlate) {
  H5File f = run("dem_column_in_box.toml");
  EXPECT_GT(f.read_real_attribute("/results", "ball_count"), 300.0);
  EXPECT_NEAR(f.read_real_attribute("/results", "settlement"), 0.03, 1e-4);
  EXPECT_GT(f.read_real_attribute("/results", "plate_stress"), 1e4);
  const double top = f.read_real_attribute("/results", "column_top");
  EXPECT_GT(top, 0.3);
  EXPECT_LT(top, 0.5);
}

}  // namespace
}  // namespace demfdm::dem_server
