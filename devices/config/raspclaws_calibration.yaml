# ganglion servo calibration for the Adeept RaspClaws (docs/hardware.md, "Calibration file").
#
# Each servo: trim      counts added to the nominal centre 300 (integer)
#             direction +1 or -1: which way a positive command (swing forward, lift up) turns it
#             min, max  hard pulse limits in counts, within 100..520, min < max, centre inside
# Pulses are PCA9685 counts at 50 Hz: 4096 per 20 ms frame, about 2.33 counts per degree.
# These are the built-in defaults; edit them for your robot with `ganglion-hexapod servo`.

slew_counts_per_update: 6    # largest change of one servo per update (20 ms); 0 = no limit

servos:
  left_I_swing:    {trim: 0, direction:  1, min: 100, max: 520}
  left_I_lift:     {trim: 0, direction:  1, min: 100, max: 520}
  left_II_swing:   {trim: 0, direction:  1, min: 100, max: 520}
  left_II_lift:    {trim: 0, direction:  1, min: 100, max: 520}
  left_III_swing:  {trim: 0, direction:  1, min: 100, max: 520}
  left_III_lift:   {trim: 0, direction:  1, min: 100, max: 520}
  right_I_swing:   {trim: 0, direction: -1, min: 100, max: 520}
  right_I_lift:    {trim: 0, direction: -1, min: 100, max: 520}
  right_II_swing:  {trim: 0, direction: -1, min: 100, max: 520}
  right_II_lift:   {trim: 0, direction: -1, min: 100, max: 520}
  right_III_swing: {trim: 0, direction: -1, min: 100, max: 520}
  right_III_lift:  {trim: 0, direction: -1, min: 100, max: 520}
  camera_pan:      {trim: 0, direction:  1, min: 100, max: 520}
  camera_tilt:     {trim: 0, direction:  1, min: 100, max: 520}
