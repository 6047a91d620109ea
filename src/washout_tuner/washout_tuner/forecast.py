"""Forecasts of the vehicle's acceleration as mpc_cueing reads them (its forecast_topic,
trajectory_msgs/MultiDOFJointTrajectory; motion_common.ros.messages.forecast_of): what a
vehicle model that knows its acceleration ahead would send.  The tools build them from a
recorded series: ``evaluate --live`` and ``play --forecast`` send, before each sample, the
series' next seconds from that sample on.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from motion_common.ros.messages import forecast_message  # noqa: F401  (the tools send it)

from .forecast_error import MARGIN, ForecastError, FromSpeed  # noqa: F401  (MARGIN: how far beyond)

TOPIC = '/vehicle/accel_forecast'


def ahead(stamps_ns: np.ndarray, k: int, seconds: float) -> slice:
    """The samples from k to the first at or beyond ``seconds`` after it."""
    end = int(np.searchsorted(stamps_ns, stamps_ns[k] + int(seconds * 1e9), 'right')) + 1
    return slice(k, min(end, stamps_ns.size))


def sent_forecasts(stamps_ns: np.ndarray, u: np.ndarray, seconds: float,
                   error: ForecastError | FromSpeed | None = None):
    """k → (times s after sample k, u (M, 6)): the forecast to send before sample k of a
    series (stamps (T,) ns, u (T, 6)): its next ``seconds`` as recorded (the samples from
    k to the first at or beyond), or with ``error`` as an imperfect vehicle model, or one
    that knows only its speed, would send them (forecast_error.py, reaching ``seconds``)."""
    st = np.asarray(stamps_ns, dtype=np.int64)
    if error is None or error.exact:
        def exact(k: int) -> tuple[np.ndarray, np.ndarray]:
            nxt = ahead(st, k, seconds)
            return (st[nxt] - st[k]) * 1e-9, u[nxt]
        return exact
    rel = (st - st[0]) * 1e-9
    erring = replace(error, reach=seconds).forecasts(rel, u, seconds)

    def imperfect(k: int) -> tuple[np.ndarray, np.ndarray]:
        times, fu = erring(k)
        return times - rel[k], fu
    return imperfect
