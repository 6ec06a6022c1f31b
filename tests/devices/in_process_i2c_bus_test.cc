#include "devices/in_process_i2c_bus.h"

#include <array>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "devices_test_support.h"
#include "runtime/types.h"

namespace ganglion::devices {
namespace {

using testing::write_of;
using testing::write_read_of;
using ::testing::ElementsAre;

// A plain 256-byte register file with the default auto-increment.
class RegisterFile final : public I2cPeripheral {
 public:
  std::array<std::uint8_t, 256> registers{};

 private:
  std::uint8_t read_register(std::uint8_t reg) override { return registers[reg]; }
  void write_register(std::uint8_t reg, std::uint8_t value) override { registers[reg] = value; }
};

class InProcessI2cBusTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (int i = 0; i < 256; ++i) device.registers[i] = static_cast<std::uint8_t>(i);
    bus.attach(0x20, device);
  }
  InProcessI2cBus bus;
  RegisterFile device;
};

TEST_F(InProcessI2cBusTest, UnattachedAddressNacks) {
  std::array<std::uint8_t, 2> rx{};
  const I2cResult result = bus.read(0x21, rx);
  EXPECT_EQ(result.status, I2cStatus::kNack);
  EXPECT_THAT(result.message, ::testing::HasSubstr("0x21"));
  EXPECT_THAT(bus.transfers(), ElementsAre(write_read_of(0x21, {}, {0xFF, 0xFF}, I2cStatus::kNack)));
}

TEST_F(InProcessI2cBusTest, FirstWrittenByteIsThePointerAndTheRestAutoIncrement) {
  const std::array<std::uint8_t, 4> tx{0x10, 0xA1, 0xA2, 0xA3};
  ASSERT_TRUE(bus.write(0x20, tx).ok());
  EXPECT_EQ(device.registers[0x0F], 0x0F);
  EXPECT_EQ(device.registers[0x10], 0xA1);
  EXPECT_EQ(device.registers[0x11], 0xA2);
  EXPECT_EQ(device.registers[0x12], 0xA3);
  EXPECT_EQ(device.registers[0x13], 0x13);
  EXPECT_EQ(device.register_pointer(), 0x13);
}

TEST_F(InProcessI2cBusTest, WriteReadIsOneCombinedTransactionInTheLog) {
  const std::array<std::uint8_t, 1> tx{0x40};
  std::array<std::uint8_t, 3> rx{};
  ASSERT_TRUE(bus.write_read(0x20, tx, rx).ok());
  EXPECT_THAT(rx, ElementsAre(0x40, 0x41, 0x42));
  EXPECT_THAT(bus.transfers(), ElementsAre(write_read_of(0x20, {0x40}, {0x40, 0x41, 0x42})));
}

TEST_F(InProcessI2cBusTest, ReadContinuesFromThePointerOfThePreviousTransaction) {
  const std::array<std::uint8_t, 1> tx{0x30};
  ASSERT_TRUE(bus.write(0x20, tx).ok());
  std::array<std::uint8_t, 2> rx{};
  ASSERT_TRUE(bus.read(0x20, rx).ok());
  EXPECT_THAT(rx, ElementsAre(0x30, 0x31));
}

TEST_F(InProcessI2cBusTest, InjectedNackFailsOnceWithoutReachingThePeripheral) {
  bus.inject(0x20, I2cFault{I2cFaultKind::kNack, 1});
  const std::array<std::uint8_t, 2> tx{0x05, 0x99};
  const I2cResult first = bus.write(0x20, tx);
  EXPECT_EQ(first.status, I2cStatus::kNack);
  EXPECT_THAT(first.message, ::testing::HasSubstr("injected NACK"));
  EXPECT_EQ(device.registers[0x05], 0x05);
  EXPECT_TRUE(bus.write(0x20, tx).ok());
  EXPECT_EQ(device.registers[0x05], 0x99);
}

TEST_F(InProcessI2cBusTest, InjectedTimeoutReturnsTimeoutForItsCount) {
  bus.inject(0x20, I2cFault{I2cFaultKind::kTimeout, 2});
  std::array<std::uint8_t, 1> rx{};
  EXPECT_EQ(bus.read(0x20, rx).status, I2cStatus::kTimeout);
  EXPECT_EQ(bus.read(0x20, rx).status, I2cStatus::kTimeout);
  EXPECT_EQ(bus.read(0x20, rx).status, I2cStatus::kOk);
}

TEST_F(InProcessI2cBusTest, InjectedShortReadDeliversOnlyThatManyBytes) {
  bus.inject(0x20, I2cFault{I2cFaultKind::kShortRead, 1, 2});
  const std::array<std::uint8_t, 1> tx{0x50};
  std::array<std::uint8_t, 4> rx{};
  const I2cResult result = bus.write_read(0x20, tx, rx);
  EXPECT_EQ(result.status, I2cStatus::kShortRead);
  EXPECT_THAT(result.message, ::testing::HasSubstr("2 of 4 bytes"));
  EXPECT_THAT(rx, ElementsAre(0x50, 0x51, 0xFF, 0xFF));
}

TEST_F(InProcessI2cBusTest, ShortReadIsNotUsedUpByWriteOnlyTransactions) {
  bus.inject(0x20, I2cFault{I2cFaultKind::kShortRead, 1, 0});
  const std::array<std::uint8_t, 2> tx{0x01, 0x77};
  EXPECT_TRUE(bus.write(0x20, tx).ok());
  std::array<std::uint8_t, 1> rx{};
  EXPECT_EQ(bus.read(0x20, rx).status, I2cStatus::kShortRead);
  EXPECT_TRUE(bus.read(0x20, rx).ok());
}

TEST_F(InProcessI2cBusTest, StuckReadsReturnTheFrozenValueUntilClearedWhileWritesPass) {
  bus.inject(0x20, I2cFault{I2cFaultKind::kStuck, I2cFault::kUntilCleared, 0, 0x5A});
  const std::array<std::uint8_t, 2> write{0x07, 0x11};
  ASSERT_TRUE(bus.write(0x20, write).ok());
  EXPECT_EQ(device.registers[0x07], 0x11);
  const std::array<std::uint8_t, 1> pointer{0x07};
  std::array<std::uint8_t, 3> rx{};
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(bus.write_read(0x20, pointer, rx).ok());
    EXPECT_THAT(rx, ElementsAre(0x5A, 0x5A, 0x5A));
  }
  bus.clear_fault(0x20);
  ASSERT_TRUE(bus.write_read(0x20, pointer, rx).ok());
  EXPECT_THAT(rx, ElementsAre(0x11, 0x08, 0x09));
}

TEST_F(InProcessI2cBusTest, AttachingTwoPeripheralsAtOneAddressIsAConfigError) {
  RegisterFile other;
  EXPECT_THROW(bus.attach(0x20, other), ConfigError);
  EXPECT_THROW(bus.attach(0x80, other), ConfigError);
}

TEST_F(InProcessI2cBusTest, ADetachedAddressNacksAndTakesAnotherPeripheral) {
  bus.detach(0x20);
  std::array<std::uint8_t, 1> rx{};
  EXPECT_EQ(bus.read(0x20, rx).status, I2cStatus::kNack);
  RegisterFile other;
  other.registers[0x20] = 0x5A;
  bus.attach(0x20, other);
  ASSERT_TRUE(bus.write_read(0x20, std::array<std::uint8_t, 1>{0x20}, rx).ok());
  EXPECT_EQ(rx[0], 0x5A);
  EXPECT_THROW(bus.detach(0x80), ConfigError);
}

TEST_F(InProcessI2cBusTest, RecordingOffLogsNothing) {
  bus.set_record_transfers(false);
  std::array<std::uint8_t, 1> rx{};
  ASSERT_TRUE(bus.read(0x20, rx).ok());
  EXPECT_TRUE(bus.transfers().empty());
}

}  // namespace
}  // namespace ganglion::devices
