#include "runtime/stop_signals.h"

#include <signal.h>

#include <gtest/gtest.h>

#include "runtime/simulator.h"
#include "test_networks_support.h"

namespace ganglion::runtime {
namespace {

class StopSignals : public ::testing::Test {
 protected:
  void SetUp() override {
    install_stop_signals();
    reset_stop_signal_for_testing();
  }
  void TearDown() override { reset_stop_signal_for_testing(); }
};

TEST_F(StopSignals, ASignalIsRecordedAndTheRunStopsAfterTheTickInProgress) {
  Network network = ganglion::testing::make_recurrent_network(5);
  Simulator simulator(network);
  stop_at_tick_boundary(simulator);
  EXPECT_EQ(simulator.run(5).ticks_run, 5);
  ASSERT_EQ(raise(SIGTERM), 0);
  EXPECT_EQ(stop_signal(), SIGTERM);
  const RunResult result = simulator.run(100);
  EXPECT_EQ(result.ticks_run, 1);
  EXPECT_TRUE(result.stopped_by_hook);
  EXPECT_EQ(simulator.tick(), 6);
}

TEST_F(StopSignals, ASignalHasItsNameAndTheShellsExitCode) {
  ASSERT_EQ(raise(SIGINT), 0);
  // (a second one here would end the test program: see the death test)
  EXPECT_EQ(stop_signal(), SIGINT);
  EXPECT_EQ(signal_exit_code(stop_signal()), 130);
  EXPECT_EQ(signal_exit_code(SIGTERM), 143);
  EXPECT_EQ(signal_name(SIGINT), "SIGINT");
  EXPECT_EQ(signal_name(SIGTERM), "SIGTERM");
}

TEST(StopSignalsDeathTest, ASecondSignalEndsTheProgramAtOnce) {
  GTEST_FLAG_SET(death_test_style, GANGLION_DEATH_TEST_STYLE);
  EXPECT_EXIT(
      {
        install_stop_signals();
        raise(SIGINT);
        raise(SIGTERM);
        _exit(0);  // not reached
      },
      ::testing::KilledBySignal(SIGTERM), "");
}

}  // namespace
}  // namespace ganglion::runtime
