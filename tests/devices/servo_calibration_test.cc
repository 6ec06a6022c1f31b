#include "devices/servo_calibration.h"

#include <sys/stat.h>

#include <cstdio>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "runtime/types.h"

namespace ganglion::devices {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string data_file(const std::string& name) { return std::string(GANGLION_TEST_DATA_DIR) + "/devices/" + name; }

TEST(ServoCalibrationTest, DefaultsAreCentredFullRangeAndMirrorTheRightSide) {
  const ServoArrayCalibration calibration = default_raspclaws_calibration();
  EXPECT_EQ(calibration.slew_counts_per_update, 6);
  for (int channel = 0; channel < raspclaws::kServoCount; ++channel) {
    const ServoCalibration& servo = calibration.servos[channel];
    EXPECT_EQ(servo.centre(), 300);
    EXPECT_EQ(servo.min_counts, 100);
    EXPECT_EQ(servo.max_counts, 520);
    const bool right = channel >= 6 && channel <= 11;
    EXPECT_EQ(servo.direction, right ? -1 : 1) << raspclaws::kServoNames[channel];
  }
}

TEST(ServoCalibrationTest, ShippedCalibrationFileIsTheDefaults) {
  const ServoArrayCalibration shipped =
      load_servo_calibration(std::string(GANGLION_SOURCE_DIR) + "/devices/config/raspclaws_calibration.yaml");
  EXPECT_EQ(shipped.servos, default_raspclaws_calibration().servos);
  EXPECT_EQ(shipped.slew_counts_per_update, default_raspclaws_calibration().slew_counts_per_update);
}

TEST(ServoCalibrationTest, FileValuesReplaceDefaultsServoByServo) {
  const ServoArrayCalibration calibration = load_servo_calibration(data_file("calibration_trimmed.yaml"));
  EXPECT_EQ(calibration.slew_counts_per_update, 25);
  EXPECT_EQ(calibration.servos[6], (ServoCalibration{-12, -1, 150, 450}));
  EXPECT_EQ(calibration.servos[13], (ServoCalibration{0, 1, 250, 350}));
  EXPECT_EQ(calibration.servos[0], default_raspclaws_calibration().servos[0]);
  EXPECT_EQ(calibration.source, data_file("calibration_trimmed.yaml"));
}

TEST(ServoCalibrationTest, AnEmptyFileIsTheDefaults) {
  const ServoArrayCalibration calibration = parse_servo_calibration("", "empty.yaml");
  EXPECT_EQ(calibration.servos, default_raspclaws_calibration().servos);
}

struct BadFile {
  const char* file;
  int line;
  int column;
  const char* field;
  const char* says;
};

class ServoCalibrationErrorTest : public ::testing::TestWithParam<BadFile> {};

TEST_P(ServoCalibrationErrorTest, ErrorNamesFileLineColumnAndField) {
  const BadFile& bad = GetParam();
  const std::string path = data_file(bad.file);
  const std::string where = path + ":" + std::to_string(bad.line) + ":" + std::to_string(bad.column);
  try {
    load_servo_calibration(path);
    FAIL() << bad.file << " was accepted";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.where(), where) << error.what();
    EXPECT_EQ(error.field(), bad.field) << error.what();
    EXPECT_THAT(error.what(), StartsWith(where + ": field '" + bad.field + "'"));
    EXPECT_THAT(error.what(), HasSubstr(bad.says));
  }
}

INSTANTIATE_TEST_SUITE_P(
    EachMistake, ServoCalibrationErrorTest,
    ::testing::Values(
        BadFile{"calibration_bad_direction.yaml", 6, 16, "servos.right_I_swing.direction", "must be 1 or -1, not 2"},
        BadFile{"calibration_min_below_range.yaml", 2, 22, "servos.left_I_lift.min", "within 100..520"},
        BadFile{"calibration_max_above_range.yaml", 4, 10, "servos.left_II_lift.max", "within 100..520"},
        BadFile{"calibration_min_not_below_max.yaml", 4, 10, "servos.left_III_swing.max", "greater than min"},
        BadFile{"calibration_unknown_servo.yaml", 3, 3, "servos.left_IV_swing", "unknown servo"},
        BadFile{"calibration_unknown_field.yaml", 4, 5, "servos.left_I_swing.centre", "unknown key 'centre'"},
        BadFile{"calibration_not_integer.yaml", 2, 22, "servos.camera_pan.trim",
                "expected an integer in [-2147483648, 2147483647], got '2.5'"},
        BadFile{"calibration_trim_outside_limits.yaml", 3, 11, "servos.right_II_lift.trim", "outside min..max"},
        BadFile{"calibration_bad_slew.yaml", 3, 25, "slew_counts_per_update", "within 0..420"},
        BadFile{"calibration_repeated_servo.yaml", 4, 3, "servos.camera_pan", "duplicate key 'camera_pan' (first given at 2:3)"},
        BadFile{"calibration_unknown_top_level.yaml", 1, 1, "servo", "unknown key 'servo'"},
        BadFile{"calibration_syntax_error.yaml", 3, 14, "(document)", "YAML syntax error: end of map flow not found"}),
    [](const auto& param_info) {
      std::string name = param_info.param.file;
      name = name.substr(12, name.size() - 12 - 5);  // strip "calibration_" and ".yaml"
      return name;
    });

TEST(ServoCalibrationTest, MissingFileNamesThePathAndTheReason) {
  try {
    load_servo_calibration("/nonexistent/servos.yaml");
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()), "/nonexistent/servos.yaml: cannot read servo calibration: No such file or directory");
  }
}

TEST(ServoCalibrationTest, FifoIsRefusedWithoutBlocking) {
  const std::string fifo = ::testing::TempDir() + "servo_calibration_fifo.yaml";
  std::remove(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    load_servo_calibration(fifo);
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()), fifo + ": cannot read servo calibration: is a FIFO, not a regular file");
  }
  std::remove(fifo.c_str());
}

TEST(ServoCalibrationTest, ValidateNamesTheSourceAndField) {
  ServoArrayCalibration calibration = default_raspclaws_calibration();
  calibration.source = "built in";
  calibration.servos[12].max_counts = 530;
  try {
    calibration.validate();
    FAIL();
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.where(), "built in");
    EXPECT_EQ(error.field(), "servos.camera_pan.max");
  }
}

}  // namespace
}  // namespace ganglion::devices
