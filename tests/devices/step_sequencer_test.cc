#include "devices/step_sequencer.h"

#include <map>

#include <boost/asio/io_context.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "devices/pca9685_model.h"
#include "devices_test_support.h"

namespace ganglion::devices {
namespace {

using namespace std::chrono_literals;
using runtime::Event;
using runtime::EventKind;
using testing::DelayRecorder;
using testing::drain_all;
using testing::SimulatedClock;
using testing::SimulatedTimer;

class StepSequencerTest : public ::testing::Test {
 protected:
  StepSequencerTest() {
    bus.attach(0x40, model);
    SimulatedClock::reset();
  }
  void activate() {
    ASSERT_TRUE(servos.activate().ok());
    bus.clear_transfers();
  }
  std::array<int, 14> pulses() const {
    std::array<int, 14> out{};
    for (int channel = 0; channel < 14; ++channel) out[channel] = model.channel(channel).high_counts();
    return out;
  }

  boost::asio::io_context io;
  runtime::Ingress ingress;
  InProcessI2cBus bus;
  Pca9685Model model;
  DelayRecorder delays{bus};
  Pca9685 pwm{bus, {}, delays.delay()};
  EventPort port{ingress, "servos"};
  ServoArray servos{pwm, default_raspclaws_calibration(), port};
};

// After a step of the odd tripod {1,3,5}: right_I 6/7, right_III 10/11, left_II 2/3 stand forward with
// the leg down; the even tripod right_II 8/9, left_III 4/5, left_I 0/1 stands back. Right servos are
// mirrored (direction -1).
constexpr std::array<int, 14> kAfterOddStep{265, 300, 335, 300, 265, 300, 265, 300, 335, 300, 265, 300, 300, 300};
constexpr std::array<int, 14> kAfterEvenStep{335, 300, 265, 300, 335, 300, 335, 300, 265, 300, 335, 300, 300, 300};

TEST_F(StepSequencerTest, StepPostsMovementDoneAfterTheSequenceAndLeavesExactFinalPulses) {
  activate();
  StepParameters parameters;
  parameters.timing = {1ms, 1ms};
  StepSequencer<> stepper(io.get_executor(), servos, parameters);  // the real steady_timer
  ASSERT_TRUE(stepper.start_step(leg_set({1, 3, 5})));
  EXPECT_TRUE(stepper.busy());
  EXPECT_TRUE(drain_all(ingress).empty());  // nothing is done before the timers ran
  io.run();

  const std::vector<Event> events = drain_all(ingress);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, EventKind::kMovementDone);
  EXPECT_EQ(events[0].source, port.source());
  EXPECT_EQ(events[0].code, 0);
  EXPECT_EQ(events[0].value[0], 0b010101);  // legs 1, 3, 5
  EXPECT_EQ(events[0].value[1], 3);
  EXPECT_EQ(pulses(), kAfterOddStep);
  EXPECT_FALSE(stepper.busy());
  EXPECT_EQ(stepper.steps_completed(), 1u);
}

TEST_F(StepSequencerTest, PhasesRunInOrderLiftThenSwingThenLower) {
  activate();
  StepSequencer<SimulatedTimer> stepper(io.get_executor(), servos);
  ASSERT_TRUE(stepper.start_step(leg_set({1, 3, 5})));
  io.run();

  // Replay the channel writes and check each phase finished before the next began.
  std::map<int, int> pulse;
  for (int channel = 0; channel < 14; ++channel) pulse[channel] = 300;
  const int swing_lifts[] = {7, 11, 3};
  const int full_lift[] = {210, 210, 390};
  const int swing_channels[] = {6, 10, 2, 8, 4, 0};
  const int final_swing[] = {265, 265, 335, 335, 265, 265};
  bool lifted = false, swung = false;
  for (const I2cTransfer& t : bus.transfers()) {
    ASSERT_EQ(t.written.size(), 5u);
    const int channel = (t.written[0] - 0x06) / 4;
    const int counts = t.written[3] | (t.written[4] << 8);
    const bool is_swing = channel % 2 == 0;
    if (is_swing) {
      EXPECT_TRUE(lifted) << "a swing servo moved before the swing legs were up";
      EXPECT_FALSE(swung) << "a swing servo moved after the swing phase";
    } else if (lifted && std::abs(counts - 300) < std::abs(pulse[channel] - 300)) {
      EXPECT_TRUE(swung) << "a leg came down before the swing finished";
    }
    pulse[channel] = counts;
    lifted = lifted || (pulse[7] == full_lift[0] && pulse[11] == full_lift[1] && pulse[3] == full_lift[2]);
    bool all_swung = true;
    for (int i = 0; i < 6; ++i) all_swung = all_swung && pulse[swing_channels[i]] == final_swing[i];
    swung = swung || all_swung;
    for (int lift : swing_lifts) EXPECT_LE(std::abs(pulse[lift] - 300), 90);
  }
  EXPECT_TRUE(lifted);
  EXPECT_TRUE(swung);
  EXPECT_EQ(pulses(), kAfterOddStep);
}

TEST_F(StepSequencerTest, TimingComesFromStepTimingOnTheSimulatedClock) {
  activate();
  StepSequencer<SimulatedTimer> stepper(io.get_executor(), servos);  // 20 ms updates, 40 ms settle, slew 6
  SimulatedClock::duration done_at{};
  ingress.set_waker([&](const Event&) { done_at = SimulatedClock::now().time_since_epoch(); });
  ASSERT_TRUE(stepper.start_step(leg_set({2, 4, 6})));
  io.run();
  // lift 90 counts: 15 updates at 0..280 ms, settle to 320; swing 35 counts: 6 updates at 320..420,
  // settle to 460; lower: 15 updates at 460..740, settle to 780.
  EXPECT_EQ(done_at, 780ms);
  EXPECT_EQ(pulses(), kAfterEvenStep);
}

TEST_F(StepSequencerTest, AlternatingTripodsMoveEachLegBetweenForwardAndBack) {
  activate();
  StepSequencer<SimulatedTimer> stepper(io.get_executor(), servos);
  ASSERT_TRUE(stepper.start_step(leg_set({1, 3, 5})));
  io.run();
  EXPECT_EQ(pulses(), kAfterOddStep);
  io.restart();
  ASSERT_TRUE(stepper.start_step(leg_set({2, 4, 6})));
  io.run();
  EXPECT_EQ(pulses(), kAfterEvenStep);
  const std::vector<Event> events = drain_all(ingress);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].code, 0);
  EXPECT_EQ(events[1].code, 1);
  EXPECT_EQ(events[1].value[0], 0b101010);
}

TEST_F(StepSequencerTest, AStepWithACompletionCallsItInsteadOfPosting) {
  activate();
  StepSequencer<SimulatedTimer> stepper(io.get_executor(), servos);
  std::vector<FaultCode> completions;
  ASSERT_TRUE(stepper.start_step(leg_set({1, 3, 5}), [&](const DeviceStatus& status) {
    completions.push_back(status.fault);
  }));
  io.run();
  EXPECT_THAT(completions, ::testing::ElementsAre(FaultCode::kNone));
  EXPECT_TRUE(drain_all(ingress).empty());
  EXPECT_EQ(pulses(), kAfterOddStep);
  EXPECT_EQ(stepper.steps_completed(), 1u);

  io.restart();
  bus.inject(0x40, I2cFault{I2cFaultKind::kNack, I2cFault::kUntilCleared});
  ASSERT_TRUE(stepper.start_step(leg_set({2, 4, 6}), [&](const DeviceStatus& status) {
    completions.push_back(status.fault);
  }));
  io.run();
  EXPECT_THAT(completions, ::testing::ElementsAre(FaultCode::kNone, FaultCode::kBusNack));
  EXPECT_EQ(stepper.steps_completed(), 1u);
}

TEST_F(StepSequencerTest, AStepWithNoSwingLegsOnlyPushesBack) {
  activate();
  StepSequencer<SimulatedTimer> stepper(io.get_executor(), servos);
  ASSERT_TRUE(stepper.start_step(LegSet{}));
  io.run();
  for (const I2cTransfer& t : bus.transfers()) EXPECT_EQ((t.written[0] - 0x06) / 4 % 2, 0) << "a lift servo moved";
  constexpr std::array<int, 14> kAllBack{265, 300, 265, 300, 265, 300, 335, 300, 335, 300, 335, 300, 300, 300};
  EXPECT_EQ(pulses(), kAllBack);
  const std::vector<Event> events = drain_all(ingress);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].value[1], 0);
}

TEST_F(StepSequencerTest, AStepWhileOneIsRunningIsRefused) {
  activate();
  StepSequencer<SimulatedTimer> stepper(io.get_executor(), servos);
  ASSERT_TRUE(stepper.start_step(leg_set({1, 3, 5})));
  EXPECT_FALSE(stepper.start_step(leg_set({2, 4, 6})));
  io.run();
  EXPECT_EQ(drain_all(ingress).size(), 1u);
  EXPECT_EQ(pulses(), kAfterOddStep);
}

TEST_F(StepSequencerTest, AFailedWriteStopsTheStepWithAFaultAndNoMovementDone) {
  activate();
  StepSequencer<SimulatedTimer> stepper(io.get_executor(), servos);
  bus.inject(0x40, I2cFault{I2cFaultKind::kTimeout, I2cFault::kUntilCleared});
  EXPECT_TRUE(stepper.start_step(leg_set({1, 3, 5})));
  io.run();
  EXPECT_FALSE(stepper.busy());
  const std::vector<Event> events = drain_all(ingress);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, EventKind::kFault);
  EXPECT_EQ(events[0].code, static_cast<std::int64_t>(FaultCode::kBusTimeout));
  EXPECT_EQ(stepper.steps_completed(), 0u);
}

TEST_F(StepSequencerTest, SafeStanceMovesEveryServoToCentreThenCompletes) {
  activate();
  StepSequencer<SimulatedTimer> stepper(io.get_executor(), servos);
  ASSERT_TRUE(stepper.start_step(leg_set({1, 3, 5})));
  io.run();
  io.restart();
  std::optional<DeviceStatus> completed;
  ASSERT_TRUE(stepper.start_safe_stance([&](const DeviceStatus& status) { completed = status; }));
  io.run();
  ASSERT_TRUE(completed.has_value());
  EXPECT_TRUE(completed->ok());
  for (int pulse : pulses()) EXPECT_EQ(pulse, 300);
  EXPECT_EQ(drain_all(ingress).size(), 1u);  // only the step's kMovementDone
}

TEST_F(StepSequencerTest, CancelStopsWhereItIsWithoutAnEvent) {
  activate();
  StepSequencer<SimulatedTimer> stepper(io.get_executor(), servos);
  ASSERT_TRUE(stepper.start_step(leg_set({1, 3, 5})));  // the first update runs at once
  stepper.cancel();
  io.run();
  EXPECT_FALSE(stepper.busy());
  EXPECT_TRUE(drain_all(ingress).empty());
  EXPECT_EQ(model.channel(3).high_counts(), 306);  // left_II lift: one slew step (6 counts) up
  EXPECT_EQ(model.channel(7).high_counts(), 294);  // right_I lift (mirrored)
}

TEST_F(StepSequencerTest, ParametersAreValidated) {
  StepParameters no_lift;
  no_lift.lift_counts = 0;
  EXPECT_THROW(StepSequencer<>(io.get_executor(), servos, no_lift), ConfigError);
  StepParameters no_period;
  no_period.timing.update_period = 0ms;
  EXPECT_THROW(StepSequencer<>(io.get_executor(), servos, no_period), ConfigError);
}

}  // namespace
}  // namespace ganglion::devices
