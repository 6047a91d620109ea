# mpc_cueing for manoeuvres with sustained accelerations (long braking, long curves):
# a level held for more than prediction_hold_after is expected to last the longer the
# longer it has been held (prediction_persistence), so the plan tilts to sustain it; the
# pitch is kept within 6.4 deg and the roll within 6.1 deg so that a tilt can be taken
# back within about 2 s at the 3 deg/s threshold when the level ends.  Chosen by
# `ros2 run washout_tuner preset_search results/demo-.../tune/tuned.yaml` (seed 1, 300
# candidates, the shipped bags but road_bumps; one lead and tilt limit for every axis;
# the best, rounded to 3 digits), then the longitudinal lead and the pitch limit set by
# hand on the same bags once they could differ from the lateral ones (braking wants more
# of both than the lateral manoeuvres stand).  Measured (README, "Sustained levels"): on
# the shipped bags every axis meets correlation >= 0.8, |delay| <= 0.15 s, false cues
# <= 2 % with a lower RMS error than the tuned classical filter (defaults: 7 of 10); on
# the variants (nothing was chosen on them for this file) 13 of 15 meet them, 12 with the
# lower RMS error (defaults 15 and 11); on the held-out set (variants --set holdout) 16 of
# 21, 15 (defaults 18 and 13).  Its margins are thin: braking 1.234 against 1.240 at
# +0.13 s.
# Use: ros2 run motion_cueing mpc_cueing --ros-args --params-file THIS_FILE
mpc_cueing:
  ros__parameters:
    prediction_persistence: 0.41
    prediction_hold_after: 0.378
    prediction_decay: 0.808
    prediction_lead.x: 0.17         # longitudinal: x and the pitch
    prediction_lead.y: 0.125        # lateral: y, the roll and the yaw
    prediction_lead.z: 0.125
    prediction_trend: 0.542
    weight.specific_force.x: 1.24
    weight.specific_force.y: 0.976
    weight.false_cue: 1.26
    false_cue.spurious_share: 1.0   # as measured, before the share's default of 0.5
    tilt.x.max_angle: 0.112         # pitch
    tilt.y.max_angle: 0.106         # roll
