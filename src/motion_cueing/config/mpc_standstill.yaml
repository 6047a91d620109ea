# mpc_cueing fed what the vehicle's speed tells of its braking (motion_cueing/standstill.py):
# a vehicle model that knows no more ahead than its speed sends, while it brakes with its
# stop within 2 s, a_x held until standstill (v/|a_x| ahead) and released there, x only;
# otherwise a forecast NaN on every axis (nothing known: the live prediction plans).
# `ros2 run motion_cueing vehicle_input --ros-args -p source:=odometry
# -p stop_forecast_reach:=2.1` sends it; offline `variants --forecast-from-speed` emulates
# it from each manoeuvre's speed.
# The preview preset (mpc_preview.yaml) with: prediction_preview 2.0 (the stop is known up to
# 2 s ahead), actuator.lag_compensation 1.0 (the defaults': the lateral axis and a braking's
# onset have no forecast, so the pose is commanded ahead of the actuators' lag) and
# prediction_persistence.y 0 (a held lateral level is not expected to last: the preview
# preset's 0.355 on y without a forecast of y made the corners' ends 0.20-0.25 s late).
# Chosen (2026-12-14) among 12 candidates on the shipped bags, variants and holdout to
# holdout4 (104 axes): 97 meet the criteria, 77 with the lower RMS error (the defaults
# without a forecast: 97 / 64); checked on holdout5 (never chosen on): 7 of 10, all 7
# with the lower RMS error (defaults 8 / 2; the preview preset fed an exact 0.4 s forecast
# of every axis 8 / 7).  README, "When a braking ends, from the speed".
mpc_cueing:
  ros__parameters:
    actuator.lag_compensation: 1.0
    prediction_preview: 2.0
    prediction_persistence.x: 0.355
    prediction_persistence.y: 0.0
    prediction_persistence.z: 0.355
    prediction_hold_after: 0.836
    prediction_decay: 0.71
    prediction_lead.x: 0.109
    prediction_lead.y: 0.109
    prediction_lead.z: 0.109
    prediction_trend: 0.783
    weight.specific_force.x: 1.24
    weight.specific_force.y: 0.779
    weight.false_cue: 3.86
    weight.velocity.x: 1.4
    weight.specific_force_rate: 0.02
    tilt.x.max_angle: 0.105
    tilt.y.max_angle: 0.105
