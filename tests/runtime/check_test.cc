// The abort tiers (runtime/check.h) and the device-fault exception (runtime/types.h).
#include <gtest/gtest.h>

#include <stdexcept>

#include "runtime/check.h"
#include "runtime/types.h"

namespace ganglion {
namespace {

class CheckDeathTest : public ::testing::Test {
 protected:
  void SetUp() override { GTEST_FLAG_SET(death_test_style, GANGLION_DEATH_TEST_STYLE); }
};

TEST_F(CheckDeathTest, FailedCheckAbortsWithFileLineConditionAndMessage) {
  const int cores = 3;
  EXPECT_DEATH(GANGLION_CHECK(cores < 2, "too many cores"),
               "check_test\\.cc:[0-9]+: check failed: cores < 2: too many cores");
}

TEST(Check, PassingCheckDoesNothingAndEvaluatesItsConditionOnce) {
  int evaluations = 0;
  GANGLION_CHECK(++evaluations == 1, "evaluated once");
  EXPECT_EQ(evaluations, 1);
}

TEST_F(CheckDeathTest, InvariantFailureAbortsNamingWhereAndWhat) {
  EXPECT_DEATH(runtime::invariant_failure("ServoArray", "channel out of range"),
               "ganglion: broken invariant in ServoArray: channel out of range");
}

#ifdef NDEBUG
TEST(Check, DebugCheckIsNotEvaluatedInReleaseBuilds) {
  int evaluations = 0;
  GANGLION_DCHECK(++evaluations == 0, "never evaluated");
  EXPECT_EQ(evaluations, 0);
}
#else
TEST_F(CheckDeathTest, FailedDebugCheckAbortsInDebugBuilds) {
  EXPECT_DEATH(GANGLION_DCHECK(1 + 1 == 3, "arithmetic"), "check failed: 1 \\+ 1 == 3: arithmetic");
}
#endif

TEST(DeviceFault, NamesTheDeviceAndIsNoConfigError) {
  const DeviceFault fault("PCA9685 at 0x40", "channel 3: bus_nack");
  EXPECT_STREQ(fault.what(), "PCA9685 at 0x40: channel 3: bus_nack");
  EXPECT_EQ(fault.device(), "PCA9685 at 0x40");
  // An app tells a failed device from a bad file by type alone.
  const auto classify = [](auto thrown) -> std::string {
    try {
      throw thrown;
    } catch (const ConfigError&) {
      return "config";
    } catch (const DeviceFault& e) {
      return "device " + e.device();
    } catch (const std::runtime_error&) {
      return "other";
    }
  };
  EXPECT_EQ(classify(fault), "device PCA9685 at 0x40");
  EXPECT_EQ(classify(ConfigError("robot.yaml:3:7", "address", "not a number")), "config");
}

}  // namespace
}  // namespace ganglion
