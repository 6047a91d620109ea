"""Physical constants and the figures every package shares, in SI units.

The perception thresholds are the paper's Table 1 (Thöndel, after Groen & Jongkees 1948,
Telban et al. 2000 and Jamson 2010): a motion whose magnitude is strictly above the
threshold is perceived.
"""
from __future__ import annotations

import math

G = 9.80665                                          # m/s², standard gravity (CGPM 1901)

TRANSLATIONAL_ACCELERATION_THRESHOLD = 0.1           # m/s², Table 1
ANGULAR_VELOCITY_THRESHOLD = math.radians(3.0)       # rad/s, Table 1 (3 °/s)
ANGULAR_ACCELERATION_THRESHOLD = math.radians(0.3)   # rad/s², Table 1 (0.3 °/s²)

# What a vehicle's acceleration at the head (/vehicle/accel, topic contract) may be at
# most; beyond it a sample is absurd, and the cueing (its max_input_accel and
# max_input_angular_accel by default), vehicle_input and the monitor refuse it
ABSURD_ACCELERATION = 50.0                           # m/s² (about 5 g)
ABSURD_ANGULAR_ACCELERATION = 50.0                   # rad/s²

# Joint names of /platform/actuator_cmd and /platform/actuator_state (topic contract)
ACTUATOR_NAMES = tuple(f'actuator_{i}' for i in range(1, 7))
