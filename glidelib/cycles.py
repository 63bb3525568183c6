r"""Limit cycles of a glider at fixed pitch, continued in pitch from a Hopf point (supplement §6.2).

A periodic orbit of the polar equations (main text 2.7-2.8) is computed as
the solution of a boundary-value problem, not by waiting for a trajectory to
settle, so stable and unstable cycles are found alike.  With the period
:math:`T` scaled out, :math:`s = 2\pi t/T`, the orbit
:math:`x(s) = (\gamma(s), \hat v(s))` solves

.. math::

    \frac{dx}{ds} = \frac{T}{2\pi}\, f(x; \theta), \qquad x(s + 2\pi) = x(s),

discretised by Fourier spectral collocation at :math:`N` equally spaced
points (exponentially accurate for a smooth periodic orbit), with Doedel's
integral phase condition :math:`\int \langle x, \tilde x'\rangle ds = 0`
against the previous orbit :math:`\tilde x`.  The branch is followed by
pseudo-arclength continuation in :math:`(x, T, \theta)`, started from the
normal-form prediction of :func:`glidelib.hopf_analysis`, so that it can pass
folds of cycles.  It stops when the orbit reaches the edge of the valid
angle-of-attack range, shrinks back to a Hopf point, its period grows
without bound, or the requested number of cycles is reached; the reason is
recorded.

Newton's linear systems are dense, (2N + 2) square. Rather than factoring a
new Jacobian at every step (O(N^3), which dominates for the 256-512 points a
spline glider needs), the LU factors of an earlier one precondition GMRES
with the exact Jacobian-vector product (O(N^2)); the factors are renewed only
when GMRES converges slowly, a few times per branch (from 128 points on;
below that a fresh factorisation is the cheaper).

For a planar flow the Floquet multipliers are exactly
:math:`\mu_1 = 1` and :math:`\mu_2 = \exp\int_0^T \operatorname{tr} J\,dt`
(Liouville's formula); :func:`monodromy` checks this against the variational
equations integrated with :func:`scipy.integrate.solve_ivp`.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import LinAlgWarning, lu_factor, lu_solve, solve_triangular

from .bifurcation import HopfPoint
from .curves import AeroCurves
from .hopf import HopfAnalysis, hopf_analysis

__all__ = [
    "LimitCycle",
    "LimitCycleBranch",
    "backward_integration_cycle",
    "limit_cycle_branch",
    "monodromy",
    "NormalFormCheck",
    "normal_form_check",
    "CycleSweep",
    "SweepComparison",
    "brute_force_sweep",
    "compare_with_sweep",
    "load_brute_force_sweep_2017",
    "periodic_orbit",
]


# ----------------------------------------------------------------------------- the field
def _field(curves: AeroCurves, pitch, gamma, v):
    """f, df/dx (N, 2, 2) and df/dpitch of the polar equations, extrapolating the curves."""
    alpha = gamma + pitch
    cl = curves.cl(alpha, outside="extrapolate")
    dcl = curves.cl(alpha, 1, outside="extrapolate")
    cd = curves.cd(alpha, outside="extrapolate")
    dcd = curves.cd(alpha, 1, outside="extrapolate")
    c, s = np.cos(gamma), np.sin(gamma)
    f = np.array([-v * cl + c / v, -(v**2) * cd + s])
    jac = np.empty(gamma.shape + (2, 2))
    jac[..., 0, 0] = -v * dcl - s / v
    jac[..., 0, 1] = -cl - c / v**2
    jac[..., 1, 0] = -(v**2) * dcd + c
    jac[..., 1, 1] = -2.0 * v * cd
    dpitch = np.array([-v * dcl, -(v**2) * dcd])
    return f, jac, dpitch


def _diff_matrix(n: int) -> np.ndarray:
    """Fourier spectral differentiation matrix on n (even) equispaced points of [0, 2 pi)."""
    k = np.arange(n)
    diff = k[:, None] - k[None, :]
    with np.errstate(divide="ignore"):
        d = 0.5 * (-1.0) ** diff / np.tan(diff * np.pi / n)
    d[k, k] = 0.0
    return d


def _resample(values: np.ndarray, n_new: int) -> np.ndarray:
    """Trigonometric interpolation of periodic samples (last axis) onto n_new points."""
    n = values.shape[-1]
    c = np.fft.rfft(values, axis=-1)
    out = np.zeros(values.shape[:-1] + (n_new // 2 + 1,), dtype=complex)
    m = min(c.shape[-1], out.shape[-1])
    out[..., :m] = c[..., :m]
    if n % 2 == 0 and m == c.shape[-1] and n_new > n:
        out[..., m - 1] *= 0.5  # split the Nyquist mode
    return np.fft.irfft(out, n_new, axis=-1) * (n_new / n)


def _trig_extremes(values: np.ndarray) -> tuple[float, float]:
    """Minimum and maximum of the trigonometric interpolant of periodic samples, to ~1e-14.

    Located on a 16x finer grid, then polished by Newton's method on the
    derivative of the Fourier series.
    """
    n = values.size
    c = np.fft.rfft(values) / n
    k = np.arange(c.size)
    wk = np.where((k == 0) | ((n % 2 == 0) & (k == n // 2)), 1.0, 2.0)
    fine = _resample(values, 16 * n)
    idx = np.array([np.argmin(fine), np.argmax(fine)])
    s = 2 * np.pi * idx / (16 * n)
    for _ in range(4):  # Newton on the derivative; quadratic from a start within 2 pi/(32 n)
        e = np.exp(1j * np.outer(s, k))
        d1 = np.real(e * (1j * k * c)) @ wk
        d2 = np.real(e * (-(k**2) * c)) @ wk
        s = s - np.where(d2 != 0, d1 / np.where(d2 != 0, d2, 1.0), 0.0)
    val = np.real(np.exp(1j * np.outer(s, k)) * c) @ wk
    # keep the grid value if Newton wandered off to another extremum
    ok = np.abs(val - fine[idx]) < 1e-3 * (np.ptp(fine) + 1e-300)
    val = np.where(ok, val, fine[idx])
    return float(val[0]), float(val[1])


def _spectral_tail(values: np.ndarray) -> float:
    """Relative size of the upper quarter of the Fourier spectrum: small when the orbit is resolved."""
    c = np.abs(np.fft.rfft(values - values.mean(axis=-1, keepdims=True), axis=-1))
    m = c.shape[-1]
    return float(c[..., 3 * m // 4 :].max() / max(c.max(), 1e-300))


# ----------------------------------------------------------------------------- results
@dataclass(frozen=True, eq=False)
class LimitCycle:
    r"""One periodic orbit at fixed pitch.

    Attributes
    ----------
    pitch : float
        Pitch (rad).
    period : float
        Period in rescaled time.
    gamma_min, gamma_max : float
        Extremes of the glide angle on the orbit (rad), from the trigonometric interpolant.
    t, gamma, v : ndarray
        The orbit sampled at the collocation points over one period.
    floquet_multipliers : ndarray (2,)
        (1, exp(integral of tr J over a period)); see :func:`monodromy`.
    stable : bool
        True if the non-trivial multiplier lies inside the unit circle.
    residual : float
        Largest collocation residual, max abs(dx/dt - f), at the solution.
    """

    pitch: float
    period: float
    gamma_min: float
    gamma_max: float
    t: np.ndarray = field(repr=False)
    gamma: np.ndarray = field(repr=False)
    v: np.ndarray = field(repr=False)
    floquet_multipliers: np.ndarray
    stable: bool
    residual: float

    @property
    def gamma_amplitude(self) -> float:
        """Half the glide-angle range, (gamma_max - gamma_min)/2 (compare (6.43))."""
        return 0.5 * (self.gamma_max - self.gamma_min)

    @property
    def pitch_deg(self) -> float:
        return float(np.rad2deg(self.pitch))

    def alpha_extremes(self) -> tuple[float, float]:
        """Smallest and largest angle of attack on the orbit (rad)."""
        return self.gamma_min + self.pitch, self.gamma_max + self.pitch

    def state(self, n: int = 400):
        """(t, gamma, v) on a fine grid of ``n`` points over one period (trigonometric interpolation)."""
        g = _resample(self.gamma, n)
        v = _resample(self.v, n)
        return np.linspace(0.0, self.period, n, endpoint=False), g, v

    def cartesian(self, n: int = 400):
        """(vx, vz) on a fine grid: vx = v cos gamma, vz = -v sin gamma."""
        _, g, v = self.state(n)
        return v * np.cos(g), -v * np.sin(g)

    def __repr__(self) -> str:
        return (
            f"LimitCycle({'stable' if self.stable else 'unstable'}: pitch {self.pitch_deg:.4f} deg, "
            f"period {self.period:.5g}, gamma {np.rad2deg(self.gamma_min):.3f} to "
            f"{np.rad2deg(self.gamma_max):.3f} deg, multiplier {self.floquet_multipliers[1]:.4g})"
        )


@dataclass(frozen=True, eq=False)
class LimitCycleBranch:
    """A branch of limit cycles continued in pitch from a Hopf point.

    Attributes
    ----------
    cycles : tuple of LimitCycle
        In the order of continuation, starting next to the Hopf point.
    hopf : HopfAnalysis
        The normal form the branch started from.
    reason : str
        Why the continuation stopped, in words.
    """

    cycles: tuple
    hopf: HopfAnalysis
    reason: str

    @property
    def pitch(self) -> np.ndarray:
        return np.array([c.pitch for c in self.cycles])

    @property
    def period(self) -> np.ndarray:
        return np.array([c.period for c in self.cycles])

    @property
    def gamma_min(self) -> np.ndarray:
        return np.array([c.gamma_min for c in self.cycles])

    @property
    def gamma_max(self) -> np.ndarray:
        return np.array([c.gamma_max for c in self.cycles])

    @property
    def gamma_amplitude(self) -> np.ndarray:
        return 0.5 * (self.gamma_max - self.gamma_min)

    @property
    def stable(self) -> np.ndarray:
        return np.array([c.stable for c in self.cycles])

    def __len__(self) -> int:
        return len(self.cycles)

    def __repr__(self) -> str:
        if not self.cycles:
            return f"LimitCycleBranch(no cycles; stopped: {self.reason})"
        p = np.rad2deg(self.pitch)
        amp = np.rad2deg(self.gamma_amplitude)
        ns = int(self.stable.sum())
        return (
            f"LimitCycleBranch({len(self.cycles)} cycles ({ns} stable, {len(self.cycles) - ns} unstable), "
            f"pitch {p.min():.4f} to {p.max():.4f} deg, period {self.period.min():.4g} to "
            f"{self.period.max():.4g}, glide-angle amplitude up to {amp.max():.3f} deg; stopped: {self.reason})"
        )


# ----------------------------------------------------------------------------- collocation
class _Collocation:
    """Residual and Jacobian of the periodic BVP on n collocation points."""

    def __init__(self, curves: AeroCurves, n: int):
        if n % 2 or n < 8:
            raise ValueError(f"the number of collocation points must be even and >= 8, got {n}")
        self.curves = curves
        self.n = n
        self.d = _diff_matrix(n)
        self.lu = None  # LU factors of the last Jacobian factored (reused by _solve)
        self._lu_parts = None  # the linearisation they belong to
        # below 128 points a fresh LU costs less than the GMRES iterations that would avoid it
        self.reuse_from = 128
        self.factorisations = 0
        self._last_parts = None

    def unpack(self, x):
        n = self.n
        return x[:n], x[n : 2 * n], x[2 * n], x[2 * n + 1]

    def residual_jacobian(self, x, ref_dot):
        """Residual (2n + 1) and Jacobian (2n + 1, 2n + 2) of collocation plus phase condition."""
        parts = self._linearisation(x, ref_dot)
        return parts["res"], self._dense_jacobian(parts)[:-1]

    def _linearisation(self, x, ref_dot, extra_row=None):
        """Residual and the pieces of the Jacobian at ``x`` (the dense matrix is only built when factored)."""
        n = self.n
        gamma, v, period, pitch = self.unpack(x)
        f, jac, dp = _field(self.curves, pitch, gamma, v)
        s = period / (2 * np.pi)
        res = np.empty(2 * n + 1)
        res[:n] = self.d @ gamma - s * f[0]
        res[n : 2 * n] = self.d @ v - s * f[1]
        res[2 * n] = (gamma @ ref_dot[0] + v @ ref_dot[1]) / n
        return {"res": res, "f": f, "jac": jac, "dp": dp, "s": s, "ref_dot": ref_dot,
                "row": np.zeros(2 * n + 2) if extra_row is None else extra_row}

    def _dense_jacobian(self, parts):
        """The square Jacobian (2n + 2, 2n + 2): collocation, phase condition and the extra row."""
        n = self.n
        s, jac, f, dp, ref_dot = parts["s"], parts["jac"], parts["f"], parts["dp"], parts["ref_dot"]
        j = np.zeros((2 * n + 2, 2 * n + 2))
        idx = np.arange(n)
        j[:n, :n] = self.d
        j[n : 2 * n, n : 2 * n] = self.d
        j[idx, idx] -= s * jac[:, 0, 0]
        j[idx, n + idx] -= s * jac[:, 0, 1]
        j[n + idx, idx] -= s * jac[:, 1, 0]
        j[n + idx, n + idx] -= s * jac[:, 1, 1]
        j[:n, 2 * n] = -f[0] / (2 * np.pi)
        j[n : 2 * n, 2 * n] = -f[1] / (2 * np.pi)
        j[:n, 2 * n + 1] = -s * dp[0]
        j[n : 2 * n, 2 * n + 1] = -s * dp[1]
        j[2 * n, :n] = ref_dot[0] / n
        j[2 * n, n : 2 * n] = ref_dot[1] / n
        j[2 * n + 1] = parts["row"]
        return j

    def _apply(self, parts, u):
        """The square Jacobian times the vector ``u`` without forming it: O(n^2) (one dense D product)."""
        n = self.n
        s, jac, f, dp, ref_dot = parts["s"], parts["jac"], parts["f"], parts["dp"], parts["ref_dot"]
        ug, uv, ut, up = u[:n], u[n : 2 * n], u[2 * n], u[2 * n + 1]
        out = np.empty_like(u)
        du = self.d @ np.stack([ug, uv], axis=1)
        out[:n] = du[:, 0] - s * (jac[:, 0, 0] * ug + jac[:, 0, 1] * uv + dp[0] * up) - f[0] * (ut / (2 * np.pi))
        out[n : 2 * n] = du[:, 1] - s * (jac[:, 1, 0] * ug + jac[:, 1, 1] * uv + dp[1] * up) - f[1] * (ut / (2 * np.pi))
        out[2 * n] = (ref_dot[0] @ ug + ref_dot[1] @ uv) / n
        out[2 * n + 1] = parts["row"] @ u
        return out

    def _gmres(self, parts, rhs, tol, max_k):
        """GMRES for J u = rhs, right-preconditioned by the stored LU factors; None if not converged."""
        u0 = lu_solve(self.lu, rhs, check_finite=False)
        r0 = rhs - self._apply(parts, u0)
        beta = np.linalg.norm(r0)
        if not np.isfinite(beta):
            return None
        if beta <= tol:
            return u0
        basis = np.empty((max_k + 1, rhs.size))
        precond = np.empty((max_k, rhs.size))
        hess = np.zeros((max_k + 1, max_k))
        cs, sn = np.zeros(max_k), np.zeros(max_k)
        g = np.zeros(max_k + 1)  # the rotated right-hand side beta e1: |g[k+1]| is the residual norm
        g[0] = beta
        basis[0] = r0 / beta
        for k in range(max_k):
            precond[k] = lu_solve(self.lu, basis[k], check_finite=False)
            w = self._apply(parts, precond[k])
            for _ in range(2):  # classical Gram-Schmidt, twice
                h = basis[: k + 1] @ w
                w -= h @ basis[: k + 1]
                hess[: k + 1, k] += h
            norm_w = np.linalg.norm(w)
            for i in range(k):  # apply the earlier Givens rotations to the new column
                hess[i, k], hess[i + 1, k] = (cs[i] * hess[i, k] + sn[i] * hess[i + 1, k],
                                              -sn[i] * hess[i, k] + cs[i] * hess[i + 1, k])
            r = np.hypot(hess[k, k], norm_w)
            if r == 0 or not np.isfinite(r):
                return None
            cs[k], sn[k] = hess[k, k] / r, norm_w / r
            hess[k, k] = r
            g[k + 1] = -sn[k] * g[k]
            g[k] *= cs[k]
            if abs(g[k + 1]) <= tol or norm_w <= 1e-14 * beta:
                y = solve_triangular(hess[: k + 1, : k + 1], g[: k + 1], check_finite=False)
                return u0 + y @ precond[: k + 1]
            basis[k + 1] = w / norm_w
        return None

    def _solve(self, parts, rhs, rtol=1e-7, max_k=20):
        """Solve J u = rhs for the Jacobian described by ``parts``.

        The LU factors of the last Jacobian that was factored are reused as a
        preconditioner of GMRES with the exact Jacobian-vector product
        (:meth:`_apply`, O(n^2)); while the Jacobian changes little
        (successive Newton iterates and successive orbits of a branch) it
        converges in a few iterations to a residual ``rtol`` times that of
        ``rhs``, so Newton's method converges as with exact steps. Only when
        GMRES needs more than ``max_k`` iterations is the Jacobian formed and
        factored again (O(n^3), the expensive part for 256-512 points). Below
        ``self.reuse_from`` points every Jacobian is factored (cheaper there).
        Returns None if the Jacobian is singular.
        """
        if self.lu is not None and parts is self._lu_parts:
            return lu_solve(self.lu, rhs, check_finite=False)
        if self.lu is not None and self.n >= self.reuse_from:
            u = self._gmres(parts, rhs, rtol * np.linalg.norm(rhs), max_k)
            if u is not None:
                return u
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("error", LinAlgWarning)
                self.lu = lu_factor(self._dense_jacobian(parts), check_finite=False)
        except (LinAlgWarning, ValueError, np.linalg.LinAlgError):
            self.lu = self._lu_parts = None
            return None
        self._lu_parts = parts
        self.factorisations += 1
        return lu_solve(self.lu, rhs, check_finite=False)

    @property
    def last_tangent(self):
        """Null vector of the collocation Jacobian at Newton's last linearisation, normalised by its extra row."""
        rhs = np.zeros(2 * self.n + 2)
        rhs[-1] = 1.0
        return self._solve(self._last_parts, rhs, rtol=1e-5)

    def ref_derivative(self, x):
        gamma, v, _, _ = self.unpack(x)
        return np.array([self.d @ gamma, self.d @ v])

    def newton(self, x0, ref_dot, extra_row=None, extra_rhs=None, tol=1e-11, max_iter=12):
        """Newton's method on the collocation system closed by one extra linear equation.

        ``extra_row @ x = extra_rhs``: fixes the pitch (natural parameter) or
        the pseudo-arclength. Stops when the correction, or the next one
        predicted from quadratic convergence, is below ``tol``. Each Newton
        step is solved to a relative residual 1e-7 by :meth:`_solve`, which reuses
        the LU factors of an earlier Jacobian where it can. The branch
        tangent at Newton's last linearisation (``self.last_tangent``: the
        null vector of the collocation Jacobian, normalised by ``extra_row``)
        comes from the same factors.
        """
        x = x0.copy()
        previous = None
        for it in range(1, max_iter + 1):
            parts = self._linearisation(x, ref_dot, extra_row)
            full_res = np.append(parts["res"], extra_row @ x - extra_rhs)
            dx = self._solve(parts, -full_res)
            if dx is None:
                return x, False, it
            self._last_parts = parts
            x = x + dx
            if not np.all(np.isfinite(x)) or np.any(x[self.n : 2 * self.n] <= 0):
                return x, False, it
            size = np.max(np.abs(dx))
            scale = tol * (1 + np.max(np.abs(x[: 2 * self.n])))
            if size < scale or (previous is not None and size < 1e-3 * previous and size**2 / previous < scale):
                return x, True, it
            previous = size
        res = self._linearisation(x, ref_dot)["res"]
        return x, bool(np.max(np.abs(res)) < 1e-9), max_iter

    @staticmethod
    def oriented(t, previous):
        """``t`` normalised and turned to point along ``previous``."""
        t = t / np.linalg.norm(t)
        return -t if t @ previous < 0 else t

    def tangent(self, x, ref_dot, previous):
        """Unit tangent of the solution branch, oriented along ``previous``."""
        _, j = self.residual_jacobian(x, ref_dot)
        full = np.vstack([j, previous])
        rhs = np.zeros(2 * self.n + 2)
        rhs[-1] = 1.0
        return self.oriented(np.linalg.solve(full, rhs), previous)

    def cycle(self, x) -> LimitCycle:
        n = self.n
        gamma, v, period, pitch = self.unpack(x)
        f, jac, _ = _field(self.curves, pitch, gamma, v)
        s = period / (2 * np.pi)
        residual = float(max(np.max(np.abs(self.d @ gamma - s * f[0])), np.max(np.abs(self.d @ v - s * f[1]))) / s)
        # Liouville: the non-trivial multiplier is exp of the integral of the divergence
        trace_mean = float(np.mean(jac[:, 0, 0] + jac[:, 1, 1]))  # spectrally accurate periodic quadrature
        mult = np.array([1.0, np.exp(period * trace_mean)])
        g_min, g_max = _trig_extremes(gamma)
        return LimitCycle(
            pitch=float(pitch),
            period=float(period),
            gamma_min=g_min,
            gamma_max=g_max,
            t=np.linspace(0.0, period, n, endpoint=False),
            gamma=gamma.copy(),
            v=v.copy(),
            floquet_multipliers=mult,
            stable=bool(abs(mult[1]) < 1.0),
            residual=residual,
        )


def _initial_guess(hop: HopfAnalysis, pitch: float, n: int) -> np.ndarray:
    """Normal-form prediction of the orbit at ``pitch`` on the collocation grid."""
    _, g, v = hop.predicted_orbit(pitch, n)
    return np.concatenate([g, v, [hop.period, pitch]])


def periodic_orbit(curves: AeroCurves, pitch: float, guess, *, n: int = 64, tol: float = 1e-11) -> LimitCycle:
    """A periodic orbit at fixed ``pitch`` by Newton's method from a rough guess.

    Parameters
    ----------
    curves : AeroCurves
    pitch : float
        Pitch (rad), held fixed.
    guess : LimitCycle or (t, gamma, v)
        A rough orbit: samples over one period (``t[-1]`` is taken as a
        period estimate ``t[-1] + t[1] - t[0]``), or a cycle to start from.
    n : int
        Collocation points (even).

    Raises
    ------
    RuntimeError
        If Newton's method does not converge (the guess is too far from a cycle).
    """
    if isinstance(guess, LimitCycle):
        t, g, v, period = guess.t, guess.gamma, guess.v, guess.period
    else:
        t, g, v = (np.asarray(a, dtype=float) for a in guess)
        period = float(t[-1] + (t[1] - t[0]) - t[0])
    col = _Collocation(curves, n)
    x0 = np.concatenate([_resample(np.asarray(g), n), _resample(np.asarray(v), n), [period, float(pitch)]])
    ref_dot = col.ref_derivative(x0)
    row = np.zeros(2 * n + 2)
    row[-1] = 1.0
    x, ok, _ = col.newton(x0, ref_dot, row, float(pitch), tol=tol, max_iter=30)
    if not ok:
        raise RuntimeError(
            f"no periodic orbit found near the guess at pitch {np.rad2deg(pitch):.4f} deg "
            "(Newton's method did not converge)"
        )
    return col.cycle(x)


def limit_cycle_branch(
    curves: AeroCurves,
    hopf_point,
    *,
    max_cycles: int = 60,
    start_amplitude: float = np.deg2rad(0.25),
    step: float = 0.01,
    max_step: float = 0.05,
    max_pitch_step: float = np.deg2rad(0.1),
    n: int = 64,
    n_max: int = 512,
    pitch_range=None,
    period_limit: float = 10.0,
    resolution: float = 1e-7,
) -> LimitCycleBranch:
    """Continue the branch of limit cycles born at a Hopf point, in pitch (supplement §6.2).

    Parameters
    ----------
    curves : AeroCurves
    hopf_point : HopfPoint, HopfAnalysis or float
        The Hopf point (or its angle of attack in rad).
    max_cycles : int
        Stop after this many orbits.
    start_amplitude : float
        Glide-angle amplitude (rad) of the first orbit, placed by the normal-form
        prediction (6.42)-(6.43) and then solved exactly.
    step, max_step : float
        Initial and largest pseudo-arclength step (in a norm mixing rad and
        rescaled speed; adapted to Newton's convergence).
    max_pitch_step : float
        Largest pitch change between successive orbits (rad).
    n, n_max : int
        Collocation points at the start, and the most allowed (raised
        automatically, in steps of 3/2 and 4/3 through 64, 96, 128, 192, 256,
        384, 512, ..., when the orbit's Fourier spectrum is not resolved).
    pitch_range : (float, float), optional
        Stop when the pitch leaves this window (rad).
    period_limit : float
        Stop when the period exceeds this multiple of 2 pi/omega (the branch
        is then approaching a homoclinic orbit of a saddle).
    resolution : float
        Largest allowed relative size of the upper quarter of the orbit's
        Fourier spectrum; more points are used above it. For analytic curves
        the spectrum falls off exponentially and 64 points give errors near
        1e-14; cubic splines have jumps in the third derivative at their
        knots, the spectrum then decays only algebraically (about N^-5), and
        1e-7 leaves return errors of order 1e-8 over one period (checked
        against :func:`monodromy` in the tests and the benchmark).

    Returns
    -------
    LimitCycleBranch
        ``cycles`` (each with pitch, period, gamma_min, gamma_max, the orbit,
        floquet_multipliers and stable) and ``reason``.
    """
    hop = hopf_point if isinstance(hopf_point, HopfAnalysis) else hopf_analysis(curves, hopf_point)
    if int(max_cycles) < 1:
        raise ValueError(f"max_cycles must be at least 1, got {max_cycles}")
    prange = (-np.inf, np.inf) if pitch_range is None else tuple(float(p) for p in pitch_range)
    lo, hi = curves.alpha_range
    amp_per_radius = abs(hop.basis[0, 0])
    # first orbit: at the pitch where (6.43) predicts the requested amplitude
    dpitch = (start_amplitude / amp_per_radius) ** 2 / abs(hop.d / hop.a)
    pitch0 = hop.pitch + hop.cycle_side * dpitch
    col = _Collocation(curves, n)
    x = _initial_guess(hop, pitch0, n)
    fix_pitch = np.zeros(2 * n + 2)
    fix_pitch[-1] = 1.0
    ref_dot = col.ref_derivative(x)
    x, ok, _ = col.newton(x, ref_dot, fix_pitch, pitch0, max_iter=30)
    if not ok:
        return LimitCycleBranch((), hop, f"Newton's method found no cycle near the Hopf prediction at pitch "
                                f"{np.rad2deg(pitch0):.4f} deg (the normal form may not hold this far out)")
    first = col.cycle(x)
    a_lo, a_hi = first.alpha_extremes()
    if a_lo < lo or a_hi > hi:
        return LimitCycleBranch((), hop, "the first cycle already leaves the valid angle-of-attack range")
    cycles = [first]
    weights = _weights(n, hop.period)
    tangent = col.tangent(x, col.ref_derivative(x), weights * _direction(n, hop.cycle_side))
    ds = float(step)
    reason = f"reached max_cycles = {max_cycles}"
    shrink = 0
    while len(cycles) < max_cycles:
        # keep the pitch change per step bounded
        if abs(tangent[-1]) * ds > max_pitch_step:
            ds = max_pitch_step / abs(tangent[-1])
        pred = x + ds * tangent
        ref_dot = col.ref_derivative(x)
        row = weights * tangent
        xn, ok, iters = col.newton(pred, ref_dot, row, row @ pred)
        if not ok:
            ds *= 0.5
            if ds < 1e-6:
                reason = (f"continuation failed to converge beyond pitch {np.rad2deg(x[-1]):.4f} deg "
                          "(step size underflow)")
                break
            continue
        cyc = col.cycle(xn)
        a_lo, a_hi = cyc.alpha_extremes()
        if a_lo < lo or a_hi > hi:
            # home in on the edge of the data before stopping (8 halvings of the step in all)
            if shrink < 8:
                ds *= 0.5
                shrink += 1
                continue
            edge = "lower" if a_lo < lo else "upper"
            a_edge = a_lo if a_lo < lo else a_hi
            reason = (f"left the valid angle-of-attack range: beyond pitch {np.rad2deg(x[-1]):.4f} deg the "
                      f"orbit reaches alpha {np.rad2deg(a_edge):.3f} deg, past the {edge} end of the data "
                      f"({np.rad2deg(lo if edge == 'lower' else hi):.3f} deg)")
            break
        # (the count of halvings at the edge is not reset: at most 8 in all, so the approach ends)
        if not prange[0] <= cyc.pitch <= prange[1]:
            reason = f"left the pitch range at pitch {cyc.pitch_deg:.4f} deg"
            break
        if cyc.period > period_limit * hop.period:
            reason = (f"the period grew past {period_limit:g} times 2 pi/omega ({cyc.period:.4g}) at pitch "
                      f"{cyc.pitch_deg:.4f} deg: the cycle is approaching a homoclinic orbit")
            break
        if cyc.gamma_amplitude < 0.5 * start_amplitude and len(cycles) > 3:
            reason = f"the cycle shrank back to an equilibrium (a Hopf point) near pitch {cyc.pitch_deg:.4f} deg"
            cycles.append(cyc)
            break
        tail = _spectral_tail(np.array([cyc.gamma, cyc.v]))
        if tail > resolution:
            n2 = _next_size(col.n)
            if n2 > n_max:
                reason = (f"the orbit at pitch {cyc.pitch_deg:.4f} deg needs more than {n_max} collocation points "
                          "(it is developing sharp corners, e.g. near a homoclinic orbit)")
                break
            x = _refine(x, col.n, n2)
            tangent = _refine(tangent, col.n, n2)
            col = _Collocation(curves, n2)
            weights = _weights(n2, hop.period)
            tangent /= np.linalg.norm(tangent)
            continue
        cycles.append(cyc)
        # the tangent from the LU factors of Newton's last Jacobian (its last row is weights * tangent)
        new_tangent = col.last_tangent
        if new_tangent is None:
            new_tangent = col.tangent(xn, col.ref_derivative(xn), weights * tangent)
        x, tangent = xn, col.oriented(new_tangent, weights * tangent)
        if iters <= 3:
            ds = min(ds * 1.4, max_step)
        elif iters > 6:
            ds *= 0.6
    return LimitCycleBranch(tuple(cycles), hop, reason)


def _weights(n: int, period_scale: float) -> np.ndarray:
    """Weights of the pseudo-arclength norm: orbit values as an RMS, period relative to 2 pi/omega."""
    w = np.full(2 * n + 2, 1.0 / n)
    w[2 * n] = 1.0 / period_scale**2
    w[2 * n + 1] = 1.0
    return w


def _direction(n: int, side: int) -> np.ndarray:
    d = np.zeros(2 * n + 2)
    d[-1] = float(side)
    return d


def _next_size(n: int) -> int:
    """The next number of collocation points: the smallest 2^k or 3 * 2^k above n (steps of 1.5 and 4/3).

    Finer steps than doubling: a spline glider's orbit then gets, e.g., 384
    points rather than 512 when 256 are not enough.
    """
    k = max(int(n).bit_length() - 2, 1)
    return min(m for m in (2**k, 3 * 2 ** (k - 1), 2 ** (k + 1), 3 * 2**k, 2 ** (k + 2)) if m > n)


def _refine(x: np.ndarray, n: int, n2: int) -> np.ndarray:
    return np.concatenate([_resample(x[:n], n2), _resample(x[n : 2 * n], n2), x[2 * n :]])


# ----------------------------------------------------------------------------- checks and the baseline
@dataclass(frozen=True)
class NormalFormCheck:
    """The Hopf normal form's predictions (6.39)-(6.43) against the computed cycles next to the Hopf point.

    Attributes
    ----------
    period_predicted, period_extrapolated : float
        2 pi / omega, and the cycles' period extrapolated to theta-bar (quadratic fit).
    amplitude_ratio : float
        Computed / predicted glide-angle amplitude for the cycle closest to theta-bar.
    exponent : float
        Fitted exponent p of amplitude ~ abs(theta - theta-bar)**p over the nearest cycles (1/2 expected).
    side_predicted, side_found : int
        +1 if cycles exist above theta-bar, -1 below: from -d/a, and from the computed branch.
    stable_predicted, stable_found : bool
        Stability from the sign of a, and from the Floquet multipliers of the nearest cycle.
    n_used : int
        How many cycles the fits used.
    """

    period_predicted: float
    period_extrapolated: float
    amplitude_ratio: float
    exponent: float
    side_predicted: int
    side_found: int
    stable_predicted: bool
    stable_found: bool
    n_used: int

    def __repr__(self) -> str:
        side = {1: "above", -1: "below", 0: "?"}
        return (
            f"NormalFormCheck(period 2pi/omega {self.period_predicted:.5g} vs extrapolated {self.period_extrapolated:.5g}; "
            f"amplitude computed/predicted {self.amplitude_ratio:.4f}; exponent {self.exponent:.4f}; "
            f"side predicted {side[self.side_predicted]}, found {side[self.side_found]}; "
            f"stable predicted {self.stable_predicted}, found {self.stable_found}; {self.n_used} cycles)"
        )


def normal_form_check(branch: LimitCycleBranch, n_near: int = 6) -> NormalFormCheck:
    """Compare the normal-form predictions with the ``n_near`` cycles of ``branch`` closest to the Hopf point."""
    hop = branch.hopf
    if len(branch) < 3:
        raise ValueError("the branch needs at least 3 cycles to compare with the normal form")
    dist = branch.pitch - hop.pitch
    order = np.argsort(np.abs(dist))[: max(3, int(n_near))]
    d, amp, per = dist[order], branch.gamma_amplitude[order], branch.period[order]
    exponent = float(np.polyfit(np.log(np.abs(d)), np.log(amp), 1)[0])
    extrap = float(np.polyfit(d, per, 2)[-1])
    nearest = branch.cycles[order[0]]
    return NormalFormCheck(
        period_predicted=float(hop.period),
        period_extrapolated=extrap,
        amplitude_ratio=float(amp[0] / hop.gamma_amplitude(nearest.pitch)),
        exponent=exponent,
        side_predicted=hop.cycle_side,
        side_found=int(np.sign(np.median(d))),
        stable_predicted=hop.cycle_stable,
        stable_found=nearest.stable,
        n_used=int(order.size),
    )


def monodromy(curves: AeroCurves, cycle: LimitCycle, rtol: float = 1e-11, atol: float = 1e-12):
    """Integrate the orbit and its variational equations over one period with solve_ivp (DOP853).

    An independent check that ``cycle`` is a true periodic orbit and of its
    Floquet multipliers.

    Returns
    -------
    (float, ndarray)
        The return error, the norm of x(T) - x(0), and the eigenvalues of the monodromy matrix.
    """
    pitch = cycle.pitch

    def rhs(_, y):
        g, v = y[0], y[1]
        f, jac, _ = _field(curves, pitch, np.array([g]), np.array([v]))
        m = y[2:].reshape(2, 2)
        return np.concatenate([f[:, 0], (jac[0] @ m).ravel()])

    y0 = np.array([cycle.gamma[0], cycle.v[0], 1.0, 0.0, 0.0, 1.0])
    sol = solve_ivp(rhs, (0.0, cycle.period), y0, method="DOP853", rtol=rtol, atol=atol)
    y = sol.y[:, -1]
    err = float(np.hypot(y[0] - y0[0], y[1] - y0[1]))
    ev = np.linalg.eigvals(y[2:].reshape(2, 2))
    return err, ev[np.argsort(-np.abs(ev - 1.0))[::-1]]


@dataclass(frozen=True)
class BruteForceCycle:
    """Glide-angle extremes after a long backward (or forward) integration: the 2017 method.

    ``left_data_at`` is the time at which the run left the valid angle-of-attack
    range (NaN if it did not); the extremes are then NaN: no cycle was found.
    """

    pitch: float
    gamma_min: float
    gamma_max: float
    duration: float
    left_data_at: float = float("nan")

    @property
    def gamma_amplitude(self) -> float:
        return 0.5 * (self.gamma_max - self.gamma_min)

    def __repr__(self) -> str:
        if np.isfinite(self.left_data_at):
            return (f"BruteForceCycle(pitch {np.rad2deg(self.pitch):.4f} deg: left the data range after "
                    f"{self.left_data_at:.4g} of {self.duration:g} time units)")
        return (
            f"BruteForceCycle(pitch {np.rad2deg(self.pitch):.4f} deg, gamma {np.rad2deg(self.gamma_min):.3f} "
            f"to {np.rad2deg(self.gamma_max):.3f} deg after {self.duration:g} time units)"
        )


def backward_integration_cycle(
    curves: AeroCurves,
    pitch: float,
    start,
    *,
    duration: float = 150.0,
    backward: bool = True,
    tail: float = 0.2,
    samples: int = 20000,
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> BruteForceCycle:
    """The brute-force way to find a cycle: integrate for a long time and read off gamma's extremes.

    Backward in time an unstable cycle attracts, so integrating backward
    from near the equilibrium for ``duration`` time units (150 in the 2017
    analysis) approaches it, if it is slow enough to converge; the extremes
    are taken over the last ``tail`` fraction of the run, sampled at
    ``samples`` times (dense output). The run stops if the angle of attack
    leaves the curves' valid range (recorded in ``left_data_at``). Used as
    the baseline of ``benchmarks/bench_hopf.py`` and for the comparison with
    the 2017 result.

    Parameters
    ----------
    start : (float, float)
        Initial (gamma, v), e.g. just off the equilibrium.
    """
    sign = -1.0 if backward else 1.0
    lo, hi = curves.alpha_range

    def rhs(_, y):
        g = np.array([y[0]])
        f, _, _ = _field(curves, pitch, g, np.array([y[1]]))
        return sign * f[:, 0]

    def leave_low(_, y):
        return y[0] + pitch - lo

    def leave_high(_, y):
        return hi - (y[0] + pitch)

    leave_low.terminal = leave_high.terminal = True
    events = [e for e, edge in ((leave_low, lo), (leave_high, hi)) if np.isfinite(edge)]
    t_eval = np.linspace((1 - tail) * duration, duration, int(samples))
    sol = solve_ivp(rhs, (0.0, duration), np.asarray(start, float), method="DOP853", rtol=rtol, atol=atol,
                    t_eval=t_eval, events=events or None)
    if sol.status == 1:
        left = min(float(te[0]) for te in sol.t_events if te.size)
        return BruteForceCycle(pitch=float(pitch), gamma_min=float("nan"), gamma_max=float("nan"),
                               duration=float(duration), left_data_at=left)
    g = sol.y[0]
    return BruteForceCycle(pitch=float(pitch), gamma_min=float(g.min()), gamma_max=float(g.max()),
                           duration=float(duration))


# ----------------------------------------------------------------------------- the 2017 sweep
@dataclass(frozen=True, eq=False)
class CycleSweep:
    """Glide-angle extremes of cycles at a list of pitches (e.g. the 2017 brute-force result).

    Attributes
    ----------
    pitch, gamma_min, gamma_max : ndarray
        Pitches (rad) at which a cycle was found, and its extreme glide angles (rad).
    pitches_tried : ndarray
        Every pitch that was tried (rad), cycle or not.
    source : str
    """

    pitch: np.ndarray
    gamma_min: np.ndarray
    gamma_max: np.ndarray
    pitches_tried: np.ndarray
    source: str = ""

    @property
    def gamma_amplitude(self) -> np.ndarray:
        return 0.5 * (self.gamma_max - self.gamma_min)

    def __repr__(self) -> str:
        p = np.rad2deg(self.pitch)
        return (
            f"CycleSweep({self.source}: {p.size} cycles at pitches {p.min():.3f} to {p.max():.3f} deg, "
            f"{self.pitches_tried.size} pitches tried, glide-angle amplitude up to "
            f"{np.rad2deg(np.nanmax(self.gamma_amplitude)):.3f} deg)"
        )


def load_brute_force_sweep_2017() -> CycleSweep:
    """The 2017 authors' brute-force limit-cycle sweep for the kinematic squirrel.

    Files ``Bahlman2013/hpitches.txt`` (pitch of each cycle found, rad),
    ``hgammas.txt`` (min and max glide angle on it, rad) and
    ``hopf_pitch.txt`` (the pitches tried), fetched and verified through
    :func:`glidelib.data.fetch`. A computed result, not a measurement.
    """
    from . import data
    from .errors import DataFileError

    try:
        pitch = np.loadtxt(data.fetch("Bahlman2013/hpitches.txt"), ndmin=1)
        gam = np.loadtxt(data.fetch("Bahlman2013/hgammas.txt"), ndmin=2)
        tried = np.loadtxt(data.fetch("Bahlman2013/hopf_pitch.txt"), ndmin=1)
    except ValueError as exc:
        raise DataFileError(f"could not parse the 2017 limit-cycle sweep files: {exc}") from exc
    if gam.shape != (pitch.size, 2):
        raise DataFileError(
            f"hgammas.txt should have two columns (min, max) and one row per pitch of hpitches.txt "
            f"({pitch.size}), but has shape {gam.shape}"
        )
    return CycleSweep(pitch=pitch, gamma_min=gam[:, 0], gamma_max=gam[:, 1], pitches_tried=tried,
                      source="Yeaton et al. (2017) backward integration")


def brute_force_sweep(curves: AeroCurves, pitches, near_gamma: float, *, duration: float = 150.0,
                      offset: float = 1e-3, backward: bool = True, rtol: float = 1e-10,
                      atol: float = 1e-12) -> CycleSweep:
    """The brute-force sweep: at each pitch, integrate from just off the equilibrium and read the extremes.

    Parameters
    ----------
    pitches : array_like
        Pitches (rad).
    near_gamma : float
        Glide angle (rad) used to choose the equilibrium to start from (the
        one closest to it, e.g. the Hopf point's).
    duration, offset, backward, rtol, atol
        Run length, initial offset in gamma from the equilibrium, direction
        and tolerances of :func:`backward_integration_cycle`.
    """
    from .equilibria import equilibria

    out_p, gmin, gmax = [], [], []
    for p in np.atleast_1d(np.asarray(pitches, dtype=float)):
        eqs = equilibria(curves, p)
        if not eqs:
            continue
        eq = min(eqs, key=lambda e: abs(e.gamma - near_gamma))
        try:
            b = backward_integration_cycle(curves, p, (eq.gamma + offset, eq.v), duration=duration,
                                           backward=backward, rtol=rtol, atol=atol)
        except ValueError:
            continue
        out_p.append(p)
        gmin.append(b.gamma_min)  # NaN if the run left the data range
        gmax.append(b.gamma_max)
    return CycleSweep(pitch=np.array(out_p), gamma_min=np.array(gmin), gamma_max=np.array(gmax),
                      pitches_tried=np.atleast_1d(np.asarray(pitches, dtype=float)),
                      source=f"{'backward' if backward else 'forward'} integration for {duration:g} time units")


@dataclass(frozen=True, eq=False)
class SweepComparison:
    """A cycle branch against a sweep at the sweep's pitches (inside the branch's pitch span).

    Attributes
    ----------
    pitch : ndarray
        Sweep pitches where the branch has a cycle (rad).
    amplitude_branch, amplitude_sweep : ndarray
        Glide-angle amplitudes (rad) there, the branch's interpolated in pitch.
    gamma_min_difference, gamma_max_difference : ndarray
        Sweep minus branch (rad).
    outside : ndarray
        Sweep pitches beyond the branch's span (rad).
    """

    pitch: np.ndarray
    amplitude_branch: np.ndarray
    amplitude_sweep: np.ndarray
    gamma_min_difference: np.ndarray
    gamma_max_difference: np.ndarray
    outside: np.ndarray

    @property
    def amplitude_difference(self) -> np.ndarray:
        return self.amplitude_sweep - self.amplitude_branch

    @property
    def largest(self) -> tuple[float, float]:
        """(pitch, sweep minus branch amplitude) where the amplitudes differ most (rad)."""
        i = int(np.argmax(np.abs(self.amplitude_difference)))
        return float(self.pitch[i]), float(self.amplitude_difference[i])

    def __repr__(self) -> str:
        if self.pitch.size == 0:
            return "SweepComparison(no common pitches)"
        p, d = self.largest
        return (
            f"SweepComparison({self.pitch.size} common pitches, {self.outside.size} outside the branch; largest "
            f"amplitude difference {np.rad2deg(d):+.4f} deg at pitch {np.rad2deg(p):.4f} deg; median |difference| "
            f"{np.rad2deg(np.median(np.abs(self.amplitude_difference))):.4f} deg)"
        )


def compare_with_sweep(branch: LimitCycleBranch, sweep: CycleSweep) -> SweepComparison:
    """Interpolate the branch's glide-angle extremes at the sweep's pitches and subtract.

    Uses the part of the branch that is monotonic in pitch from the Hopf point
    (up to the first fold of cycles, if any).
    """
    p = branch.pitch
    if p.size < 2:
        raise ValueError("the branch needs at least 2 cycles to compare with a sweep")
    dp = np.diff(p)
    turn = np.flatnonzero(np.sign(dp) != np.sign(dp[0]))
    stop = p.size if turn.size == 0 else int(turn[0]) + 1
    order = np.argsort(p[:stop])
    pp, gmin, gmax = p[:stop][order], branch.gamma_min[:stop][order], branch.gamma_max[:stop][order]
    inside = (sweep.pitch >= pp[0]) & (sweep.pitch <= pp[-1])
    q = sweep.pitch[inside]
    bmin, bmax = np.interp(q, pp, gmin), np.interp(q, pp, gmax)
    return SweepComparison(
        pitch=q,
        amplitude_branch=0.5 * (bmax - bmin),
        amplitude_sweep=sweep.gamma_amplitude[inside],
        gamma_min_difference=sweep.gamma_min[inside] - bmin,
        gamma_max_difference=sweep.gamma_max[inside] - bmax,
        outside=sweep.pitch[~inside],
    )
