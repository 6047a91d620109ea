# mpc_cueing with a forecast of the vehicle's acceleration: a vehicle model that knows its
# own acceleration 0.4 s ahead (a truck's air brakes take about that from the pedal to
# the brake force: FMVSS 121 allows 0.45 s of actuation time, README) sends it on
# /vehicle/accel_forecast (trajectory_msgs/MultiDOFJointTrajectory, mpc_node.py); offline
# (evaluate, tune) the bag's own next 0.4 s stands for it.  A cue felt opposite to the
# predicted vehicle's, or with none predicted, costs more than its error (weight.false_cue,
# as the defaults: soft rows in the QP), and the tilt is kept within 6.3 deg so that a held
# level can be given back in about 2.1 s at the 3 deg/s threshold.  Measured on the shipped
# bags (README, "A forecast of what comes"): every axis meets correlation >= 0.8,
# |delay| <= 0.15 s, false cues <= 2 % with a lower RMS error than the tuned classical
# (road_bumps' heave through the defaults' feedthrough: the forecast is not used for it).
# Without a forecast on forecast_topic the node plans as with the defaults' prediction
# and counts it on /diagnostics (forecast_misses).
# Use: ros2 run motion_cueing mpc_cueing --ros-args --params-file THIS_FILE
# The pose is commanded as planned (actuator.lag_compensation 0): with the forecast the
# cue is already in time, and commanded ahead of the actuators' lag as well it came
# early enough to be felt the wrong way around the slalom's reversals (false cues 3.4 %).
mpc_cueing:
  ros__parameters:
    actuator.lag_compensation: 0.0
    prediction_preview: 0.4
    weight.false_cue: 3.0
    tilt.max_angle: 0.11
