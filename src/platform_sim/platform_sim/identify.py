"""Identify the linear tier from the hydraulic tier (``ros2 run platform_sim identify``).

A heave step (5 mm on every actuator, from neutral) of the hydraulic tier is
recorded and the linear tier's (ω, ζ) fitted to it by least squares, using the linear
tier's own per-sample implementation so that the fitted values mean the same thing there.
"""
from __future__ import annotations

import argparse
import math

import numpy as np
from scipy.optimize import least_squares

from hexapod_kinematics.geometry import HexapodGeometry, truck_cab_hexapod
from hexapod_kinematics.kinematics import Hexapod
from motion_common.ros.cli import fail, offline_tool, own_args

from .tiers import LinearActuator, Platform


def step_response(platform: Platform, step: float, dt: float, duration: float) -> np.ndarray:
    h0 = platform.state.extension.copy()
    n = int(round(duration / dt))
    return np.array([platform.step(dt, h0 + step).extension - h0 for _ in range(n)])


def identify(hexapod: Hexapod, step: float = 0.005, dt: float = 0.002,
             duration: float = 1.0) -> tuple[LinearActuator, float]:
    """(fitted LinearActuator, RMS fit error relative to the step)."""
    target = step_response(Platform(hexapod, 'hydraulic'), step, dt, duration).mean(axis=1)

    def residual(v):
        act = LinearActuator(omega=v[0], zeta=v[1])
        return step_response(Platform(hexapod, 'linear', act), step, dt,
                             duration).mean(axis=1) - target
    d = LinearActuator()
    fit = least_squares(residual, [d.omega, d.zeta], bounds=([1.0, 0.05], [500.0, 3.0]))
    act = LinearActuator(omega=float(fit.x[0]), zeta=float(fit.x[1]))
    rms = float(np.sqrt(np.mean(fit.fun ** 2)) / step)
    return act, rms


@offline_tool('identify')
def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog='identify', description=__doc__)
    ap.add_argument('--geometry', help='hexapod geometry YAML (default: the truck-cab one)')
    args = ap.parse_args(own_args(argv))
    try:
        g = HexapodGeometry.from_yaml(args.geometry) if args.geometry else truck_cab_hexapod()
    except (OSError, ValueError) as exc:
        return fail('identify', exc)
    act, rms = identify(Hexapod(g))
    print(f'linear tier fitted to the hydraulic heave step: omega = {act.omega:.2f} rad/s '
          f'({act.omega / 2 / math.pi:.2f} Hz), zeta = {act.zeta:.3f}; RMS misfit '
          f'{rms * 100:.2f} % of the step')
    return 0
