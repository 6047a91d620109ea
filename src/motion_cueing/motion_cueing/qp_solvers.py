"""Solvers of the cueing QP (mpc_qp.CueingQP): DAQP on the condensed dense form, handed as
the least-distance problem (the one used, chosen by scripts/benchmark mpc: README), and the
benchmark's comparisons on the same problem in sparse form: OSQP (operator splitting) and
Clarabel (interior point).  DAQP and OSQP keep their workspace between solves (warm
start); an interior-point method starts each solve afresh.  Each returns None where it
finds no solution: the caller falls back."""
from __future__ import annotations

import numpy as np

from .mpc_qp import CueingQP


class DaqpSolver:
    """DAQP on the condensed QP, one workspace kept across solves (warm start), handed the
    least-distance problem it solves internally, formed here.

    With H = RᵀR (R upper, factored once per problem), x = R⁻¹(z − v) and v = R⁻ᵀf, the
    QP  min ½xᵀHx + fᵀx,  lower ≤ [I; A] x ≤ upper  is  min ½‖z‖² (less a constant),
    lower + M v ≤ M z ≤ upper + M v  with  M = [R⁻¹; A R⁻¹], which DAQP gets with an
    identity Hessian.  Why: DAQP forms A R⁻¹ itself on every update of A, in plain loops,
    and that was 0.34 ms of a 0.35 ms warm solve of the default problem; numpy forms it
    with BLAS, and only for the rows that change from plan to plan (the workspace's,
    linearised at each pose: CueingQP.workspace_rows): the whole solve p50 0.36 → 0.20 ms
    (README, "Solver").  The solution is DAQP's own to rounding (test_mpc.py)."""

    name = 'daqp'

    def __init__(self, problem: CueingQP) -> None:
        import daqp
        self._daqp = daqp
        self._model: object | None = None
        self._problem = problem
        # None where H is not positive definite: every solve fails, as DAQP's own setup
        # would (the caller falls back)
        self._rinv = problem.hessian_factor
        self._m: np.ndarray | None = None                    # [R⁻¹ (simple bounds); A R⁻¹]
        self._a_kept: tuple[np.ndarray, np.ndarray] | None = None   # A's unchanging rows
        self._zero = np.zeros(problem.nx)
        # whether M's rows outside the workspace's are the problem's own (_rows_template),
        # and the workspace's rows at their full width (the slacks' columns zero): what
        # solve_workspace multiplies, the same product as _ldp_rows' on A's rows
        self._m_template = False
        self._ws_block = np.zeros((problem.workspace_rows.stop - problem.workspace_rows.start,
                                   problem.nx))

    def _ldp_rows(self, a: np.ndarray, bounds: int) -> np.ndarray:
        """M for ``a``: the rows of A R⁻¹ that the problem says change (and all of them
        whenever another row differs from the last call's, or the shape does)."""
        nx, rows = self._rinv.shape[0], self._problem.workspace_rows
        simple = bounds - a.shape[0]
        top, bottom = a[:rows.start], a[rows.stop:]
        kept = self._a_kept
        if (self._m is None or self._m.shape[0] != bounds or not np.array_equal(top, kept[0])
                or not np.array_equal(bottom, kept[1])):
            self._m_template = False
            self._m = np.empty((bounds, nx))
            self._m[:simple] = self._rinv[:simple]
            np.matmul(a, self._rinv, out=self._m[simple:])
            self._a_kept = (top.copy(), bottom.copy())
        else:
            np.matmul(a[rows], self._rinv, out=self._m[simple + rows.start:simple + rows.stop])
        return self._m

    def solve(self, f: np.ndarray, a: np.ndarray, upper: np.ndarray, lower: np.ndarray
              ) -> np.ndarray | None:
        if self._rinv is None:
            return None
        return self._solve_ldp(f, self._ldp_rows(a, upper.shape[0]), upper, lower)

    def solve_workspace(self, f: np.ndarray, a_ws: np.ndarray, upper: np.ndarray,
                        lower: np.ndarray) -> np.ndarray | None:
        """As solve, given of A only the workspace's rows (CueingQP.constraints'
        ``workspace_only``), the rest the problem's own: M's other rows are not compared
        with the last plan's (two array comparisons and a copy of A, 7 % of a plan)."""
        if self._rinv is None:
            return None
        rows, bounds = self._problem.workspace_rows, upper.shape[0]
        if not self._m_template or self._m.shape[0] != bounds:
            m = self._ldp_rows(self._problem.full_rows(a_ws), bounds)
            self._m_template = True
            return self._solve_ldp(f, m, upper, lower)
        simple = bounds - self._problem.general_rows
        block = self._ws_block
        block[:, :a_ws.shape[1]] = a_ws
        np.matmul(block, self._rinv, out=self._m[simple + rows.start:simple + rows.stop])
        return self._solve_ldp(f, self._m, upper, lower)

    def _solve_ldp(self, f: np.ndarray, m: np.ndarray, upper: np.ndarray,
                   lower: np.ndarray) -> np.ndarray | None:
        v = self._rinv.T @ f
        shift = m @ v
        up, lo = upper + shift, lower + shift
        if self._model is None:
            model = self._daqp.Model()
            if model.setup(np.eye(self._zero.size), self._zero, m, up, lo)[0] < 0:
                return None               # no model set up: solve() would raise
            self._model = model
        elif self._model.update(A=m, bupper=up, blower=lo) < 0:
            # refused (bounds that contradict each other): DAQP keeps the last problem's
            # data and would solve that again, its old plan flagged optimal
            self._model = None            # set up afresh at the next plan
            return None
        z, _, flag, _ = self._model.solve()
        return self._rinv @ (np.asarray(z) - v) if flag > 0 else None


class OsqpSolver:
    """OSQP on the same QP in sparse form (the benchmark's comparison), warm-started."""

    name = 'osqp'

    def __init__(self, problem: CueingQP) -> None:
        import osqp
        from scipy import sparse
        self._osqp, self._sparse = osqp, sparse
        self._problem = problem
        self._solver = None
        nv = problem.nx
        self._eye = sparse.identity(nv, format='csc')
        self._nb = nv

    def solve_workspace(self, f, a_ws, upper, lower):
        """As solve, given of A only the workspace's rows (DaqpSolver.solve_workspace)."""
        return self.solve(f, self._problem.full_rows(a_ws), upper, lower)

    def solve(self, f, a, upper, lower):
        sp = self._sparse
        full = sp.vstack([self._eye, sp.csc_matrix(a)], format='csc')
        if self._solver is None:
            self._solver = self._osqp.OSQP()
            self._solver.setup(P=sp.csc_matrix(np.triu(self._problem.hessian)), q=f,
                               A=full, l=lower, u=upper, verbose=False, warm_starting=True,
                               eps_abs=1e-6, eps_rel=1e-6, max_iter=20000,
                               adaptive_rho=True, polishing=False)
        else:
            self._solver.update(q=f, l=lower, u=upper, Ax=full.data)
        r = self._solver.solve(raise_error=False)
        return r.x if r.info.status_val in (1, 2) else None


class ClarabelSolver:
    """Clarabel on the same QP in sparse conic form: [I; A] x ≤ upper and −[I; A] x ≤
    −lower as one nonnegative cone, the rows whose bound is infinite left out.  An
    interior-point method, so no warm start: the benchmark's third family, beside the
    active-set and the first-order one."""

    name = 'clarabel'

    def __init__(self, problem: CueingQP) -> None:
        import clarabel
        from scipy import sparse
        self._clarabel, self._sparse = clarabel, sparse
        self._problem = problem
        self._p = sparse.csc_matrix(np.triu(problem.hessian))
        self._eye = np.eye(problem.nx)
        self._settings = clarabel.DefaultSettings()
        self._settings.verbose = False

    def solve_workspace(self, f, a_ws, upper, lower):
        """As solve, given of A only the workspace's rows (DaqpSolver.solve_workspace)."""
        return self.solve(f, self._problem.full_rows(a_ws), upper, lower)

    def solve(self, f, a, upper, lower):
        cl = self._clarabel
        rows = np.vstack([self._eye, a])
        up, lo = np.isfinite(upper), np.isfinite(lower)
        g = self._sparse.csc_matrix(np.vstack([rows[up], -rows[lo]]))
        b = np.concatenate([upper[up], -lower[lo]])
        solution = cl.DefaultSolver(self._p, f, g, b, [cl.NonnegativeConeT(b.size)],
                                    self._settings).solve()
        return np.asarray(solution.x) if solution.status == cl.SolverStatus.Solved else None


SOLVERS = {'daqp': DaqpSolver, 'osqp': OsqpSolver, 'clarabel': ClarabelSolver}
