#include "devices/imu_sampler.h"

#include <boost/asio/io_context.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "devices/mpu6050_model.h"
#include "devices_test_support.h"

namespace ganglion::devices {
namespace {

using runtime::Event;
using runtime::EventKind;
using testing::DelayRecorder;
using testing::drain_all;
using ::testing::HasSubstr;

class ImuSamplerTest : public ::testing::Test {
 protected:
  ImuSamplerTest() { bus.attach(0x68, model); }

  void set_state(const ImuPhysicalState& state) {
    auto hold = bus.hold();
    model.set_state(state);
  }
  Mpu6050Parameters parameters() {
    Mpu6050Parameters p;
    p.stuck_bursts = 4;
    return p;
  }

  boost::asio::io_context io;
  runtime::Ingress ingress;
  InProcessI2cBus bus;
  Mpu6050Model model;
  DelayRecorder delays{bus};
  EventPort port{ingress, "imu"};
};

TEST_F(ImuSamplerTest, TimerSamplerPostsNSamplesEachStampedWithItsEntryTick) {
  Mpu6050 imu(bus, parameters(), delays.delay());
  ImuSamplerParameters sampler_parameters;
  sampler_parameters.period = std::chrono::milliseconds(1);
  sampler_parameters.calibration_samples = 0;
  ImuSampler<> sampler(io.get_executor(), imu, port, sampler_parameters);
  ASSERT_TRUE(sampler.activate().ok());

  // Stand in for the scheduler: every posted event closes a tick, and the fifth sample stops the run.
  // Between samples the model moves, so no two bursts are alike.
  constexpr int kSamples = 5;
  int posted = 0;
  ingress.set_waker([&](const Event& event) {
    ++posted;
    ingress.set_entry_tick(10 + posted);
    ImuPhysicalState next;
    next.gyro_rad_s = {0.01 * (posted + 1), 0.0, 0.0};
    set_state(next);
    if (event.code == kSamples - 1) sampler.stop();
  });
  ingress.set_entry_tick(10);
  set_state(ImuPhysicalState{{0.01, 0.0, 0.0}, {0.0, 0.0, 9.80665}, 25.0});
  sampler.start();
  io.run();

  const std::vector<Event> events = drain_all(ingress);
  ASSERT_EQ(events.size(), static_cast<std::size_t>(kSamples));
  const double lsb = std::numbers::pi / 180.0 / 65.5;
  for (int i = 0; i < kSamples; ++i) {
    EXPECT_EQ(events[i].kind, EventKind::kSensorSample);
    EXPECT_EQ(events[i].source, port.source());
    EXPECT_EQ(events[i].tick, 10 + i);
    EXPECT_EQ(events[i].sequence, static_cast<std::uint64_t>(i));
    EXPECT_EQ(events[i].code, i);
    EXPECT_NEAR(events[i].value[0], 0.01 * (i + 1), lsb);
    EXPECT_DOUBLE_EQ(events[i].value[5], 9.80665);
  }
  EXPECT_EQ(sampler.stats().samples_posted, static_cast<std::uint64_t>(kSamples));
  EXPECT_FALSE(sampler.running());
}

TEST_F(ImuSamplerTest, SimulatedClockPacesSamplesOnePeriodApart) {
  using testing::SimulatedClock;
  SimulatedClock::reset();
  Mpu6050 imu(bus, parameters(), delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  ImuSamplerParameters sampler_parameters;
  sampler_parameters.period = std::chrono::milliseconds(10);
  ImuSampler<testing::SimulatedTimer> sampler(io.get_executor(), imu, port, sampler_parameters);
  std::vector<SimulatedClock::duration> times;
  int posted = 0;
  ingress.set_waker([&](const Event&) {
    times.push_back(SimulatedClock::now().time_since_epoch());
    set_state(ImuPhysicalState{{0.001 * ++posted, 0.0, 0.0}, {0.0, 0.0, 9.80665}, 25.0});
    if (posted == 3) sampler.stop();
  });
  set_state(ImuPhysicalState{});
  sampler.start();
  io.run();
  EXPECT_THAT(times, ::testing::ElementsAre(std::chrono::milliseconds(10), std::chrono::milliseconds(20),
                                            std::chrono::milliseconds(30)));
  EXPECT_EQ(sampler.stats().overruns, 0u);
}

struct SamplerFaultCase {
  const char* name;
  I2cFault fault;
  FaultCode expected;
};

class ImuSamplerFaultTest : public ImuSamplerTest, public ::testing::WithParamInterface<SamplerFaultCase> {};

TEST_P(ImuSamplerFaultTest, EachInjectedFaultPostsOneFaultEventWithItsCode) {
  Mpu6050 imu(bus, parameters(), delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  ImuSampler<> sampler(io.get_executor(), imu, port);
  bus.inject(0x68, GetParam().fault);
  for (int i = 0; i < 6; ++i) {
    set_state(ImuPhysicalState{{0.01 * i, 0.0, 0.0}, {0.0, 0.0, 9.80665}, 25.0});  // a live sensor
    sampler.sample_once();
  }

  const std::vector<Event> events = drain_all(ingress);
  std::vector<Event> faults;
  for (const Event& event : events) {
    if (event.kind == EventKind::kFault) faults.push_back(event);
  }
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0].code, static_cast<std::int64_t>(GetParam().expected));
  EXPECT_EQ(faults[0].source, port.source());
  const auto log = port.fault_log();
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].fault, GetParam().expected);
  EXPECT_EQ(log[0].sequence, faults[0].sequence);
  EXPECT_THAT(log[0].message, HasSubstr("MPU-6050 at 0x68"));
}

INSTANTIATE_TEST_SUITE_P(
    EachFault, ImuSamplerFaultTest,
    ::testing::Values(SamplerFaultCase{"nack", {I2cFaultKind::kNack, 1}, FaultCode::kBusNack},
                      SamplerFaultCase{"timeout", {I2cFaultKind::kTimeout, 2}, FaultCode::kBusTimeout},
                      SamplerFaultCase{"short_read", {I2cFaultKind::kShortRead, 1, 13}, FaultCode::kBusShortRead},
                      SamplerFaultCase{"stuck", {I2cFaultKind::kStuck, I2cFault::kUntilCleared, 0, 0x00},
                                       FaultCode::kSensorStuck}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST_F(ImuSamplerTest, ARunOfOneFaultPostsOnceAndAGoodSampleEndsTheRun) {
  Mpu6050 imu(bus, parameters(), delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  ImuSampler<> sampler(io.get_executor(), imu, port);
  set_state(ImuPhysicalState{});
  bus.inject(0x68, I2cFault{I2cFaultKind::kNack, 3});
  for (int i = 0; i < 3; ++i) sampler.sample_once();  // three NACKs: one fault event
  sampler.sample_once();                              // good: a sample
  bus.inject(0x68, I2cFault{I2cFaultKind::kNack, 1});
  sampler.sample_once();                              // a new run: a second fault event

  std::vector<EventKind> kinds;
  for (const Event& event : drain_all(ingress)) kinds.push_back(event.kind);
  EXPECT_THAT(kinds, ::testing::ElementsAre(EventKind::kFault, EventKind::kSensorSample, EventKind::kFault));
  EXPECT_EQ(sampler.stats().failed_reads, 4u);
  EXPECT_EQ(sampler.stats().faults_posted, 2u);
}

TEST_F(ImuSamplerTest, BriefSaturationIsASampleAndARunAsLongAsTheLimitIsOneFault) {
  Mpu6050 imu(bus, parameters(), delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  ImuSamplerParameters sp;
  sp.saturation_limit = 3;
  ImuSampler<> sampler(io.get_executor(), imu, port, sp);
  const ImuPhysicalState impact{{0.0, 0.0, 0.0}, {0.0, 0.0, 60.0}, 25.0};  // 6 g: beyond ±4 g
  const ImuPhysicalState level{{0.0, 0.0, 0.0}, {0.0, 0.0, 9.80665}, 25.0};
  for (int i = 0; i < 2; ++i) {  // two saturated samples: below the limit, posted as samples
    set_state(ImuPhysicalState{{0.001 * i, 0.0, 0.0}, impact.accel_m_s2, 25.0});
    sampler.sample_once();
  }
  set_state(level);
  sampler.sample_once();  // a good sample ends the run
  for (int i = 0; i < 4; ++i) {  // then a sensor pinned at its rail: the third in a row is the fault
    set_state(ImuPhysicalState{{0.001 * i, 0.0, 0.0}, impact.accel_m_s2, 25.0});
    sampler.sample_once();
  }
  std::vector<EventKind> kinds;
  std::vector<Event> samples;
  for (const Event& event : drain_all(ingress)) {
    kinds.push_back(event.kind);
    if (event.kind == EventKind::kSensorSample) samples.push_back(event);
  }
  EXPECT_THAT(kinds, ::testing::ElementsAre(EventKind::kSensorSample, EventKind::kSensorSample,
                                            EventKind::kSensorSample, EventKind::kSensorSample,
                                            EventKind::kSensorSample, EventKind::kFault));
  ASSERT_EQ(samples.size(), 5u);
  EXPECT_NEAR(samples[0].value[5], 4.0 * 9.80665, 0.01);  // the reading at its rail, +4 g
  EXPECT_EQ(sampler.stats().saturated_posted, 4u);
  EXPECT_EQ(sampler.stats().faults_posted, 1u);
  const auto log = port.fault_log();
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].fault, FaultCode::kSensorSaturated);
}

TEST_F(ImuSamplerTest, ActivateReportsABringUpFailureAsAFault) {
  Mpu6050Parameters p = parameters();
  p.address = 0x69;  // nothing there
  Mpu6050 imu(bus, p, delays.delay());
  ImuSampler<> sampler(io.get_executor(), imu, port);
  const DeviceStatus status = sampler.activate();
  EXPECT_EQ(status.fault, FaultCode::kDeviceNotFound);
  const auto events = drain_all(ingress);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, EventKind::kFault);
  EXPECT_EQ(events[0].code, static_cast<std::int64_t>(FaultCode::kDeviceNotFound));
}

TEST_F(ImuSamplerTest, TheSamplingHotPathDoesNotAllocate) {
  bus.set_record_transfers(false);
  Mpu6050Parameters p = parameters();
  p.stuck_bursts = 0;
  Mpu6050 imu(bus, p, delays.delay());
  ASSERT_TRUE(imu.configure().ok());
  ImuSamplerParameters sampler_parameters;
  sampler_parameters.period = std::chrono::microseconds(200);
  ImuSampler<> sampler(io.get_executor(), imu, port, sampler_parameters);
  set_state(ImuPhysicalState{});
  constexpr int kWarmUp = 5;
  constexpr int kMeasured = 200;
  std::uint64_t allocations = 0;
  ingress.set_waker([&](const Event& event) {
    if (event.code == kWarmUp) testing::start_counting_allocations();
    if (event.code == kWarmUp + kMeasured) {
      allocations = testing::stop_counting_allocations();
      sampler.stop();
    }
  });
  sampler.start();
  io.run();
  EXPECT_EQ(sampler.stats().samples_posted, static_cast<std::uint64_t>(kWarmUp + kMeasured + 1));
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace ganglion::devices
