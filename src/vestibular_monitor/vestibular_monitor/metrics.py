"""Motion-fidelity metrics used in the field, per axis: RMS error, normalised Pearson
correlation, and the delay of the platform signal estimated from the peak of the
normalised cross-correlation (with the correlation at that peak)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import correlate


@dataclass(frozen=True)
class Fidelity:
    rms_error: float     # same unit as the signals
    correlation: float   # Pearson, at zero lag, in [-1, 1]; nan if a signal is constant
    delay: float         # s, > 0 when the platform lags the vehicle
    peak_correlation: float  # Pearson at the estimated delay


def rms_error(reference: np.ndarray, actual: np.ndarray) -> float:
    d = np.asarray(reference, float) - np.asarray(actual, float)
    return float(np.sqrt(np.mean(d * d))) if d.size else float('nan')


def pearson(x: np.ndarray, y: np.ndarray) -> float:
    x = np.asarray(x, float) - np.mean(x)
    y = np.asarray(y, float) - np.mean(y)
    den = np.sqrt(np.sum(x * x) * np.sum(y * y))
    return float(np.sum(x * y) / den) if den > 0 else float('nan')


def lagged_pearson(x: np.ndarray, y: np.ndarray, lags: np.ndarray) -> np.ndarray:
    """Pearson of x[i] and y[i + k] over their overlap, for every lag k in ``lags`` (|k| <
    n), nan where either window is constant.  All lags at once: the window sums from
    cumulative sums and the cross sums from one FFT correlation, where a loop over lags
    costs O(n) each (12 ms for ±2 s at 100 Hz over a minute; the tuner's driver fitness
    calls this per candidate and axis).  Pearson is shift-invariant, so both signals are
    centred first, which keeps the sums' cancellation small."""
    n = x.size
    x = x - x.mean()
    y = y - y.mean()
    zero = np.zeros(1)
    cx, cy = np.concatenate([zero, np.cumsum(x)]), np.concatenate([zero, np.cumsum(y)])
    cxx = np.concatenate([zero, np.cumsum(x * x)])
    cyy = np.concatenate([zero, np.cumsum(y * y)])
    full = correlate(y, x, mode='full', method='fft')     # full[n - 1 + k] = Σ x[i] y[i + k]
    x_lo, x_hi = np.maximum(0, -lags), n - np.maximum(0, lags)
    y_lo, y_hi = np.maximum(0, lags), n + np.minimum(0, lags)
    m = (n - np.abs(lags)).astype(float)
    sx, sy = cx[x_hi] - cx[x_lo], cy[y_hi] - cy[y_lo]
    vx = cxx[x_hi] - cxx[x_lo] - sx * sx / m
    vy = cyy[y_hi] - cyy[y_lo] - sy * sy / m
    cov = full[n - 1 + lags] - sx * sy / m
    tiny = 1e-12 * max(cxx[-1], cyy[-1], np.finfo(float).tiny)   # a constant window
    ok = (vx > tiny) & (vy > tiny)
    out = np.full(lags.shape, np.nan)
    out[ok] = cov[ok] / np.sqrt(vx[ok] * vy[ok])
    return np.clip(out, -1.0, 1.0)


def delay_estimate(reference: np.ndarray, actual: np.ndarray, dt: float,
                   max_delay: float = 1.0) -> tuple[float, float]:
    """(delay s, correlation at it): the lag of ``actual`` behind ``reference`` that
    maximises their Pearson correlation, searched over ±max_delay, refined to a fraction
    of a sample by a parabola through the peak and its neighbours.  A peak at the edge of
    the search range is no estimate (the signals share no clear delay): (nan, its
    correlation)."""
    x = np.asarray(reference, float)
    y = np.asarray(actual, float)
    n = x.size
    max_lag = int(min(n - 2, round(max_delay / dt)))
    if max_lag < 1:
        return 0.0, pearson(x, y)
    lags = np.arange(-max_lag, max_lag + 1)
    corr = lagged_pearson(x, y, lags)
    if not np.any(np.isfinite(corr)):
        return 0.0, float('nan')
    i = int(np.nanargmax(corr))
    if i in (0, lags.size - 1):
        return float('nan'), float(corr[i])
    frac = 0.0
    exact = corr[i] >= 1.0 - 1e-12          # a copy shifted by whole samples: no refinement
    if not exact and 0 < i < lags.size - 1 and np.all(np.isfinite(corr[i - 1:i + 2])):
        a, b, c = corr[i - 1], corr[i], corr[i + 1]
        den = a - 2 * b + c
        if den < 0:
            frac = 0.5 * (a - c) / den
    return float((lags[i] + frac) * dt), float(corr[i])


def fidelity(reference: np.ndarray, actual: np.ndarray, dt: float,
             max_delay: float = 1.0) -> Fidelity:
    delay, peak = delay_estimate(reference, actual, dt, max_delay)
    return Fidelity(rms_error(reference, actual), pearson(reference, actual), delay, peak)
