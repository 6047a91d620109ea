"""Parameters declared with a description, a unit and a range (REP 2004), and read
checked: an integer is taken for a double (``-p rate:=2``), anything else out of place is
a ValueError naming the parameter (run_nodes turns it into one error line at start)."""
from __future__ import annotations

import math
from typing import Any

from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor
from rclpy.node import Node


def float_range(description: str, low: float, high: float, unit: str = '',
                read_only: bool = False) -> ParameterDescriptor:
    """A number valid in [low, high].  Dynamically typed so that rclpy takes an integer
    too (it refuses ``2`` for a double otherwise); rclpy checks the range of doubles, and
    ``number`` below that of integers."""
    return ParameterDescriptor(
        description=f'{description} [{unit}]' if unit else description, read_only=read_only,
        dynamic_typing=True,
        floating_point_range=[FloatingPointRange(from_value=low, to_value=high, step=0.0)])


def described(description: str, read_only: bool = False) -> ParameterDescriptor:
    """A parameter without a numeric range (a string, a list, a flag)."""
    return ParameterDescriptor(description=description, read_only=read_only)


def number(name: str, value: Any, low: float, high: float) -> float:
    """``value`` as a float in [low, high], or ValueError."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f'parameter {name} must be a number (e.g. 2.0), got {value!r}')
    v = float(value)
    if not (math.isfinite(v) and low <= v <= high):
        raise ValueError(f'parameter {name} = {v:g} is outside [{low:g}, {high:g}]')
    return v


def declare_float(node: Node, name: str, default: float, description: str, low: float,
                  high: float, unit: str = '', read_only: bool = False) -> float:
    """Declare a number parameter and return its checked value."""
    p = node.declare_parameter(name, default, float_range(description, low, high, unit,
                                                          read_only))
    return number(name, p.value, low, high)


def unknown_overrides(nodes: list[Node]) -> list[str]:
    """Parameters given to the process (``-p``, ``--params-file``) that none of its nodes
    declares: a typo rclpy would silently ignore.  (rclpy keeps a node's overrides in
    ``_parameter_overrides`` and offers no public accessor.)  A node's ``read_overrides``
    (names it reads at start without declaring them) count as declared."""
    declared = set().union(*(set(n._parameters) | set(getattr(n, 'read_overrides', ()))
                             for n in nodes))
    given = set().union(*(set(getattr(n, '_parameter_overrides', {})) for n in nodes))
    return sorted(given - declared)
