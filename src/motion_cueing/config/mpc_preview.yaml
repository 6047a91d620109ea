# mpc_cueing with a forecast of the vehicle's acceleration: a vehicle model that knows its
# own acceleration 0.4 s ahead (a truck's air brakes take about that from the pedal to
# the brake force: FMVSS 121 allows 0.45 s of actuation time, README) sends it on
# /vehicle/accel_forecast (trajectory_msgs/MultiDOFJointTrajectory, mpc_node.py); offline
# (evaluate, tune) the bag's own next 0.4 s stands for it.  Beyond the forecast a level
# held for more than 0.836 s is expected to last the longer the longer it has been held
# (prediction_persistence); a cue felt opposite to the predicted vehicle's, or with none
# predicted, costs more than its error (weight.false_cue: soft rows in the QP); the tilt
# is kept within 6.0 deg so that a held level can be given back in about 2 s at the
# 3 deg/s threshold.  The numbers after prediction_preview and lag_compensation were
# chosen by `ros2 run washout_tuner preset_search results/demo-.../tune/tuned.yaml
# --base` (this file as it was: the defaults with the preview, the false-cue weight 3.0
# and the tilt within 0.11 rad; seed 1, 300 candidates on the shipped bags but
# road_bumps; the best, rounded to 3 digits).  Measured (README, "A forecast of what
# comes"): every shipped axis meets correlation >= 0.8, |delay| <= 0.15 s, false cues
# <= 2 % with a lower RMS error than the tuned classical filter (road_bumps' heave
# through the defaults' feedthrough: the forecast is not used for it).  On the variants
# it met 14 of 15 (the 2 m/s² step had no clear delay: the cue's sag while the tilt
# builds up made the correlation peak at the search's edge); weight.velocity.x 1.4
# (defaults 0.85) was then chosen on them (1.2-2.0 all give 15 of 15, the shipped bags
# unchanged at 10 of 10), so the variants are no longer unseen for this file: the
# held-out set (`variants --set holdout`) is: 20 of 21 axes, all 20 with the lower RMS
# error (random_linear seed 4 x +0.20 s: with this file's weights it takes a forecast of
# 1.5 s to come within 0.15 s, the whole future gives +0.13 s; README).
# weight.specific_force_rate 0.02 (off in the defaults): over the forecast's 0.4 s the
# cue's rate of change is held to the vehicle's, so a cue out of reach falls when the
# vehicle's does (random_linear seed 4 of the held-out set, +0.20 s, was the motive, which
# makes that set a check set: holdout2 is the held-out one now).  Chosen on the shipped
# bags, the variants and that set (0.01, 0.02, 0.04, 0.1 tried; 0.02 the one keeping every
# axis of all three; README); measured on holdout2 after.
# Without a forecast on forecast_topic the node plans as with the live prediction (and
# without the rate weight) and counts it on /diagnostics (forecast_misses).
# Use: ros2 run motion_cueing mpc_cueing --ros-args --params-file THIS_FILE
# The pose is commanded as planned (actuator.lag_compensation 0): with the forecast the
# cue is already in time, and commanded ahead of the actuators' lag as well it came
# early enough to be felt the wrong way around the slalom's reversals (false cues 3.4 %).
mpc_cueing:
  ros__parameters:
    actuator.lag_compensation: 0.0
    prediction_preview: 0.4
    prediction_persistence: 0.355
    prediction_hold_after: 0.836
    prediction_decay: 0.71
    prediction_lead.x: 0.109        # searched as one lead for every axis
    prediction_lead.y: 0.109
    prediction_lead.z: 0.109
    prediction_trend: 0.783
    weight.specific_force.x: 1.24
    weight.specific_force.y: 0.779
    weight.false_cue: 3.86
    weight.velocity.x: 1.4          # chosen on the variants (above)
    weight.specific_force_rate: 0.02  # chosen on the shipped bags, variants, holdout
    tilt.x.max_angle: 0.105         # pitch; searched as one limit for both
    tilt.y.max_angle: 0.105         # roll
