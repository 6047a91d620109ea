"""The QoS profiles of the topic contract."""
from __future__ import annotations

from rclpy.qos import QoSProfile, ReliabilityPolicy

# The chain's topics (/vehicle/accel → … → /platform/head_accel): reliable, and a history
# deep enough for a 100-sample burst (a stalled subscriber at 500 Hz for 0.2 s)
CHAIN_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
# Tools that replay or record whole scenarios as fast as the graph keeps up
TOOL_QOS = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
# /diagnostics, as diagnostic_updater publishes it
DIAGNOSTICS_DEPTH = 10
