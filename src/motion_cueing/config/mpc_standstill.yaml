# mpc_cueing fed what the vehicle's speed tells of its braking (motion_cueing/standstill.py):
# a vehicle model that knows no more ahead than its speed sends, while it brakes with its
# stop within 2 s, a_x held until standstill (v/|a_x| ahead) and released there, x only;
# otherwise a forecast NaN on every axis (nothing known: the live prediction plans).
# `ros2 run motion_cueing vehicle_input --ros-args -p source:=odometry
# -p stop_forecast_reach:=2.1` sends it; offline `variants --forecast-from-speed` emulates
# it from each manoeuvre's speed.
# The preview preset (mpc_preview.yaml) on x, the defaults' live prediction on y:
# prediction_preview 2.0 (the stop is known up to 2 s ahead); actuator.lag_compensation
# 1.0 (the defaults': the lateral axis and a braking's onset have no forecast, so the pose
# is commanded ahead of the actuators' lag); on y prediction_persistence 0, decay 0.8 and
# trend 0.5, the defaults' (the preview preset's 0.355, 0.71 and 0.783 there, without a
# forecast of y, cued the corners' ends 0.20-0.25 s late and slow curves 0.19-0.23 s early);
# weight.jerk_forecast.x 0.2 (weight.jerk.x is 0.02): while the stop is known, a smooth
# cue costs its timing nothing, and the plan eases the braking less when the stop comes
# within reach to deepen it after (the shipped braking: 0.41 -> 0.25 m/s²; felt while the
# vehicle's was not: 3-4 % -> 0.5-1.7 %).
# Chosen (2026-12-14) among 18 candidates (8 under the first rule) on the shipped bags,
# variants and holdout to holdout4 (104 axes): 99 meet the criteria, 78 with the lower
# RMS error (the defaults without a forecast: 97 / 64; the preview preset fed an exact
# 0.4 s forecast of every axis: 101 / 98); with weight.jerk_forecast.x (0.1, 0.2, 0.3 and
# 0.5 tried: 100 / 78, 100 / 78, 100 / 78, 100 / 76) 100 / 78.  Checked on holdout7,
# unseen until then: 9 of 10, 8 with the lower RMS error (8 / 7 without the jerk weight).
# prediction_persistence_speeding_up 0.6 (2026-12-15; 0, 0.25, 0.5, 0.6, 0.7 tried: 102 / 74,
# 101 / 75, 102 / 77, 102 / 78, 100 / 77 on the 104 axes): while the truck speeds up, x's
# level is expected to last 0.6 times as long as a braking's (a pull-away is power-limited
# and ends at the speed wanted): 102 / 78 (the stop-and-go cycles' false cues 2.4 -> 1.8 %,
# the +2 m/s² step in time; the 0.8 m/s² step's RMS error above the classical filter's).
# Checked on holdout9, unseen until then: 16 / 11 of 20, as without it (its stop-and-go's
# false cues 3.6 -> 3.2 %, still out); holdout5 to holdout8 46 / 33 of 50, against 45 / 33.
# README, "When a braking ends, from the speed".
# tilt.y.max_angle 0.17 (the roll; 2026-12-15; was 0.105, the pitch's): for a vehicle model
# that also sends the road's lateral ahead on y (motion_cueing/road_preview.py; offline
# `variants --forecast-from-road`), which tells when a curve ends, so that the roll may
# sustain more of it.  Chosen on the 22 axes of the choice sets' manoeuvres that follow the
# road (0.105, 0.15, 0.16, 0.17, 0.18, 0.2, 0.25, 0.3: 19 / 18, 20 / 20, 21 / 21, 21 / 21,
# 21 / 21, 20 / 20, 19 / 19, 19 / 19); over the 104 axes 101 / 86 with the road's forecast,
# 102 / 78 without it (the roll never that deep without it: the same counts as 0.105).
# README, "A road preview".
# tilt.lookahead 1.0 (2026-12-22): with the road's lateral sent 1 s beyond the horizon
# (vehicle_input -p road_forecast_reach:=3.1), the tilt at the horizon's end must be able
# to reach, at 3 deg/s, the tilt a reversal seen there asks (a roundabout's exit: the ring's
# 10 deg of roll had come back +0.24 to +0.35 s late).  Chosen on the same 22 road axes
# (0.5, 0.75, 1, 1.5, 2, 3: all 22 / 22, the RMS errors' sum 8.598, 8.583, 8.573, 8.576,
# 8.592, 8.640; 0: 21 / 21, 8.739); over the 104 axes with the road 102 / 87 (the roundabout's
# lateral: 0.606 -> 0.438, corr 0.86 -> 0.97, +0.33 -> -0.03 s; nothing else changed),
# without it 102 / 78 as before (no forecast reaches beyond the horizon then).
mpc_cueing:
  ros__parameters:
    actuator.lag_compensation: 1.0
    prediction_preview: 2.0
    prediction_persistence.x: 0.355
    prediction_persistence.y: 0.0
    prediction_persistence.z: 0.355
    prediction_persistence_speeding_up: 0.6
    prediction_hold_after: 0.836
    prediction_decay.x: 0.71
    prediction_decay.y: 0.8
    prediction_decay.z: 0.71
    prediction_lead.x: 0.109
    prediction_lead.y: 0.109
    prediction_lead.z: 0.109
    prediction_trend.x: 0.783
    prediction_trend.y: 0.5
    prediction_trend.z: 0.783
    weight.specific_force.x: 1.24
    weight.specific_force.y: 0.779
    weight.false_cue: 3.86
    weight.velocity.x: 1.4
    weight.jerk_forecast.x: 0.2
    weight.specific_force_rate: 0.02
    tilt.x.max_angle: 0.105
    tilt.y.max_angle: 0.17
    tilt.lookahead: 1.0
