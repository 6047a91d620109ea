# mpc_cueing for manoeuvres with sustained accelerations (long braking, long curves):
# a level held for more than prediction_hold_after is expected to last the longer the
# longer it has been held, so the plan tilts to sustain it; the tilt is kept within 7 deg
# so that it can be taken back within about 2.3 s at the 3 deg/s threshold when the level
# ends.  Measured on the shipped bags (README, "The reference over the horizon"): RMS error
# against the vehicle lower than the tuned classical filter on 10 of 10 axes (defaults:
# 7), but a later cue after a sustained level ends (braking delay 0.28 s against 0.07 s)
# and more false cues where a held level reverses quickly (random_linear 4.0/2.9 %).
# Use: ros2 run motion_cueing mpc_cueing --ros-args --params-file THIS_FILE
mpc_cueing:
  ros__parameters:
    prediction_persistence: 1.0
    prediction_hold_after: 0.5
    tilt.max_angle: 0.122
