# ganglion robot config: the Adeept RaspClaws on a Raspberry Pi (docs/hardware.md, "Robot config").
# Used by `ganglion-hexapod learn|walk --body robot --config FILE`, `probe` and `servo`. Every key is
# optional; the values below are the defaults. Unknown keys are errors. Integers may be written in hex.
# Installed as /etc/ganglion/robot.yaml by the Debian package.

i2c:
  bus: /dev/i2c-1              # i2c-dev node of the header's GPIO 2 (SDA) / GPIO 3 (SCL) bus

pca9685:
  addresses: [0x40, 0x5F]      # probed in this order: 0x40 on older boards, 0x5F in Adeept's current code
  frequency_hz: 50             # servo frame rate (prescale 121)

mpu6050:
  address: 0x68                # 0x69 when AD0 is high
  dlpf: 3                      # DLPF_CFG 0..6: gyro bandwidth 256/188/98/42/20/10/5 Hz
  sample_rate_divider: 9       # 1 kHz / (1 + 9) = 100 Hz with the DLPF on

gpio:
  chip: gpiochip0              # the Pi's header GPIOs (libgpiod name, path or label)
  data_ready_line: null        # BCM line wired to the MPU-6050 INT pin; null = sample on a timer
  stop_button_line: null       # BCM line of a push button to ground (pull-up); null = no button

camera:
  # A V4L2 index ("0"), /dev/videoN, a video file, a GStreamer pipeline ending in appsink, or fake:...
  # The default is the Pi camera through libcamera on Pi OS bookworm (docs/camera.md).
  source: "libcamerasrc ! video/x-raw,width=640,height=480 ! videoconvert ! appsink drop=1 max-buffers=1"
  open_timeout_ms: 10000

# Per-servo trim, direction and limits, relative to this file (null = the built-in defaults).
calibration: raspclaws_calibration.yaml

step:
  lift_counts: 90              # lift of a swinging leg, counts (Adeept's gait)
  swing_counts: 35             # swing forward (swing legs) and back (stance legs), counts
  update_period_ms: 20         # one slew step per 50 Hz frame
  settle_time_ms: 40           # after each phase's last write, for the servos to arrive
  movement_timeout_ms: 5000    # a step not finished by then is a fault (exit 5)

imu:
  sample_period_ms: 10         # timer pacing when no data-ready line is wired (match the 100 Hz rate)
  calibration_samples: 100     # gyro-bias samples at bring-up: keep the robot still for about a second
