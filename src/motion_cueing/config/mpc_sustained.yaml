# mpc_cueing for manoeuvres with sustained accelerations (long braking, long curves):
# a level held for more than prediction_hold_after is expected to last the longer the
# longer it has been held (prediction_persistence), so the plan tilts to sustain it; the
# tilt is kept within 6.1 deg so that it can be taken back within about 2 s at the
# 3 deg/s threshold when the level ends.  Chosen by `ros2 run washout_tuner preset_search
# results/demo-.../tune/tuned.yaml` (seed 1, 300 candidates, the shipped bags but
# road_bumps; the best, rounded to 3 digits).  Measured (README, "Sustained levels"): on
# the shipped bags every axis meets correlation >= 0.8, |delay| <= 0.15 s, false cues
# <= 2 %, 9 of 10 with a lower RMS error than the tuned classical filter (defaults: 7;
# braking 1.256 against 1.240 is not); on the variants, where nothing was chosen, 13 of
# 15 meet them, 12 with the lower RMS error (defaults 15 and 11).  The margins are thin:
# random_linear y false cues 1.8 %, braking's delay +0.14 s.
# Use: ros2 run motion_cueing mpc_cueing --ros-args --params-file THIS_FILE
mpc_cueing:
  ros__parameters:
    prediction_persistence: 0.41
    prediction_hold_after: 0.378
    prediction_decay: 0.808
    prediction_lead: 0.125
    prediction_trend: 0.542
    weight.specific_force.x: 1.24
    weight.specific_force.y: 0.976
    weight.false_cue: 1.26
    tilt.max_angle: 0.106
