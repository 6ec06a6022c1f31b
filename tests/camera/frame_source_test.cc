#include "devices/camera/frame_source.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "devices/camera/fake_frame_source.h"
#include "devices/camera/scanline_odometry.h"
#include "runtime/types.h"
#include "video_file.h"

namespace ganglion::devices::camera {
namespace {

using testing::panning_frames;
using testing::TemporaryDirectory;
using testing::write_mjpg_avi;

TEST(CameraSource, ParsesDeviceIndexPipelineFakeAndFile) {
  CameraSource source = CameraSource::parse("0");
  EXPECT_EQ(source.kind, CameraSource::Kind::kDevice);
  EXPECT_EQ(source.device_index, 0);

  source = CameraSource::parse(" /dev/video2 ");
  EXPECT_EQ(source.kind, CameraSource::Kind::kDevice);
  EXPECT_EQ(source.device_index, 2);
  EXPECT_EQ(source.describe(), "camera device 2 (/dev/video2)");

  source = CameraSource::parse(kPiCameraPipeline);
  EXPECT_EQ(source.kind, CameraSource::Kind::kPipeline);
  EXPECT_EQ(source.text, kPiCameraPipeline);

  source = CameraSource::parse("fake");
  EXPECT_EQ(source.kind, CameraSource::Kind::kFake);
  EXPECT_EQ(source.text, "");
  source = CameraSource::parse("fake:width=64,pan=3");
  EXPECT_EQ(source.kind, CameraSource::Kind::kFake);
  EXPECT_EQ(source.text, "width=64,pan=3");

  source = CameraSource::parse("runs/walk 1.avi");
  EXPECT_EQ(source.kind, CameraSource::Kind::kFile);
  EXPECT_EQ(source.text, "runs/walk 1.avi");
  EXPECT_EQ(source.describe(), "video file 'runs/walk 1.avi'");
  EXPECT_EQ(CameraSource::parse("/dev/video").kind, CameraSource::Kind::kFile);  // no index: just a path
}

TEST(CameraSource, RejectsAnEmptySpecAndAnOutOfRangeIndex) {
  for (const char* spec : {"", "   ", "99999999999999999999"}) {
    SCOPED_TRACE(spec);
    try {
      CameraSource::parse(spec);
      ADD_FAILURE() << "accepted";
    } catch (const ConfigError& error) {
      EXPECT_EQ(error.where(), "camera");
      EXPECT_EQ(error.field(), "source");
    }
  }
}

// The ConfigError that opening `spec` gives, or a failure if it opened.
ConfigError open_error(const std::string& spec) {
  try {
    VideoCaptureFrameSource source(CameraSource::parse(spec));
  } catch (const ConfigError& error) {
    return error;
  }
  ADD_FAILURE() << "'" << spec << "' opened";
  return ConfigError("none");
}

TEST(VideoCaptureFrameSource, OpeningANonexistentVideoFileNamesIt) {
  TemporaryDirectory directory;
  const std::string path = (directory.path() / "no-such-run.avi").string();
  const ConfigError error = open_error(path);
  EXPECT_EQ(error.field(), "source");
  EXPECT_NE(std::string(error.what()).find("video file '" + path + "'"), std::string::npos) << error.what();
  EXPECT_NE(std::string(error.what()).find("no such file"), std::string::npos) << error.what();
}

TEST(VideoCaptureFrameSource, OpeningAFileThatIsNoVideoNamesIt) {
  TemporaryDirectory directory;
  const std::string path = (directory.path() / "notes.avi").string();
  std::ofstream(path) << "not a video\n";
  const ConfigError error = open_error(path);
  EXPECT_EQ(error.field(), "source");
  EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
}

TEST(VideoCaptureFrameSource, OpeningAMissingDeviceNamesIt) {
  if (std::filesystem::exists("/dev/video99")) GTEST_SKIP() << "this machine has a /dev/video99";
  const ConfigError error = open_error("99");
  EXPECT_EQ(error.field(), "source");
  EXPECT_NE(std::string(error.what()).find("camera device 99 (/dev/video99)"), std::string::npos) << error.what();
  EXPECT_NE(std::string(error.what()).find("libcamerasrc"), std::string::npos) << error.what();
}

// Runs in a child process (a death test) that ends with _exit: where the pipeline hangs, its opening thread
// stays blocked inside GStreamer, and the test should not depend on how GStreamer and OpenCV tear down around
// it at exit.
TEST(VideoCaptureFrameSourceDeathTest, OpeningABrokenPipelineNamesItInsteadOfHanging) {
  GTEST_FLAG_SET(death_test_style, GANGLION_DEATH_TEST_STYLE);
  // Where videoconvert and appsink exist, GStreamer drops the unknown element and OpenCV would wait forever
  // for the sourceless rest to start; the open timeout turns that into the same error.
  const std::string pipeline = "ganglionnosuchelement ! videoconvert ! appsink";
  EXPECT_EXIT(
      {
        int code = 1;  // the pipeline opened
        try {
          VideoCaptureFrameSource source(CameraSource::parse(pipeline), std::chrono::milliseconds(1000));
        } catch (const ConfigError& error) {
          std::fprintf(stderr, "field=%s; %s\n", error.field().c_str(), error.what());
          code = 0;
        }
        std::fflush(stderr);
        std::_Exit(code);
      },
      ::testing::ExitedWithCode(0), "field=source; camera: field 'source': cannot open GStreamer pipeline "
                                    "'ganglionnosuchelement ! videoconvert ! appsink': ");
}

TEST(VideoCaptureFrameSource, RejectsANonPositiveOpenTimeout) {
  try {
    VideoCaptureFrameSource source(CameraSource::parse("0"), std::chrono::milliseconds(0));
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& error) {
    EXPECT_EQ(error.field(), "open_timeout");
  }
}

TEST(VideoCaptureFrameSource, ReadsBackEveryFrameAVideoWriterWroteThenReportsTheEnd) {
  TemporaryDirectory directory;
  const std::filesystem::path path = directory.path() / "pan.avi";
  constexpr int kFrames = 8;
  constexpr int kPan = 3;
  write_mjpg_avi(path, panning_frames({160, 120}, kFrames, kPan, 41));
  VideoCaptureFrameSource source(CameraSource::parse(path.string()));
  EXPECT_EQ(source.describe(), "video file '" + path.string() + "'");

  ScanlineOdometry::Parameters parameters;
  parameters.max_shift_px = 10;
  ScanlineOdometry odometry(parameters, {160, 120});
  cv::Mat frame;
  for (int k = 0; k < kFrames; ++k) {
    SCOPED_TRACE(k);
    ASSERT_TRUE(source.grab(frame));
    EXPECT_EQ(frame.size(), cv::Size(160, 120));
    EXPECT_EQ(frame.type(), CV_8UC3);
    const OdometryStep step = odometry.update(frame);  // survives JPEG compression
    if (k > 0) {
      EXPECT_EQ(step.shift_px, kPan);
    }
  }
  EXPECT_FALSE(source.grab(frame));
}

TEST(MakeFrameSource, FakeSpecGivesTheFakeCamera) {
  const auto source = make_frame_source(CameraSource::parse("fake:width=64,height=48,fps=0"));
  EXPECT_NE(dynamic_cast<FakeFrameSource*>(source.get()), nullptr);
  cv::Mat frame;
  ASSERT_TRUE(source->grab(frame));
  EXPECT_EQ(frame.size(), cv::Size(64, 48));
  EXPECT_EQ(frame.type(), CV_8UC3);
}

TEST(MakeFrameSource, OtherSpecsOpenThroughVideoCapture) {
  TemporaryDirectory directory;
  const std::filesystem::path path = directory.path() / "one.avi";
  write_mjpg_avi(path, panning_frames({64, 48}, 1, 0, 42));
  const auto source = make_frame_source(CameraSource::parse(path.string()));
  EXPECT_NE(dynamic_cast<VideoCaptureFrameSource*>(source.get()), nullptr);
}

}  // namespace
}  // namespace ganglion::devices::camera
