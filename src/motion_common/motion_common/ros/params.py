"""Parameter descriptors with a description, a unit and a range, as REP 2004 asks."""
from __future__ import annotations

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor


def float_range(description: str, low: float, high: float, unit: str = '',
                read_only: bool = False) -> ParameterDescriptor:
    """A double parameter valid in [low, high] (rclpy refuses a value outside)."""
    return ParameterDescriptor(
        description=f'{description} [{unit}]' if unit else description, read_only=read_only,
        floating_point_range=[FloatingPointRange(from_value=low, to_value=high, step=0.0)])


def described(description: str, read_only: bool = False) -> ParameterDescriptor:
    """A parameter without a numeric range (a string, a list, a flag)."""
    return ParameterDescriptor(description=description, read_only=read_only)
