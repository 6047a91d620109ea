"""Exact discretisation of linear time-invariant systems: the one place that calls expm.

Every linear block of the chain (the washout's first- and second-order filters of eqs. 1,
4 and 5, the vestibular transfer functions) is advanced from one sample to the
next with the *exact* solution of its ODE for an input that varies linearly between the two
samples (first-order hold, FOH).  For an input that is constant over the step this is the
exact zero-order-hold solution, so the step response of each part equals its closed form to
rounding error, for any dt.  FOH rather than ZOH because the tilt channel's input (asin of a
filtered signal) changes within a step: FOH removes the half-sample lag that ZOH adds, which
matters at the 20 ms end of the dt range.

With u(t) = u_k + (u_{k+1} - u_k)·t/h on [0, h], the exact update is

    x_{k+1} = Φ x_k + Γ0 u_k + Γ1 (u_{k+1} - u_k) / h,

where Φ, Γ0 and Γ1 are blocks of expm(M h) for M = [[A, B, 0], [0, 0, 1], [0, 0, 0]]
(the input and its slope appended as states).  All functions are batched over leading
dimensions so that the tuner discretises many candidates at once.
"""
from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from typing import Generic, TypeVar

import numpy as np
from scipy.linalg import expm


@dataclass(frozen=True)
class FohMatrices:
    """Φ (..., n, n), Γ0 (..., n) and Γ1 (..., n) of a SISO system for one step h."""

    phi: np.ndarray
    gamma0: np.ndarray
    gamma1: np.ndarray
    h: float

    def channel(self, i: int) -> 'FohMatrices':
        """The matrices of channel i of a bank whose last batch axis lists channels."""
        return FohMatrices(self.phi[..., i, :, :], self.gamma0[..., i, :],
                           self.gamma1[..., i, :], self.h)

    def advance(self, x: np.ndarray, u0: np.ndarray, u1: np.ndarray) -> np.ndarray:
        """x_{k+1} for states x (..., n) and inputs u0 = u_k, u1 = u_{k+1} (...)."""
        return (np.einsum('...ij,...j->...i', self.phi, x)
                + self.gamma0 * u0[..., None]
                + self.gamma1 * ((u1 - u0) / self.h)[..., None])


def foh_augmented(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """M = [[A, B, 0], [0, 0, 1], [0, 0, 0]] (..., n+2, n+2): expm(M h) holds Φ, Γ0, Γ1."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    n = a.shape[-1]
    m = np.zeros(a.shape[:-2] + (n + 2, n + 2))
    m[..., :n, :n] = a
    m[..., :n, n] = b
    m[..., n, n + 1] = 1.0
    return m


def foh_blocks(e: np.ndarray, h: float) -> FohMatrices:
    """Φ, Γ0, Γ1 of expm(M h) = e (..., n+2, n+2) for the step h."""
    n = e.shape[-1] - 2
    return FohMatrices(phi=e[..., :n, :n], gamma0=e[..., :n, n], gamma1=e[..., :n, n + 1],
                       h=float(h))


def foh_discretise(a: np.ndarray, b: np.ndarray, h: float) -> FohMatrices:
    """FOH discretisation of dx/dt = A x + B u over a step h (s).

    a: (..., n, n) system matrices; b: (..., n) input vectors (single input).
    """
    if not np.isfinite(h) or h <= 0.0:
        raise ValueError(f'step must be a positive finite time, got {h!r}')
    return foh_blocks(expm(foh_augmented(a, b) * h), h)


class FohGrid:
    """FOH matrices of one system for any step that is a whole number of quanta q.

    M does not depend on h, so expm(M (h1 + h2)) = expm(M h1)·expm(M h2): with the powers
    expm(M·2^j·q) kept (found by squaring, as expm's own scaling and squaring does),
    a step of k quanta is the product over the set bits of k — at most ``bits`` small
    matrix products (tens of µs) instead of an expm (~0.5 ms).  Why: a real-time node
    with jittered stamps meets a new step size nearly every sample.  Tested against expm.
    """

    BITS = 17   # steps up to 2^17 - 1 quanta (1.3 s on the washout's 10 µs grid)

    def __init__(self, a: np.ndarray, b: np.ndarray, quantum: float, bits: int = BITS) -> None:
        if not np.isfinite(quantum) or quantum <= 0.0:
            raise ValueError(f'quantum must be a positive finite time, got {quantum!r}')
        self.quantum = float(quantum)
        e = expm(foh_augmented(a, b) * quantum)
        self._powers = [e]
        for _ in range(bits - 1):
            e = e @ e
            self._powers.append(e)

    def steps(self, k: int) -> FohMatrices:
        """The matrices of a step of k ≥ 1 quanta (k < 2^bits)."""
        if not 1 <= k < 2 ** len(self._powers):
            raise ValueError(f'need 1 <= k < {2 ** len(self._powers)} quanta, got {k}')
        h = k * self.quantum
        e = None
        j = 0
        while k:
            if k & 1:
                e = self._powers[j] if e is None else e @ self._powers[j]
            k >>= 1
            j += 1
        return foh_blocks(e, h)


T = TypeVar('T')


class StepCache(Generic[T]):
    """The discretisation of some systems per step size h (s), least recently used out.

    ``get(h)`` returns ``make(h)`` for a new h and the kept value for one seen before.
    Why: a stream's steps repeat (a simulator's fixed rate, or a jittered one quantised to
    a grid), so each size is discretised once; the bound keeps memory finite whatever the
    stamps do.
    """

    def __init__(self, make: Callable[[float], T], size: int) -> None:
        if size < 1:
            raise ValueError(f'a step cache needs room for at least one step, got {size}')
        self._make = make
        self._size = int(size)
        self._kept: OrderedDict[float, T] = OrderedDict()

    def get(self, h: float) -> T:
        value = self._kept.get(h)
        if value is None:
            value = self._make(h)
            self._kept[h] = value
            if len(self._kept) > self._size:
                self._kept.popitem(last=False)
        else:
            self._kept.move_to_end(h)
        return value

    def __len__(self) -> int:
        return len(self._kept)
