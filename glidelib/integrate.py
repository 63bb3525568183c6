r"""Many glide trajectories at once: a batch Dormand–Prince 5(4) integrator.

A velocity polar diagram (supplement §5) needs a few hundred trajectories of
the rescaled Cartesian equations (main text 2.5–2.6)

.. math::

    \hat v_x' = \hat v\,(-C_L \hat v_z - C_D \hat v_x), \qquad
    \hat v_z' = \hat v\,(C_L \hat v_x - C_D \hat v_z) - 1,

each of which must stop on its own: when its angle of attack
:math:`\alpha = \gamma + \theta` leaves the range of the lift and drag data,
when it leaves the diagram's box, or at ``t_max``.  Looping over
``scipy.integrate.solve_ivp`` spends most of its time in Python overhead, so
:func:`integrate` advances all trajectories together: every step is a
handful of NumPy operations on an ``(n, d)`` array, each trajectory keeping
its own step size, error estimate and stopping state.

The layout follows SciPy's ``integrate._ivp``: the method is data (the
Butcher tableau and the coefficients of its quartic dense output, class
:class:`DormandPrince54`), one vectorised function takes a step
(:func:`dopri_step`), and a driver (:func:`integrate`) controls step sizes,
locates stopping events on the dense output (Illinois root finding), and packs the
result into one frozen :class:`Trajectory` per initial condition.

The package exports the function as ``glidelib.integrate``, which hides this
module's name on the package: reach the module's other names with
``from glidelib.integrate import DormandPrince54, dopri_step``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .curves import AeroCurves

__all__ = [
    "DEFAULT_BOX",
    "REASONS",
    "DormandPrince54",
    "Trajectory",
    "dopri_step",
    "integrate",
]

#: the diagram's box of the supplement §5: ((vx_min, vx_max), (vz_min, vz_max))
DEFAULT_BOX = ((0.0, 1.25), (-1.25, 0.0))

#: why a trajectory stopped
REASONS = {
    "t_max": "reached the end time t_max",
    "alpha_range": "the angle of attack left the range of the lift and drag data",
    "box": "the velocity left the diagram's box",
    "equilibrium": "the acceleration fell below the rest threshold (the glide has settled)",
    "max_steps": "the step budget max_steps ran out",
    "step_size": "the step size became too small (the equations are too stiff or singular here)",
}

# a start this far outside a border (in the event function's units) still counts as on it
_START_TOL = 1e-9
_ROOT_ITERATIONS = 60


class DormandPrince54:
    """The Dormand–Prince 5(4) pair with Shampine's quartic dense output.

    The coefficients are the standard ones (Dormand & Prince 1980; the same
    as ``scipy.integrate.RK45``): ``C`` nodes, ``A`` stage matrix, ``B``
    fifth-order weights, ``E`` difference between the fifth- and the
    embedded fourth-order weights (7 stages: FSAL), ``P`` the matrix of the
    dense output, ``y(t + s h) = y + h K^T P [s, s^2, s^3, s^4]``.
    """

    order = 5
    error_order = 4
    n_stages = 6
    C = np.array([0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1])
    A = np.array(
        [
            [0, 0, 0, 0, 0],
            [1 / 5, 0, 0, 0, 0],
            [3 / 40, 9 / 40, 0, 0, 0],
            [44 / 45, -56 / 15, 32 / 9, 0, 0],
            [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0],
            [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
        ]
    )
    B = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
    E = np.array([-71 / 57600, 0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])
    P = np.array(
        [
            [1, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
            [0, 0, 0, 0],
            [0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
            [0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
            [0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
            [0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
            [0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
        ]
    )


def dopri_step(rhs, y, f, h, method=DormandPrince54):
    """One Dormand–Prince step for a batch of states.

    Parameters
    ----------
    rhs : callable
        ``rhs(y) -> dy/dt`` for an ``(m, d)`` array (autonomous system).
    y, f : ndarray (m, d)
        States and ``rhs(y)``.
    h : ndarray (m,)
        Each state's step size (positive).
    method : class
        A tableau with ``A``, ``B``, ``E`` (and ``n_stages``), e.g. :class:`DormandPrince54`.

    Returns
    -------
    y_new, f_new : ndarray (m, d)
        Fifth-order solution after the step and ``rhs(y_new)``.
    error : ndarray (m, d)
        Local error estimate (fifth minus fourth order).
    k : ndarray (n_stages + 1, m, d)
        The stages, for the dense output.
    """
    s = method.n_stages
    m, d = y.shape
    k = np.empty((s + 1, m, d))
    k[0] = f
    flat = k.reshape(s + 1, m * d)
    hcol = h[:, None]
    for i in range(1, s):
        dy = (method.A[i, :i] @ flat[:i]).reshape(m, d)
        k[i] = rhs(y + hcol * dy)
    y_new = y + hcol * (method.B @ flat[:s]).reshape(m, d)
    f_new = rhs(y_new)
    k[s] = f_new
    error = hcol * (method.E @ flat).reshape(m, d)
    return y_new, f_new, error, k


def _dense(y0, h, k, s, method=DormandPrince54):
    """Dense output at fractions ``s`` of the steps: y0 (m, d), h (m,), k (7, m, d), s (m, ...)."""
    q = np.einsum("kmd,kj->mdj", k, method.P)  # (m, d, 4)
    s = np.asarray(s, dtype=float)
    powers = np.stack([s, s**2, s**3, s**4], axis=-1)  # (m, ..., 4)
    extra = s.ndim - 1
    qq = q.reshape(q.shape[:1] + (1,) * extra + q.shape[1:])  # (m, ..., d, 4)
    yy = y0.reshape(y0.shape[:1] + (1,) * extra + y0.shape[1:])
    hh = h.reshape(h.shape + (1,) * (extra + 1))
    return yy + hh * np.einsum("m...dj,m...j->m...d", qq, powers)


@dataclass(frozen=True, eq=False)
class Trajectory:
    """One integrated glide.

    Attributes
    ----------
    t : ndarray
        Times (rescaled); decreasing from 0 for a backward integration.
    vx, vz : ndarray
        Rescaled velocity components at ``t``.
    reason : str
        Why it stopped, a key of :data:`REASONS`: ``"t_max"``,
        ``"alpha_range"``, ``"box"``, ``"equilibrium"``, ``"max_steps"`` or
        ``"step_size"``. The last point lies on the border that stopped it
        (located on the dense output).
    x, z : ndarray or None
        Rescaled positions, when asked for (``positions=True``).
    direction : int
        +1 forward, -1 backward in time.
    """

    t: np.ndarray
    vx: np.ndarray
    vz: np.ndarray
    reason: str
    x: np.ndarray | None = None
    z: np.ndarray | None = None
    direction: int = 1

    @property
    def end(self) -> np.ndarray:
        """The last state (vx, vz)."""
        return np.array([self.vx[-1], self.vz[-1]])

    @property
    def start(self) -> np.ndarray:
        """The initial state (vx, vz)."""
        return np.array([self.vx[0], self.vz[0]])

    @property
    def duration(self) -> float:
        """Length of the time interval covered, ``abs(t[-1] - t[0])``."""
        return float(abs(self.t[-1] - self.t[0]))

    def __len__(self) -> int:
        return int(self.t.size)

    def __repr__(self) -> str:
        way = "forward" if self.direction > 0 else "backward"
        return (
            f"Trajectory({way}, {self.t.size} points, t {self.t[0] + 0.0:.4g} to {self.t[-1] + 0.0:.4g}, "
            f"(vx, vz) ({self.vx[0]:.4f}, {self.vz[0]:.4f}) -> ({self.vx[-1]:.4f}, "
            f"{self.vz[-1]:.4f}), stopped: {self.reason})"
        )


def _velocity_rhs(curves: AeroCurves, pitch: float):
    # within a step the stages may poke past the data range: extrapolate there,
    # the stopping events then put the trajectory's end on the border
    def accel(vx, vz):
        v = np.hypot(vx, vz)
        alpha = pitch - np.arctan2(vz, vx)
        c_l = curves.cl(alpha, outside="extrapolate")
        c_d = curves.cd(alpha, outside="extrapolate")
        return v * (-c_l * vz - c_d * vx), v * (c_l * vx - c_d * vz) - 1.0

    return accel


def _check_v0(v0, positions):
    y = np.asarray(v0, dtype=float)
    if y.ndim == 1:
        y = y[None, :]
    want = 4 if positions else 2
    if y.ndim != 2 or y.shape[1] not in (2, want):
        raise ValueError(
            "initial conditions must be an (n, 2) array of (vx, vz)"
            + (" or an (n, 4) array of (vx, vz, x, z)" if positions else "")
            + f"; got shape {np.shape(v0)}"
        )
    if not np.all(np.isfinite(y)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(y), axis=1))[0])
        raise ValueError(f"initial condition {bad} contains NaN or infinite values: {y[bad].tolist()}")
    if positions and y.shape[1] == 2:
        y = np.concatenate([y, np.zeros_like(y)], axis=1)
    return y


def integrate(
    curves: AeroCurves,
    pitch: float,
    v0,
    t_max: float = 30.0,
    *,
    direction: int = 1,
    backward: bool = False,
    positions: bool = False,
    box=DEFAULT_BOX,
    stop_outside_alpha: bool = True,
    rest_threshold: float | None = None,
    rtol: float = 1e-9,
    atol: float = 1e-11,
    first_step: float | None = None,
    max_steps: int = 20000,
) -> tuple[Trajectory, ...]:
    """Integrate many glides at once, each stopping on its own (supplement §5).

    Parameters
    ----------
    curves : AeroCurves
    pitch : float
        Pitch angle theta in radians.
    v0 : array_like, shape (n, 2) or (n, 4)
        Initial rescaled velocities (vx, vz); with ``positions=True`` also
        (vx, vz, x, z) (positions default to 0).
    t_max : float or array_like (n,)
        Longest rescaled time to integrate (the supplement uses 30), one
        for all or one per initial condition.
    direction : {1, -1}
        Forward (+1) or backward (-1) in time.
    backward : bool
        Shorthand for ``direction=-1``.
    positions : bool
        Also integrate the position, x' = vx, z' = vz (rescaled, eq. 2.1).
    box : ((vx_min, vx_max), (vz_min, vz_max)) or None
        Stop when the velocity leaves this box; None: no box.
    stop_outside_alpha : bool
        Stop where alpha = gamma + theta leaves ``curves.alpha_range``
        (the curves are extrapolated only within a step, to locate the border).
    rest_threshold : float, optional
        Also stop (reason ``"equilibrium"``) once the acceleration
        magnitude falls below this value.
    rtol, atol : float
        Relative and absolute tolerances of the local error (RMS norm over
        the components, as in SciPy). The defaults put end points within
        1e-6 of a DOP853 reference at rtol=1e-10, atol=1e-12.
    first_step : float, optional
        Initial step; by default chosen per trajectory (Hairer, Nørsett & Wanner).
    max_steps : int
        Accepted plus rejected steps allowed per trajectory.

    Returns
    -------
    tuple of Trajectory
        One per initial condition, in input order. Initial conditions
        already outside a border stop at once with that border's reason.
    """
    if backward:
        direction = -1
    if direction not in (1, -1):
        raise ValueError(f"direction must be +1 (forward) or -1 (backward), got {direction}")
    pitch = float(pitch)
    if not np.isfinite(pitch):
        raise ValueError(f"pitch must be a finite angle in radians, got {pitch}")
    t_end = np.asarray(t_max, dtype=float)
    if not np.all((t_end > 0) & np.isfinite(t_end)):
        raise ValueError(f"t_max must be a positive finite time (or one per initial condition), got {t_max}")
    if not (rtol > 0 and atol > 0):
        raise ValueError("rtol and atol must be positive")
    y0 = _check_v0(v0, positions)
    n, d = y0.shape
    if t_end.ndim == 1 and t_end.shape != (n,) or t_end.ndim > 1:
        raise ValueError(f"t_max must be one time or one per initial condition ({n}), got shape {t_end.shape}")
    t_end = np.broadcast_to(t_end, (n,)).copy()
    sign = float(direction)
    accel = _velocity_rhs(curves, pitch)

    def rhs(y):
        ax, az = accel(y[:, 0], y[:, 1])
        out = np.empty_like(y)
        out[:, 0] = ax
        out[:, 1] = az
        if d == 4:
            out[:, 2:] = y[:, :2]
        if sign < 0:
            np.negative(out, out=out)
        return out

    # --- stopping events: g(y) >= 0 inside; stop where one turns negative
    names: list[str] = []
    lo, hi = curves.alpha_range
    use_alpha = stop_outside_alpha and np.isfinite(lo)
    use_alpha_hi = stop_outside_alpha and np.isfinite(hi)
    if use_alpha:
        names.append("alpha_range")
    if use_alpha_hi:
        names.append("alpha_range")
    if box is not None:
        (bx0, bx1), (bz0, bz1) = box
        if not (bx0 < bx1 and bz0 < bz1):
            raise ValueError(f"box must be ((vx_min, vx_max), (vz_min, vz_max)) with min < max, got {box}")
        names += ["box"] * 4
    if rest_threshold is not None:
        names.append("equilibrium")

    def events(y):
        vx, vz = y[..., 0], y[..., 1]
        g = []
        if use_alpha or use_alpha_hi:
            alpha = pitch - np.arctan2(vz, vx)
            if use_alpha:
                g.append(alpha - lo)
            if use_alpha_hi:
                g.append(hi - alpha)
        if box is not None:
            g += [vx - bx0, bx1 - vx, vz - bz0, bz1 - vz]
        if rest_threshold is not None:
            ax, az = accel(vx, vz)
            g.append(np.hypot(ax, az) - rest_threshold)
        return np.stack(g, axis=-1) if g else np.zeros(vx.shape + (0,))

    n_ev = len(names)
    reasons = np.array([""] * n, dtype=object)
    s_now = np.zeros(n)  # elapsed |t|
    y = y0.copy()
    g_prev = events(y)
    outside = g_prev < -_START_TOL
    started_out = np.any(outside, axis=1)
    for i in np.flatnonzero(started_out):
        reasons[i] = names[int(np.flatnonzero(outside[i])[0])]
    g_prev = np.maximum(g_prev, 0.0)

    f = np.zeros_like(y)
    active = np.flatnonzero(~started_out)
    if active.size:
        f[active] = rhs(y[active])
    h = np.zeros(n)
    if active.size:
        h[active] = _initial_step(rhs, y[active], f[active], rtol, atol, t_end[active]) if first_step is None else float(first_step)
    steps = np.zeros(n, dtype=int)
    rejected_last = np.zeros(n, dtype=bool)

    rec_i = [np.arange(n)]
    rec_s = [np.zeros(n)]
    rec_y = [y0.copy()]
    err_exp = -1.0 / (DormandPrince54.error_order + 1)

    while active.size:
        ya, fa = y[active], f[active]
        remaining = t_end[active] - s_now[active]
        ha = np.minimum(h[active], remaining)
        y_new, f_new, err, k = dopri_step(rhs, ya, fa, ha)
        scale = atol + rtol * np.maximum(np.abs(ya), np.abs(y_new))
        err_norm = np.sqrt(np.mean((err / scale) ** 2, axis=1))
        ok = np.isfinite(err_norm) & np.all(np.isfinite(y_new), axis=1)
        accept = ok & (err_norm <= 1.0)
        steps[active] += 1

        # step-size update (as in SciPy's RK45)
        with np.errstate(divide="ignore", invalid="ignore"):
            fac = np.where(err_norm == 0, 10.0, 0.9 * err_norm**err_exp)
        fac = np.where(ok, fac, 0.2)
        grow = np.where(rejected_last[active], np.minimum(1.0, fac), np.minimum(10.0, fac))
        h_next = np.where(accept, ha * np.maximum(0.2, grow), ha * np.clip(fac, 0.2, 1.0))
        rejected_last[active] = ~accept
        h[active] = h_next

        done = np.zeros(active.size, dtype=bool)
        if np.any(accept):
            ia = np.flatnonzero(accept)
            g_new = events(y_new[ia]) if n_ev else np.zeros((ia.size, 0))
            crossed = (g_prev[active[ia]] >= 0) & (g_new < 0)
            hit = np.any(crossed, axis=1)
            s_end = s_now[active[ia]] + ha[ia]
            y_end = y_new[ia].copy()
            if np.any(hit):
                ih = np.flatnonzero(hit)
                frac, which = _locate(events, ya[ia[ih]], ha[ia[ih]], k[:, ia[ih]], crossed[ih],
                                      g_prev[active[ia[ih]]], g_new[ih])
                y_end[ih] = _dense(ya[ia[ih]], ha[ia[ih]], k[:, ia[ih]], frac)
                s_end[ih] = s_now[active[ia[ih]]] + frac * ha[ia[ih]]
                for j, w in zip(ih, which):
                    reasons[active[ia[j]]] = names[w]
                done[ia[ih]] = True
            glob = active[ia]
            y[glob] = y_end
            f[glob] = f_new[ia]
            s_now[glob] = s_end
            g_prev[glob] = g_new
            at_end = ~hit & (s_end >= t_end[glob] * (1 - 1e-13))
            for j in np.flatnonzero(at_end):
                reasons[glob[j]] = "t_max"
            done[ia[at_end]] = True
            rec_i.append(glob)
            rec_s.append(s_end)
            rec_y.append(y_end)

        a_idx = active
        budget = steps[a_idx] >= max_steps
        tiny = h[a_idx] < 1e-14 * np.maximum(1.0, s_now[a_idx])
        for j in np.flatnonzero(~done & budget):
            reasons[a_idx[j]] = "max_steps"
        for j in np.flatnonzero(~done & ~budget & tiny):
            reasons[a_idx[j]] = "step_size"
        done |= budget | tiny
        active = a_idx[~done]

    idx = np.concatenate(rec_i)
    order = np.argsort(idx, kind="stable")
    counts = np.bincount(idx, minlength=n)
    s_all = np.concatenate(rec_s)[order]
    y_all = np.concatenate(rec_y)[order]
    splits = np.cumsum(counts)[:-1]
    out = []
    for i, (si, yi) in enumerate(zip(np.split(s_all, splits), np.split(y_all, splits))):
        out.append(
            Trajectory(
                t=sign * si,
                vx=yi[:, 0].copy(),
                vz=yi[:, 1].copy(),
                reason=str(reasons[i]),
                x=yi[:, 2].copy() if d == 4 else None,
                z=yi[:, 3].copy() if d == 4 else None,
                direction=int(direction),
            )
        )
    return tuple(out)


def _rms(x, scale):
    return np.sqrt(np.mean((x / scale) ** 2, axis=1))


def _initial_step(rhs, y, f, rtol, atol, t_max):
    """Per-trajectory first step (Hairer, Nørsett & Wanner, Solving ODEs I, II.4), vectorised."""
    scale = atol + np.abs(y) * rtol
    d0, d1 = _rms(y, scale), _rms(f, scale)
    h0 = np.where((d0 < 1e-5) | (d1 < 1e-5), 1e-6, 0.01 * d0 / np.where(d1 == 0, 1, d1))
    h0 = np.minimum(h0, t_max)
    f1 = rhs(y + h0[:, None] * f)
    d2 = _rms(f1 - f, scale) / h0
    big = np.maximum(d1, d2)
    h1 = np.where(big <= 1e-15, np.maximum(1e-6, h0 * 1e-3), (0.01 / np.where(big == 0, 1, big)) ** 0.2)
    return np.minimum(100 * h0, h1)


def _locate(events, y0, h, k, crossed, g0, g1, method=DormandPrince54):
    """First crossing in each step of the events that turned negative, on the dense output.

    The root of each crossing event is bracketed in the fraction ``s`` of the
    step by ``g(0) >= 0 > g(1)`` and refined by the Illinois variant of
    regula falsi (superlinear, never leaves the bracket), vectorised over all
    crossings; the earliest root of each step wins.

    Returns the fraction of the step (m,) and the index of the event (m,).
    """
    m, n_ev = crossed.shape
    rows, cols = np.nonzero(crossed)
    q = np.einsum("kmd,kj->mdj", k, method.P)[rows]  # (p, d, 4)
    yy, hh = y0[rows], h[rows][:, None]

    def g_at(sf):
        powers = np.stack([sf, sf * sf, sf**3, sf**4], axis=-1)
        y = yy + hh * np.einsum("pdj,pj->pd", q, powers)
        return events(y)[np.arange(rows.size), cols]

    a = np.zeros(rows.size)
    b = np.ones(rows.size)
    ga = np.maximum(g0[rows, cols], 0.0)
    gb = g1[rows, cols]
    for _ in range(_ROOT_ITERATIONS):
        width = b - a
        if np.all((np.abs(width) < 1e-15) | (np.abs(gb) < 1e-15)):
            break
        denom = gb - ga
        c = np.where(denom != 0, b - gb * width / np.where(denom != 0, denom, 1.0), 0.5 * (a + b))
        c = np.clip(c, np.minimum(a, b), np.maximum(a, b))
        gc = g_at(c)
        flip = gc * gb < 0
        # Illinois: when the same end is kept twice, halve its value
        ga = np.where(flip, gb, 0.5 * ga)
        a = np.where(flip, b, a)
        b, gb = c, gc
        exact = gc == 0
        a = np.where(exact, c, a)
    root = b  # the latest iterate: |g| is at round-off level there
    frac = np.full((m, n_ev), np.inf)
    frac[rows, cols] = root
    which = np.argmin(frac, axis=1)
    return frac[np.arange(m), which], which
