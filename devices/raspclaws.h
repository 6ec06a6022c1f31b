// ganglion/devices/raspclaws.h — the Adeept RaspClaws hexapod: which PCA9685 channel moves what, and how
// the app numbers the legs.
//
// Contract (sources: adeept/Adeept_RaspClaws Server/Move.py and RPIservo.py; docs/hardware.md)
//   Channels: each leg has two servos, the even channel swings it horizontally, the odd one lifts it.
//     left_I 0/1, left_II 2/3, left_III 4/5, right_I 6/7, right_II 8/9, right_III 10/11 (I is the front
//     pair, III the rear); camera pan 12, tilt 13. The servo at channel c is servo c: 14 servos.
//   Legs are numbered 1..6 around the body, clockwise seen from above, starting at the right front:
//       1 right_I   2 right_II   3 right_III   4 left_III   5 left_II   6 left_I
//   so the odd legs {1,3,5} = right_I, right_III, left_II and the even legs {2,4,6} = right_II, left_III,
//   left_I are the two tripods that Adeept's gait moves together.
//   Servo names (the calibration file's keys): "<leg>_swing", "<leg>_lift", "camera_pan", "camera_tilt".
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace ganglion::devices::raspclaws {

inline constexpr int kServoCount = 14;
inline constexpr int kLegCount = 6;
inline constexpr int kCameraPanChannel = 12;
inline constexpr int kCameraTiltChannel = 13;

enum class Side { kLeft, kRight };

struct Leg {
  int number;             // 1..6, around the body
  std::string_view name;  // Adeept's name
  Side side;
  int swing_channel;      // even: swings the leg forward/back
  int lift_channel;       // odd: lifts the leg
};

// Indexed by number − 1.
inline constexpr std::array<Leg, kLegCount> kLegs{{
    {1, "right_I", Side::kRight, 6, 7},
    {2, "right_II", Side::kRight, 8, 9},
    {3, "right_III", Side::kRight, 10, 11},
    {4, "left_III", Side::kLeft, 4, 5},
    {5, "left_II", Side::kLeft, 2, 3},
    {6, "left_I", Side::kLeft, 0, 1},
}};

inline constexpr std::array<int, 3> kTripodOdd{1, 3, 5};
inline constexpr std::array<int, 3> kTripodEven{2, 4, 6};

// Names by channel.
inline constexpr std::array<std::string_view, kServoCount> kServoNames{
    "left_I_swing",   "left_I_lift",   "left_II_swing",   "left_II_lift",   "left_III_swing",
    "left_III_lift",  "right_I_swing", "right_I_lift",    "right_II_swing", "right_II_lift",
    "right_III_swing", "right_III_lift", "camera_pan",    "camera_tilt"};

// The leg with this number (1..6); nullptr for any other number.
inline const Leg* leg(int number) { return number >= 1 && number <= kLegCount ? &kLegs[number - 1] : nullptr; }

inline std::optional<int> channel_of(std::string_view servo_name) {
  for (int channel = 0; channel < kServoCount; ++channel) {
    if (kServoNames[channel] == servo_name) return channel;
  }
  return std::nullopt;
}

// The leg a channel belongs to, or nullptr for the camera servos.
inline const Leg* leg_of_channel(int channel) {
  for (const Leg& l : kLegs) {
    if (l.swing_channel == channel || l.lift_channel == channel) return &l;
  }
  return nullptr;
}

}  // namespace ganglion::devices::raspclaws
