#include "demfdm/common/stop_signal.hpp"

#include <csignal>

#include <gtest/gtest.h>

namespace demfdm {
namespace {

class StopSignalTest : public testing::Test {
 protected:
  void SetUp() override { clear_stop_request(); }
  void TearDown() override {
    restore_default_signal_handlers();
    clear_stop_request();
  }
};

TEST_F(StopSignalTest, SigintSetsTheFlag) {
  install_stop_signal_handlers();
  EXPECT_FALSE(stop_requested());
  std::raise(SIGINT);
  EXPECT_TRUE(stop_requested());
  EXPECT_EQ(stop_signal_number(), SIGINT);
}

TEST_F(StopSignalTest, SigtermSetsTheFlag) {
  install_stop_signal_handlers();
  std::raise(SIGTERM);
  EXPECT_TRUE(stop_requested());
  EXPECT_EQ(stop_signal_number(), SIGTERM);
}

TEST_F(StopSignalTest, ProgrammaticStopAndClear) {
  request_stop();
  EXPECT_TRUE(stop_requested());
  EXPECT_EQ(stop_signal_number(), -1);
  clear_stop_request();
  EXPECT_FALSE(stop_requested());
}

TEST_F(StopSignalTest, SecondCtrlCTerminates) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        install_stop_signal_handlers();
        std::raise(SIGINT);
        if (!stop_requested()) std::_Exit(3);
        std::raise(SIGINT);  // default action again: the process dies here
        std::_Exit(4);
      },
      testing::KilledBySignal(SIGINT), "");
}

TEST_F(StopSignalTest, ReinstallingArmsTheHandlerAgain) {
  install_stop_signal_handlers();
  std::raise(SIGINT);
  clear_stop_request();
  install_stop_signal_handlers();
  std::raise(SIGINT);  // would kill the test binary if the handler were not installed again
  EXPECT_TRUE(stop_requested());
}

}  // namespace
}  // namespace demfdm
