r"""Kinematic lift and drag curves from flying-squirrel glides (supplement §4).

The pipeline, one function per step:

1. :func:`load_squirrel_trials` reads the digitised glides of Bahlman et al.
   (2013) (x, z in metres; 60 Hz for trials 1-7, 125 Hz from trial 8 on);
2. :func:`select_trials` keeps the long glides that start near the launch
   and end near the landing tree (the supplement's filters, thresholds as
   arguments);
3. :func:`moving_window_derivative` differentiates positions (and then
   velocities) by a least-squares straight line over a moving window whose
   half-width grows from the ends of the record (:func:`smooth_trial`);
4. :func:`force_coefficients` turns velocity and acceleration into the
   equivalent lift and drag coefficients (the force balance of §4, with
   pitch 0 so that alpha = gamma);
5. :func:`bin_coefficients` averages them in glide-angle bins and gives the
   mean and variance of C_L/C_D by the delta method (:func:`ratio_moments`);
6. :func:`fit_kinematic_curves` fits cubic smoothing splines to the bin
   means; :func:`kinematic_curves` runs it all on the published data and
   :func:`kinematic_squirrel` makes the catalogue's "kinematic squirrel".

Around it: synthetic glides to check how well the method recovers known
curves (:func:`simulate_glide`, :func:`recovery_table`,
:func:`recovery_study`) and a bootstrap over trials (:func:`bootstrap_curves`).

Angles are in radians; velocities and accelerations in this module are
dimensional (m/s, m/s^2) because the measurements are.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from typing import Callable, Sequence

import numpy as np

from . import data
from .curves import AeroCurves
from .equilibria import equilibria
from .errors import DataFileError
from .gliders import Glider, register_glider
from .model import dimensional_cartesian_rhs

__all__ = [
    "SQUIRREL_FILE",
    "SquirrelParameters",
    "AVERAGE_SQUIRREL",
    "frame_rate",
    "SquirrelTrial",
    "load_squirrel_trials",
    "TrialSelection",
    "trial_selection",
    "select_trials",
    "moving_window_derivative",
    "SmoothedTrial",
    "smooth_trial",
    "lift_drag",
    "force_coefficients",
    "CoefficientSamples",
    "coefficient_samples",
    "ratio_moments",
    "ratio_moments_monte_carlo",
    "glide_angle_bins",
    "BinnedCoefficients",
    "bin_coefficients",
    "KinematicCurves",
    "fit_kinematic_curves",
    "per_trial_curves",
    "kinematic_curves",
    "kinematic_samples",
    "SyntheticGlide",
    "kinematic_squirrel",
    "KINEMATIC_SQUIRREL_PITCHES_DEG",
    "glide_rhs",
    "simulate_glide",
    "synthetic_trials",
    "add_position_noise",
    "RecoveryTable",
    "recovery_table",
    "RecoveryStudy",
    "recovery_study",
    "BootstrapResult",
    "bootstrap_curves",
    "symbolic_force_balance",
    "symbolic_ratio_moments",
]

SQUIRREL_FILE = "Bahlman2013/Bahlman rsif20120794supp2.xls"
#: pitches (deg) of the kinematic squirrel's polar diagrams (paper figure 7c)
KINEMATIC_SQUIRREL_PITCHES_DEG = (0.0, 6.0)
_DEFAULT_EDGES_DEG = (10.0, 44.0, 2.0)


# ---------------------------------------------------------------------------
# the animal
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class SquirrelParameters:
    """The 'equivalent' average squirrel of the 2017 analysis (SI units).

    Attributes
    ----------
    mass : kg; area : planform area S in m^2; chord : c in m;
    rho : air density in kg/m^3; g : gravitational acceleration in m/s^2.
    """

    mass: float = 0.0927
    area: float = 0.0154
    chord: float = 0.169
    rho: float = 1.204
    g: float = 9.81

    @property
    def epsilon(self) -> float:
        """Glide parameter rho c S / (2 m) (supplement 2.4)."""
        return self.rho * self.chord * self.area / (2.0 * self.mass)

    @property
    def velocity_unit(self) -> float:
        """sqrt(c g / epsilon), m/s per rescaled velocity unit (2.1)."""
        return float(np.sqrt(self.chord * self.g / self.epsilon))

    def __repr__(self) -> str:
        return (
            f"SquirrelParameters(m {self.mass:.4g} kg, S {self.area:.4g} m^2, c {self.chord:.4g} m, "
            f"rho {self.rho:.4g} kg/m^3, g {self.g:.4g} m/s^2; epsilon {self.epsilon:.4g})"
        )


AVERAGE_SQUIRREL = SquirrelParameters()


# ---------------------------------------------------------------------------
# the trials
# ---------------------------------------------------------------------------


def frame_rate(trial: int) -> float:
    """Frame rate (Hz) of a Bahlman et al. (2013) trial: 60 for trials 1-7, 125 from trial 8."""
    trial = int(trial)
    if trial < 1:
        raise ValueError(f"trials are numbered from 1, got {trial}")
    return 60.0 if trial <= 7 else 125.0


@dataclass(frozen=True, eq=False)
class SquirrelTrial:
    """One digitised glide.

    Attributes
    ----------
    trial : int
        Trial number of the data file (1 to 60).
    t : ndarray
        Time since the first recorded frame, s.
    x, z : ndarray
        Horizontal and vertical position, m (z negative below the launch).
    """

    trial: int
    t: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    z: np.ndarray = field(repr=False)

    @property
    def n(self) -> int:
        return int(self.t.size)

    @property
    def frame_rate(self) -> float:
        return 1.0 / float(self.t[1] - self.t[0]) if self.n > 1 else float("nan")

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    def __repr__(self) -> str:
        return (
            f"SquirrelTrial({self.trial}: {self.n} frames at {self.frame_rate:.0f} Hz, "
            f"x {self.x[0]:.2f} to {self.x[-1]:.2f} m, z {self.z[0]:.2f} to {self.z[-1]:.2f} m)"
        )


def _column_values(sheet, col: int) -> np.ndarray:
    """Numbers of a column below the header; empty cells -> NaN."""
    import xlrd

    types = sheet.col_types(col)[1:]
    values = sheet.col_values(col)[1:]
    return np.array(
        [v if ty in (xlrd.XL_CELL_NUMBER,) else np.nan for v, ty in zip(values, types)], dtype=float
    )


def _strip_padding(x: np.ndarray, z: np.ndarray, trial: int):
    """Drop the trailing padding: empty cells and the block of (0, 0) rows after them.

    In the published sheet a short record is followed by empty cells and then
    by a block of zeros at the bottom of the sheet; a record that reaches the
    zero block directly ends in zeros only.  Everything after the last row
    that holds a real (non-empty, not (0, 0)) position is padding.
    """
    filled = np.isfinite(x) & np.isfinite(z)
    real = filled & ~((x == 0.0) & (z == 0.0))
    if not real.any():
        raise DataFileError(f"trial {trial} of {SQUIRREL_FILE!r} holds no positions")
    last = int(np.flatnonzero(real)[-1]) + 1
    if not filled[:last].all():
        bad = int(np.flatnonzero(~filled[:last])[0])
        raise DataFileError(
            f"trial {trial} of {SQUIRREL_FILE!r} has an empty cell inside its record "
            f"(frame {bad}); is this the published file?"
        )
    return x[:last], z[:last]


@lru_cache(maxsize=2)
def _load_trials_cached(name: str) -> tuple[SquirrelTrial, ...]:
    import re

    import xlrd

    path = data.fetch(name)
    try:
        sheet = xlrd.open_workbook(str(path)).sheet_by_name("Sheet1")
    except Exception as exc:  # xlrd raises several types
        raise DataFileError(
            f"{name!r} could not be read as an Excel sheet ({type(exc).__name__}: {exc})"
        ) from None
    header = [str(h).strip("' ") for h in sheet.row_values(0)]
    pattern = re.compile(r"Caribou_Trial_(\d+)_([XZ])values")
    columns: dict[int, dict[str, int]] = {}
    for col, h in enumerate(header):
        m = pattern.fullmatch(h)
        if m:
            columns.setdefault(int(m.group(1)), {})[m.group(2)] = col
    if not columns:
        raise DataFileError(f"{name!r} has no 'Caribou_Trial_NN_Xvalues' columns")
    trials = []
    for number in sorted(columns):
        cols = columns[number]
        if set(cols) != {"X", "Z"}:
            raise DataFileError(f"trial {number} of {name!r} lacks its X or Z column")
        x, z = _strip_padding(_column_values(sheet, cols["X"]), _column_values(sheet, cols["Z"]), number)
        t = np.arange(x.size) / frame_rate(number)
        for arr in (t, x, z):
            arr.setflags(write=False)
        trials.append(SquirrelTrial(number, t, x, z))
    return tuple(trials)


def load_squirrel_trials(name: str = SQUIRREL_FILE) -> tuple[SquirrelTrial, ...]:
    """Every glide of the Bahlman et al. (2013) data supplement (supplement §4).

    The sheet holds one X and one Z column per trial (60 trials; the
    supplement speaks of 59).  Each column ends in empty cells and a block of
    zeros that pad short records to the sheet's length; both are removed
    (a record that fills the sheet, trial 19, has no padding).  Times follow
    the frame rates of the original study: 60 Hz for trials 1-7, 125 Hz from
    trial 8 on.

    Returns
    -------
    tuple of SquirrelTrial
        Sorted by trial number; arrays are read-only.
    """
    return _load_trials_cached(name)


@dataclass(frozen=True, eq=False)
class TrialSelection:
    """Which trials pass the start and end filters, and why the others fail.

    Attributes
    ----------
    trial, x_start, z_start, x_end : ndarray
        Per trial: number, first recorded position (m) and last horizontal position (m).
    start_ok, end_ok : ndarray of bool
        Whether the first position is within the limits, and the end in range.
    settings : dict
        The thresholds used.
    """

    trial: np.ndarray
    x_start: np.ndarray
    z_start: np.ndarray
    x_end: np.ndarray
    start_ok: np.ndarray
    end_ok: np.ndarray
    settings: dict = field(default_factory=dict)

    @property
    def passed(self) -> np.ndarray:
        """Numbers of the trials that pass both filters."""
        return self.trial[self.start_ok & self.end_ok]

    def table(self, only_long: bool = True, min_x_end: float = 12.0) -> str:
        """A text table (rounded) of the trials; by default only glides ending beyond ``min_x_end`` m."""
        rows = ["trial  x_start  z_start   x_end  start  end   used"]
        for i in range(self.trial.size):
            if only_long and self.x_end[i] < min_x_end:
                continue
            used = self.start_ok[i] and self.end_ok[i]
            rows.append(
                f"{self.trial[i]:5d}  {self.x_start[i]:7.2f}  {self.z_start[i]:7.2f}  {self.x_end[i]:6.2f}"
                f"  {'ok' if self.start_ok[i] else 'no':>5}  {'ok' if self.end_ok[i] else 'no':>3}"
                f"  {'yes' if used else '':>4}"
            )
        return "\n".join(rows)

    def __repr__(self) -> str:
        p = ", ".join(str(int(t)) for t in self.passed)
        return f"TrialSelection({self.passed.size} of {self.trial.size} trials pass: {p})"


def trial_selection(
    trials: Sequence[SquirrelTrial],
    *,
    max_start_x: float = 3.8,
    max_start_drop: float = 2.0,
    end_x: tuple[float, float] = (16.0, 18.5),
    launch: tuple[float, float] = (0.0, 0.0),
) -> TrialSelection:
    """Apply the supplement's filters (§4) and report per trial.

    A trial passes if its first recorded position lies within ``max_start_x``
    metres horizontally and ``max_start_drop`` metres vertically of the
    launch point, and its last horizontal position lies in ``end_x``.
    """
    lo, hi = (float(v) for v in end_x)
    if not lo < hi:
        raise ValueError(f"end_x must be (low, high) with low < high, got {end_x}")
    x0 = np.array([tr.x[0] for tr in trials]) - launch[0]
    z0 = np.array([tr.z[0] for tr in trials]) - launch[1]
    xe = np.array([tr.x[-1] for tr in trials]) - launch[0]
    start_ok = (np.abs(x0) <= max_start_x) & (np.abs(z0) <= max_start_drop)
    end_ok = (xe >= lo) & (xe <= hi)
    return TrialSelection(
        trial=np.array([tr.trial for tr in trials], dtype=int),
        x_start=x0,
        z_start=z0,
        x_end=xe,
        start_ok=start_ok,
        end_ok=end_ok,
        settings=dict(max_start_x=max_start_x, max_start_drop=max_start_drop, end_x=(lo, hi)),
    )


def select_trials(
    trials: Sequence[SquirrelTrial],
    *,
    max_start_x: float = 3.8,
    max_start_drop: float = 2.0,
    end_x: tuple[float, float] = (16.0, 18.5),
    launch: tuple[float, float] = (0.0, 0.0),
    exclude: Sequence[int] = (),
) -> tuple[SquirrelTrial, ...]:
    """The trials that pass the supplement's start and end filters (§4).

    Parameters
    ----------
    trials : sequence of SquirrelTrial
    max_start_x, max_start_drop : float
        The first recorded position must lie within these distances (m),
        horizontally and vertically, of ``launch``.
    end_x : (float, float)
        Range (m) of the last horizontal position (the landing tree is 18 m away).
    launch : (float, float)
        Jump point (x, z), m; the data's origin.
    exclude : sequence of int
        Trial numbers to drop in addition.

    Returns
    -------
    tuple of SquirrelTrial
        The data set as written gives 15 trials (the supplement says 14).
    """
    sel = trial_selection(
        trials, max_start_x=max_start_x, max_start_drop=max_start_drop, end_x=end_x, launch=launch
    )
    keep = set(int(t) for t in sel.passed) - set(int(t) for t in exclude)
    return tuple(tr for tr in trials if tr.trial in keep)


# ---------------------------------------------------------------------------
# derivatives
# ---------------------------------------------------------------------------


def _window_bounds(n: int, window: int):
    half = window // 2
    i = np.arange(n)
    return np.maximum(i - half, 0), np.minimum(i + half + 1, n)


def moving_window_derivative(t, y, window: int = 81) -> np.ndarray:
    r"""Slope of a least-squares straight line through a moving window (supplement §4).

    For sample :math:`i` the window holds samples
    :math:`j \in [\max(0, i-h),\, \min(n-1, i+h)]` with :math:`h =` ``window // 2``:
    centred and full-size in the interior, cut to the samples that exist near
    the ends, so that it grows from :math:`h+1` samples at either end of the
    record to ``window`` samples :math:`h` samples in.  The derivative at
    :math:`t_i` is the slope of the line fitted to the window,

    .. math::

        \dot y_i = \frac{\sum_j (t_j - \bar t)(y_j - \bar y)}{\sum_j (t_j - \bar t)^2},

    (the slope of a line is the same wherever it is evaluated).  All window
    sums come from cumulative sums, so the cost is O(n) and there is no loop
    over samples.

    Parameters
    ----------
    t : array_like, shape (n,)
        Strictly increasing sample times.
    y : array_like, shape (n,) or (n, m)
        Samples (columns are differentiated independently).
    window : int
        Full window length in samples, odd and at least 3 (81 = 0.64 s at 125 Hz).

    Returns
    -------
    ndarray, shape of ``y``
        The derivative dy/dt at every sample.

    Raises
    ------
    ValueError
        If the window is not an odd integer >= 3, if the record has fewer
        samples than the window (the window could never reach full size),
        or if t is not strictly increasing or the data are not finite.
    """
    if isinstance(window, bool) or int(window) != window or window < 3 or window % 2 == 0:
        raise ValueError(
            f"window must be an odd whole number of samples, at least 3 (e.g. 81), got {window!r}"
        )
    window = int(window)
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.ndim != 1:
        raise ValueError(f"t must be a 1-d array of times, got shape {t.shape}")
    n = t.size
    if y.shape[:1] != (n,) or y.ndim > 2:
        raise ValueError(f"y must have shape ({n},) or ({n}, m) to match t, got {y.shape}")
    if n < window:
        raise ValueError(
            f"the record has {n} samples, fewer than the moving window of {window} samples "
            f"it must be differentiated with; use a shorter window (odd, >= 3) or leave "
            f"this trial out"
        )
    if not np.all(np.isfinite(t)) or not np.all(np.isfinite(y)):
        raise ValueError("t and y must be finite (remove empty or NaN samples first)")
    if np.any(np.diff(t) <= 0):
        raise ValueError("t must increase strictly (sort the samples by time)")
    lo, hi = _window_bounds(n, window)
    tc = t - t.mean()
    yc = y - y.mean(axis=0)
    tt = tc if y.ndim == 1 else tc[:, None]

    def wsum(a):
        c = np.concatenate([np.zeros((1,) + a.shape[1:]), np.cumsum(a, axis=0)])
        return c[hi] - c[lo]

    cnt = (hi - lo).astype(float)
    s_t, s_tt = wsum(tc), wsum(tc * tc)
    s_y, s_ty = wsum(yc), wsum(tt * yc)
    if y.ndim == 2:
        cnt, s_t, s_tt = cnt[:, None], s_t[:, None], s_tt[:, None]
    return (cnt * s_ty - s_t * s_y) / (cnt * s_tt - s_t * s_t)


@dataclass(frozen=True, eq=False)
class SmoothedTrial:
    """A trial with the moving-window velocities and accelerations (SI units).

    Attributes
    ----------
    trial : int
    t, x, z : ndarray
        The measured record.
    vx, vz : ndarray
        Velocity, m/s (first pass, on the positions).
    ax, az : ndarray
        Acceleration, m/s^2 (second pass, on the velocities).
    window : int
    """

    trial: int
    t: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    z: np.ndarray = field(repr=False)
    vx: np.ndarray = field(repr=False)
    vz: np.ndarray = field(repr=False)
    ax: np.ndarray = field(repr=False)
    az: np.ndarray = field(repr=False)
    window: int = 81

    @property
    def gamma(self) -> np.ndarray:
        """Glide angle -atan2(vz, vx), rad."""
        return -np.arctan2(self.vz, self.vx)

    @property
    def speed(self) -> np.ndarray:
        return np.hypot(self.vx, self.vz)

    def rescaled_velocity(self, params: "SquirrelParameters" = None):
        """The velocity in the rescaled units of the model (2.1): (vx, vz) / sqrt(c g / epsilon)."""
        u = (params or AVERAGE_SQUIRREL).velocity_unit
        return self.vx / u, self.vz / u

    def __repr__(self) -> str:
        g = np.rad2deg(self.gamma)
        return (
            f"SmoothedTrial({self.trial}: window {self.window}, speed {self.speed.min():.3g} to "
            f"{self.speed.max():.3g} m/s, glide angle {g.min():.3g} to {g.max():.3g} deg)"
        )


def smooth_trial(trial, window: int = 81) -> SmoothedTrial:
    """Velocity and acceleration of a trial by two moving-window passes (supplement §4).

    The first pass differentiates the positions; the second differentiates
    the velocities of the first.  ``trial`` is a :class:`SquirrelTrial` (or
    anything with ``trial``, ``t``, ``x``, ``z``).
    """
    xz = np.column_stack([trial.x, trial.z])
    try:
        v = moving_window_derivative(trial.t, xz, window)
    except ValueError as exc:
        raise ValueError(f"trial {trial.trial}: {exc}") from None
    a = moving_window_derivative(trial.t, v, window)
    return SmoothedTrial(trial.trial, trial.t, trial.x, trial.z, v[:, 0], v[:, 1], a[:, 0], a[:, 1], window)


# ---------------------------------------------------------------------------
# force balance
# ---------------------------------------------------------------------------


def lift_drag(vx, vz, ax, az, mass: float = AVERAGE_SQUIRREL.mass, g: float = AVERAGE_SQUIRREL.g):
    r"""Equivalent lift and drag forces (N) from velocity and acceleration (supplement §4).

    With the glide angle :math:`\gamma = -\operatorname{atan2}(v_z, v_x)`,
    lift along :math:`(\sin\gamma, \cos\gamma)` (normal to the velocity)
    and drag along :math:`(-\cos\gamma, \sin\gamma)` (against it), Newton's
    law :math:`m\mathbf a = \mathbf F_L + \mathbf F_D - mg\,\hat{\mathbf z}`
    projected on these two directions gives

    .. math::

        F_L = m(a_x\sin\gamma + a_z\cos\gamma + g\cos\gamma), \qquad
        F_D = m(-a_x\cos\gamma + a_z\sin\gamma + g\sin\gamma).

    Returns
    -------
    lift, drag : ndarray
    """
    vx, vz, ax, az = (np.asarray(a, dtype=float) for a in (vx, vz, ax, az))
    gamma = -np.arctan2(vz, vx)
    s, c = np.sin(gamma), np.cos(gamma)
    lift = mass * (ax * s + az * c + g * c)
    drag = mass * (-ax * c + az * s + g * s)
    return lift, drag


def force_coefficients(vx, vz, ax, az, params: SquirrelParameters = AVERAGE_SQUIRREL):
    r"""Glide angle and the equivalent C_L, C_D (supplement §4).

    :math:`C_{L,D} = F_{L,D} / (\tfrac12 \rho v^2 S)` with the forces of
    :func:`lift_drag`.  With body pitch 0 the angle of attack equals the
    glide angle, so these are :math:`C_L(\gamma)` and :math:`C_D(\gamma)`.

    Returns
    -------
    gamma, cl, cd : ndarray
    """
    vx, vz = np.asarray(vx, dtype=float), np.asarray(vz, dtype=float)
    lift, drag = lift_drag(vx, vz, ax, az, params.mass, params.g)
    q = 0.5 * params.rho * (vx**2 + vz**2) * params.area
    return -np.arctan2(vz, vx), lift / q, drag / q


@dataclass(frozen=True, eq=False)
class CoefficientSamples:
    """C_L and C_D at every sample of some smoothed trials (pitch 0: alpha = gamma).

    Attributes
    ----------
    trial : ndarray of int
        The trial each sample comes from.
    gamma, cl, cd, speed : ndarray
        Glide angle (rad), coefficients, speed (m/s).
    """

    trial: np.ndarray = field(repr=False)
    gamma: np.ndarray = field(repr=False)
    cl: np.ndarray = field(repr=False)
    cd: np.ndarray = field(repr=False)
    speed: np.ndarray = field(repr=False)

    @property
    def trials(self) -> tuple[int, ...]:
        return tuple(int(t) for t in np.unique(self.trial))

    def of_trial(self, trial: int) -> "CoefficientSamples":
        keep = self.trial == trial
        return CoefficientSamples(*(getattr(self, f)[keep] for f in ("trial", "gamma", "cl", "cd", "speed")))

    def __repr__(self) -> str:
        return f"CoefficientSamples({self.gamma.size} samples from {len(self.trials)} trials)"


def coefficient_samples(smoothed: Sequence[SmoothedTrial], params: SquirrelParameters = AVERAGE_SQUIRREL):
    """Concatenate the glide angle, C_L and C_D of smoothed trials into one :class:`CoefficientSamples`."""
    parts = []
    for s in smoothed:
        gamma, cl, cd = force_coefficients(s.vx, s.vz, s.ax, s.az, params)
        parts.append((np.full(gamma.size, s.trial), gamma, cl, cd, s.speed))
    if not parts:
        raise ValueError("no smoothed trials given")
    return CoefficientSamples(*(np.concatenate([p[k] for p in parts]) for k in range(5)))


# ---------------------------------------------------------------------------
# moments of a ratio and binning
# ---------------------------------------------------------------------------


def ratio_moments(mean_x, mean_y, var_x, var_y, cov_xy):
    r"""Delta-method (Taylor) mean and variance of a ratio X/Y (supplement §4, corrected).

    Expanding :math:`f(x, y) = x/y` about the means to second order and
    taking expectations gives

    .. math::

        E[X/Y] \approx \frac{\mu_X}{\mu_Y} - \frac{\operatorname{cov}(X,Y)}{\mu_Y^2}
        + \frac{\mu_X \operatorname{var}(Y)}{\mu_Y^3},

    and to first order

    .. math::

        \operatorname{var}(X/Y) \approx \frac{\operatorname{var}X}{\mu_Y^2}
        - \frac{2\mu_X \operatorname{cov}(X,Y)}{\mu_Y^3}
        + \frac{\mu_X^2 \operatorname{var}Y}{\mu_Y^4}.

    The supplement prints :math:`E[C_L/C_D]` instead of
    :math:`E[C_L]/E[C_D]` as the first term on the right of the mean, which
    makes the formula circular; the variance is as printed.  Vectorised.
    """
    mx, my, vx, vy, cxy = (np.asarray(a, dtype=float) for a in (mean_x, mean_y, var_x, var_y, cov_xy))
    mean = mx / my - cxy / my**2 + mx * vy / my**3
    var = vx / my**2 - 2.0 * mx * cxy / my**3 + mx**2 * vy / my**4
    return mean, var


def ratio_moments_monte_carlo(mean_x, mean_y, var_x, var_y, cov_xy, n: int = 1_000_000, seed: int = 0):
    """Monte-Carlo mean and variance of X/Y for bivariate normal (X, Y) with the given moments.

    An independent check of :func:`ratio_moments` (seeded).  Returns
    ``(mean, var, standard_error_of_mean)``.
    """
    rng = np.random.default_rng(seed)
    cov = np.array([[var_x, cov_xy], [cov_xy, var_y]], dtype=float)
    xy = rng.multivariate_normal([mean_x, mean_y], cov, size=int(n))
    r = xy[:, 0] / xy[:, 1]
    return float(r.mean()), float(r.var(ddof=1)), float(r.std(ddof=1) / np.sqrt(r.size))


def glide_angle_bins(start_deg: float = 10.0, stop_deg: float = 44.0, step_deg: float = 2.0) -> np.ndarray:
    """Bin edges in radians from ``start_deg`` to ``stop_deg`` in ``step_deg`` steps (10-44 by 2: 17 bins)."""
    if not (step_deg > 0 and stop_deg > start_deg):
        raise ValueError("need step_deg > 0 and stop_deg > start_deg")
    n = int(round((stop_deg - start_deg) / step_deg))
    if not np.isclose(start_deg + n * step_deg, stop_deg):
        raise ValueError(f"{stop_deg} - {start_deg} deg is not a whole number of {step_deg} deg steps")
    return np.deg2rad(start_deg + step_deg * np.arange(n + 1))


@dataclass(frozen=True, eq=False)
class BinnedCoefficients:
    """Per glide-angle bin statistics of the kinematic C_L and C_D.

    Bins are half-open, ``[edge_k, edge_k+1)``.  Standard deviations,
    variances and the covariance use ``ddof = 1``; bins with fewer than two
    samples have NaN there, empty bins NaN everywhere.

    Attributes
    ----------
    edges : ndarray (n_bins + 1,)
        Bin edges, rad.
    count : ndarray of int
    gamma_mean, gamma_std : ndarray
        Mean and spread of the glide angles in the bin, rad.
    cl_mean, cl_std, cd_mean, cd_std, cov : ndarray
        Moments of C_L and C_D in the bin and their covariance.
    ratio_mean, ratio_var : ndarray
        Delta-method mean and variance of C_L/C_D (:func:`ratio_moments`).
    ratio_sample_mean : ndarray
        Plain average of the per-sample ratios, for comparison.
    """

    edges: np.ndarray
    count: np.ndarray
    gamma_mean: np.ndarray
    gamma_std: np.ndarray
    cl_mean: np.ndarray
    cl_std: np.ndarray
    cd_mean: np.ndarray
    cd_std: np.ndarray
    cov: np.ndarray
    ratio_mean: np.ndarray
    ratio_var: np.ndarray
    ratio_sample_mean: np.ndarray

    @property
    def centers(self) -> np.ndarray:
        return 0.5 * (self.edges[1:] + self.edges[:-1])

    @property
    def ratio_std(self) -> np.ndarray:
        return np.sqrt(self.ratio_var)

    @property
    def filled(self) -> np.ndarray:
        """Mask of bins with at least one sample."""
        return self.count > 0

    def table(self) -> str:
        """Rounded text table, one row per bin (angles in degrees)."""
        rows = ["  bin [deg]      n  gamma   C_L mean  C_L std  C_D mean  C_D std  L/D mean  L/D std"]
        lo, hi = np.rad2deg(self.edges[:-1]), np.rad2deg(self.edges[1:])
        for k in range(self.count.size):
            rows.append(
                f"{lo[k]:5.0f}-{hi[k]:<5.0f} {self.count[k]:6d}  {np.rad2deg(self.gamma_mean[k]):5.2f}"
                f"   {self.cl_mean[k]:7.4f}  {self.cl_std[k]:7.4f}   {self.cd_mean[k]:7.4f}  {self.cd_std[k]:7.4f}"
                f"   {self.ratio_mean[k]:7.4f}  {self.ratio_std[k]:7.4f}"
            )
        return "\n".join(rows)

    def __repr__(self) -> str:
        lo, hi = np.rad2deg(self.edges[[0, -1]])
        return (
            f"BinnedCoefficients({self.count.size} bins {lo:.0f} to {hi:.0f} deg, "
            f"{int(self.filled.sum())} filled, {int(self.count.sum())} samples)"
        )


def bin_coefficients(gamma, cl=None, cd=None, edges=None) -> BinnedCoefficients:
    """Bin C_L and C_D by glide angle and take per-bin moments (supplement §4, figure 2).

    Parameters
    ----------
    gamma, cl, cd : array_like
        Glide angle (rad) and coefficients of every sample (a
        :class:`CoefficientSamples` can be passed as ``gamma`` alone).
    edges : array_like, optional
        Bin edges in rad, increasing; default 10 to 44 deg in 2 deg steps.

    Returns
    -------
    BinnedCoefficients
    """
    if isinstance(gamma, CoefficientSamples):
        gamma, cl, cd = gamma.gamma, gamma.cl, gamma.cd
    gamma, cl, cd = (np.asarray(a, dtype=float).ravel() for a in (gamma, cl, cd))
    if not (gamma.size == cl.size == cd.size):
        raise ValueError("gamma, cl and cd must have the same length")
    edges = glide_angle_bins(*_DEFAULT_EDGES_DEG) if edges is None else np.asarray(edges, dtype=float)
    if edges.ndim != 1 or edges.size < 2 or np.any(np.diff(edges) <= 0):
        raise ValueError("edges must be at least two strictly increasing angles (rad)")
    ok = np.isfinite(gamma) & np.isfinite(cl) & np.isfinite(cd)
    gamma, cl, cd = gamma[ok], cl[ok], cd[ok]
    nb = edges.size - 1
    k = np.searchsorted(edges, gamma, side="right") - 1
    inside = (k >= 0) & (k < nb)
    k, gamma, cl, cd = k[inside], gamma[inside], cl[inside], cd[inside]
    n = np.bincount(k, minlength=nb).astype(float)

    def mean(a):
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.bincount(k, a, minlength=nb) / n

    g_m, l_m, d_m = mean(gamma), mean(cl), mean(cd)

    def comoment(a, am, b, bm):
        # centred per bin (two-pass) for accuracy; ddof = 1
        s = np.bincount(k, (a - am[k]) * (b - bm[k]), minlength=nb)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(n > 1, s / (n - 1), np.nan)

    g_v = comoment(gamma, g_m, gamma, g_m)
    l_v = comoment(cl, l_m, cl, l_m)
    d_v = comoment(cd, d_m, cd, d_m)
    c_v = comoment(cl, l_m, cd, d_m)
    r_m, r_v = ratio_moments(l_m, d_m, l_v, d_v, c_v)
    return BinnedCoefficients(
        edges=edges,
        count=n.astype(int),
        gamma_mean=g_m,
        gamma_std=np.sqrt(g_v),
        cl_mean=l_m,
        cl_std=np.sqrt(l_v),
        cd_mean=d_m,
        cd_std=np.sqrt(d_v),
        cov=c_v,
        ratio_mean=r_m,
        ratio_var=r_v,
        ratio_sample_mean=mean(cl / cd),
    )


# ---------------------------------------------------------------------------
# curves
# ---------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class KinematicCurves:
    """Spline fits to the binned kinematic coefficients.

    Attributes
    ----------
    binned : BinnedCoefficients
    curves : AeroCurves
        C_L and C_D as functions of alpha (= gamma at pitch 0), valid from
        the first to the last filled bin's mean glide angle.
    k, s : spline degree and FITPACK smoothing factor (angles in rad).
    trials : tuple of int
        The trials that went in.
    window : int
        Moving-window length used.
    """

    binned: BinnedCoefficients
    curves: AeroCurves
    k: int
    s: float
    trials: tuple[int, ...] = ()
    window: int = 81

    def __repr__(self) -> str:
        lo, hi = self.curves.alpha_range_deg
        return (
            f"KinematicCurves({len(self.trials)} trials, window {self.window}, "
            f"{int(self.binned.filled.sum())} bins, spline k={self.k} s={self.s:g}, "
            f"alpha {lo:.2f} to {hi:.2f} deg)"
        )


def fit_kinematic_curves(
    binned: BinnedCoefficients,
    k: int = 3,
    s: float = 1e-4,
    min_count: int = 2,
    trials: Sequence[int] = (),
    window: int = 81,
    label: str = "kinematic squirrel",
) -> KinematicCurves:
    """Cubic smoothing splines through the bin means (supplement §4; paper figure 7a).

    The splines go through the points (mean glide angle of the bin, mean
    C_L) and (mean glide angle, mean C_D) of every bin holding at least
    ``min_count`` samples, with FITPACK smoothing ``s`` (1e-4, the small
    value of the 2017 analysis, with angles in radians).
    """
    use = binned.count >= min_count
    if use.sum() <= k:
        raise ValueError(
            f"only {int(use.sum())} glide-angle bins hold at least {min_count} samples; a spline of "
            f"degree {k} needs at least {k + 1}"
        )
    curves = AeroCurves.fit(
        binned.gamma_mean[use], binned.cl_mean[use], binned.cd_mean[use], k=k, s=s, label=label
    )
    return KinematicCurves(binned, curves, k, float(s), tuple(int(t) for t in trials), int(window))


def per_trial_curves(
    samples: CoefficientSamples, k: int = 3, s: float = 1e-4, min_count: int = 2, edges=None
) -> dict[int, KinematicCurves]:
    """Curves from each trial alone (bins and splines as for the pooled data; paper figure 7d, e).

    Trials whose samples fill too few bins for a spline of degree ``k`` are left out.
    """
    out = {}
    for t in samples.trials:
        one = samples.of_trial(t)
        binned = bin_coefficients(one, edges=edges)
        try:
            out[t] = fit_kinematic_curves(binned, k=k, s=s, min_count=min_count, trials=(t,),
                                          label=f"kinematic squirrel, trial {t}")
        except ValueError:
            continue
    return out


def _pipeline(trials, window, edges, k, s, params) -> tuple[KinematicCurves, CoefficientSamples]:
    smoothed = [smooth_trial(tr, window) for tr in trials]
    samples = coefficient_samples(smoothed, params)
    binned = bin_coefficients(samples, edges=edges)
    kc = fit_kinematic_curves(binned, k=k, s=s, trials=[tr.trial for tr in trials], window=window)
    return kc, samples


@lru_cache(maxsize=8)
def _kinematic_curves_cached(window, exclude, k, s):
    trials = select_trials(load_squirrel_trials(), exclude=exclude)
    return _pipeline(trials, window, None, k, s, AVERAGE_SQUIRREL)


def kinematic_curves(window: int = 81, exclude: Sequence[int] = (), k: int = 3, s: float = 1e-4) -> KinematicCurves:
    """The whole §4 pipeline on the published glides: the kinematic squirrel's curves.

    Loads the trials, keeps those passing :func:`select_trials` (minus
    ``exclude``), smooths them with ``window``, bins from 10 to 44 deg and
    fits splines (``k``, ``s``).  Cached.
    """
    return _kinematic_curves_cached(int(window), tuple(sorted(int(e) for e in exclude)), int(k), float(s))[0]


def kinematic_samples(window: int = 81, exclude: Sequence[int] = ()) -> CoefficientSamples:
    """The per-sample glide angles and coefficients behind :func:`kinematic_curves`."""
    return _kinematic_curves_cached(int(window), tuple(sorted(int(e) for e in exclude)), 3, 1e-4)[1]


def kinematic_squirrel() -> Glider:
    """The catalogue's "kinematic squirrel": splines to the binned kinematic C_L, C_D (pitches 0 and 6 deg)."""
    kc = kinematic_curves()
    b = kc.binned
    use = b.count >= 2
    return Glider(
        name="kinematic squirrel",
        curves=kc.curves,
        alpha_cl=b.gamma_mean[use],
        cl=b.cl_mean[use],
        alpha_cd=b.gamma_mean[use],
        cd=b.cd_mean[use],
        pitches=tuple(np.deg2rad(KINEMATIC_SQUIRREL_PITCHES_DEG)),
        source=f"Bahlman et al. (2013) glides, {len(kc.trials)} trials, reanalysed as in supplement §4",
        note="cubic smoothing spline (s = 1e-4) through glide-angle bin means, pitch 0 so alpha = gamma",
    )


register_glider("kinematic squirrel", kinematic_squirrel)


# ---------------------------------------------------------------------------
# synthetic glides
# ---------------------------------------------------------------------------


def glide_rhs(curves: AeroCurves, vx, vz, pitch: float = 0.0, params: SquirrelParameters = AVERAGE_SQUIRREL,
              outside="raise"):
    r"""Dimensional accelerations (m/s^2) of a glider with curves C_L, C_D.

    .. math::

        a_x = \frac{\rho S v}{2m}(-C_L v_z - C_D v_x), \qquad
        a_z = \frac{\rho S v}{2m}(C_L v_x - C_D v_z) - g,

    with the coefficients at :math:`\alpha = \gamma + \theta`; in the
    rescaled variables this is the model's Cartesian system (main text 2.5-2.6).
    """
    return dimensional_cartesian_rhs(curves, pitch, vx, vz, params.mass, params.area, params.rho,
                                     params.g, outside=outside)


@dataclass(frozen=True, eq=False)
class SyntheticGlide:
    """A simulated glide sampled like a trial (noise-free unless noise was added)."""

    trial: int
    t: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    z: np.ndarray = field(repr=False)
    vx: np.ndarray = field(repr=False)
    vz: np.ndarray = field(repr=False)
    noise: float = 0.0

    @property
    def n(self) -> int:
        return int(self.t.size)

    def __repr__(self) -> str:
        return (
            f"SyntheticGlide({self.trial}: {self.n} samples, x {self.x[0]:.2f} to {self.x[-1]:.2f} m, "
            f"noise {100 * self.noise:.1f} cm)"
        )


def _held(curves: AeroCurves):
    """The curves continued by their edge values outside the valid range (a known 'truth' everywhere)."""
    lo, hi = curves.alpha_range

    def cl(alpha):
        return curves.cl(np.clip(alpha, lo, hi), outside="nan")

    def cd(alpha):
        return curves.cd(np.clip(alpha, lo, hi), outside="nan")

    return cl, cd


def simulate_glide(
    curves: AeroCurves,
    position,
    velocity,
    duration: float,
    rate: float = 125.0,
    pitch: float = 0.0,
    params: SquirrelParameters = AVERAGE_SQUIRREL,
    trial: int = 0,
    beyond: str = "hold",
    rtol: float = 1e-10,
    atol: float = 1e-10,
) -> SyntheticGlide:
    """Integrate a dimensional glide with :func:`scipy.integrate.solve_ivp` and sample it at ``rate`` Hz.

    Parameters
    ----------
    curves : AeroCurves
    position, velocity : (float, float)
        Initial (x, z) in m and (vx, vz) in m/s.
    duration : float
        Length of the record, s.
    beyond : {'hold', 'stop'}
        What happens when the angle of attack leaves the curves' range:
        ``'hold'`` keeps C_L and C_D at their values at the nearer end of the
        range (so the synthetic animal has known coefficients at every
        angle, and the glide runs for the whole ``duration``); ``'stop'``
        ends the record there.
    """
    from scipy.integrate import solve_ivp

    if beyond not in ("hold", "stop"):
        raise ValueError(f"beyond must be 'hold' or 'stop', got {beyond!r}")
    lo, hi = curves.alpha_range
    cl_f, cd_f = _held(curves)
    k = 0.5 * params.rho * params.area / params.mass

    def rhs(_, s):
        vx, vz = s[2], s[3]
        v = np.hypot(vx, vz)
        alpha = -np.arctan2(vz, vx) + pitch
        cl, cd = cl_f(alpha), cd_f(alpha)
        return [vx, vz, k * v * (-cl * vz - cd * vx), k * v * (cl * vx - cd * vz) - params.g]

    events = ()
    if beyond == "stop":
        a0 = -np.arctan2(velocity[1], velocity[0]) + pitch
        if not lo <= a0 <= hi:
            raise ValueError(
                f"the launch angle of attack {np.rad2deg(a0):.2f} deg is outside the curves' range "
                f"({np.rad2deg(lo):.2f} to {np.rad2deg(hi):.2f} deg)"
            )

        def leave_low(_, s):
            return -np.arctan2(s[3], s[2]) + pitch - lo

        def leave_high(_, s):
            return hi - (-np.arctan2(s[3], s[2]) + pitch)

        for ev in (leave_low, leave_high):
            ev.terminal = True
            ev.direction = -1
        events = (leave_low, leave_high)
    t_eval = np.arange(int(np.floor(duration * rate + 1e-9)) + 1) / rate
    sol = solve_ivp(
        rhs, (0.0, t_eval[-1]), [position[0], position[1], velocity[0], velocity[1]],
        method="DOP853", t_eval=t_eval, events=events or None, rtol=rtol, atol=atol,
    )
    if sol.status < 0:
        raise RuntimeError(f"the glide simulation failed: {sol.message}")
    x, z, vx, vz = sol.y
    return SyntheticGlide(int(trial), sol.t, x, z, vx, vz)


def synthetic_trials(
    curves: AeroCurves,
    smoothed: Sequence[SmoothedTrial],
    rate: float = 125.0,
    params: SquirrelParameters = AVERAGE_SQUIRREL,
) -> tuple[SyntheticGlide, ...]:
    """One noise-free synthetic glide per real trial, launched like it (pitch 0).

    Each starts at the trial's first recorded position with the trial's
    smoothed first velocity and lasts as long as the record.  Outside the
    curves' range the coefficients are held at their edge values
    (``beyond='hold'`` of :func:`simulate_glide`).
    """
    return tuple(
        simulate_glide(curves, (s.x[0], s.z[0]), (s.vx[0], s.vz[0]), float(s.t[-1] - s.t[0]), rate, 0.0,
                       params, s.trial)
        for s in smoothed
    )


def add_position_noise(glides: Sequence[SyntheticGlide], sigma: float, rng) -> tuple[SyntheticGlide, ...]:
    """Copies of the glides with independent Gaussian noise (standard deviation ``sigma`` m) on x and z."""
    rng = np.random.default_rng(rng)
    out = []
    for g in glides:
        out.append(
            SyntheticGlide(g.trial, g.t, g.x + sigma * rng.standard_normal(g.n),
                           g.z + sigma * rng.standard_normal(g.n), g.vx, g.vz, float(sigma))
        )
    return tuple(out)


@dataclass(frozen=True, eq=False)
class RecoveryTable:
    """Recovered against true coefficients per glide-angle bin for synthetic glides.

    The truth is the known curve at the bin's mean (recovered) glide angle,
    which is where the spline of :func:`fit_kinematic_curves` puts the bin
    (held at its edge value beyond the curves' range, as in the simulation).

    Attributes
    ----------
    binned : BinnedCoefficients
        The pipeline's bins on the synthetic data.
    cl_true, cd_true, ratio_true : ndarray
    window : int; noise : float (m)
    """

    binned: BinnedCoefficients
    cl_true: np.ndarray
    cd_true: np.ndarray
    ratio_true: np.ndarray
    window: int
    noise: float

    @property
    def cl_error(self):
        return self.binned.cl_mean - self.cl_true

    @property
    def cd_error(self):
        return self.binned.cd_mean - self.cd_true

    @property
    def ratio_error(self):
        return self.binned.ratio_mean - self.ratio_true

    def rms_relative_error(self) -> tuple[float, float, float]:
        """Root-mean-square relative error over the filled bins of (C_L, C_D, C_L/C_D)."""
        ok = np.isfinite(self.cl_true) & (self.binned.count >= 2)
        f = lambda e, t: float(np.sqrt(np.mean((e[ok] / t[ok]) ** 2))) if ok.any() else float("nan")
        return f(self.cl_error, self.cl_true), f(self.cd_error, self.cd_true), f(self.ratio_error, self.ratio_true)

    def table(self) -> str:
        b = self.binned
        rows = ["  bin [deg]     n   C_L true  recovered   C_D true  recovered   L/D true  recovered"]
        lo = np.rad2deg(b.edges[:-1])
        for k in range(b.count.size):
            rows.append(
                f"{lo[k]:5.0f}-{lo[k] + np.rad2deg(b.edges[1] - b.edges[0]):<5.0f}{b.count[k]:5d}   "
                f"{self.cl_true[k]:7.4f}   {b.cl_mean[k]:7.4f}    {self.cd_true[k]:7.4f}   {b.cd_mean[k]:7.4f}"
                f"    {self.ratio_true[k]:7.4f}   {b.ratio_mean[k]:7.4f}"
            )
        return "\n".join(rows)

    def __repr__(self) -> str:
        el, ed, er = self.rms_relative_error()
        return (
            f"RecoveryTable(window {self.window}, noise {100 * self.noise:.1f} cm, "
            f"{int((self.binned.count >= 2).sum())} bins: rms relative error C_L {el:.3g}, "
            f"C_D {ed:.3g}, C_L/C_D {er:.3g})"
        )


def recovery_table(
    curves: AeroCurves,
    glides: Sequence[SyntheticGlide],
    window: int = 81,
    noise: float = 0.0,
    rng=0,
    edges=None,
    params: SquirrelParameters = AVERAGE_SQUIRREL,
) -> RecoveryTable:
    """Run the §4 pipeline on synthetic glides (with position noise ``noise`` m) and compare with the truth."""
    noisy = add_position_noise(glides, noise, rng) if noise > 0 else tuple(glides)
    smoothed = [smooth_trial(g, window) for g in noisy]
    samples = coefficient_samples(smoothed, params)
    b = bin_coefficients(samples, edges=edges)
    cl_f, cd_f = _held(curves)  # the synthetic animal's coefficients at every angle
    g = b.gamma_mean
    cl_t, cd_t = cl_f(g), cd_f(g)
    return RecoveryTable(b, cl_t, cd_t, cl_t / cd_t, int(window), float(noise))


@dataclass(frozen=True, eq=False)
class RecoveryStudy:
    """RMS relative errors of the recovered bins for each window and noise level.

    Attributes
    ----------
    windows : ndarray of int; noises : ndarray (m)
    cl, cd, ratio : ndarray (n_windows, n_noises)
        RMS relative error over bins, averaged over ``repeats`` noise draws.
    bins : ndarray (n_windows, n_noises)
        Mean number of bins with at least two samples.
    gamma_star, trace_star : ndarray (n_windows, n_noises)
        Median over the noise draws of the glide angle (rad) and Jacobian
        trace (6.22) of the pitch-0 equilibrium of the curves refitted to
        the recovered bins (the stable one if several).
    repeats : int
    true_gamma_star, true_trace_star : float
        The same for the true curves.
    """

    windows: np.ndarray
    noises: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    ratio: np.ndarray
    bins: np.ndarray
    gamma_star: np.ndarray
    trace_star: np.ndarray
    repeats: int
    true_gamma_star: float = float("nan")
    true_trace_star: float = float("nan")

    def table(self) -> str:
        rows = [
            f"(true equilibrium: gamma* {np.rad2deg(self.true_gamma_star):.2f} deg, trace {self.true_trace_star:.3f})",
            "window  noise [cm]   C_L rms   C_D rms   L/D rms   bins   gamma* [deg]   trace",
        ]
        for i, w in enumerate(self.windows):
            for j, s in enumerate(self.noises):
                rows.append(
                    f"{w:6d}  {100 * s:10.1f}   {self.cl[i, j]:7.4f}   {self.cd[i, j]:7.4f}   "
                    f"{self.ratio[i, j]:7.4f}   {self.bins[i, j]:4.1f}   {np.rad2deg(self.gamma_star[i, j]):12.2f}"
                    f"   {self.trace_star[i, j]:6.3f}"
                )
        return "\n".join(rows)

    def __repr__(self) -> str:
        return (
            f"RecoveryStudy({self.windows.size} windows x {self.noises.size} noise levels, "
            f"{self.repeats} noise draws each)"
        )


def recovery_study(
    curves: AeroCurves,
    glides: Sequence[SyntheticGlide],
    windows: Sequence[int] = (21, 41, 81, 121),
    noises: Sequence[float] = (0.0, 0.01, 0.02, 0.04),
    repeats: int = 5,
    seed: int = 0,
) -> RecoveryStudy:
    """How the recovery of C_L, C_D and C_L/C_D depends on window length and position noise.

    For each window and noise level the pipeline runs on ``repeats``
    independent noise draws (seeded) of the same synthetic glides.
    """
    rng = np.random.default_rng(seed)
    windows = np.asarray(windows, dtype=int)
    noises = np.asarray(noises, dtype=float)
    shape = (windows.size, noises.size)
    out = {k: np.zeros(shape) for k in ("cl", "cd", "ratio", "bins", "gamma", "trace")}
    for j, s in enumerate(noises):
        draws = [add_position_noise(glides, s, rng) if s > 0 else tuple(glides) for _ in range(repeats if s > 0 else 1)]
        for i, w in enumerate(windows):
            errs = []
            for d in draws:
                r = recovery_table(curves, d, int(w), 0.0)
                try:
                    g, _, tr, _ = _pitch0_equilibrium(fit_kinematic_curves(r.binned).curves)
                except ValueError:
                    g = tr = np.nan
                errs.append(r.rms_relative_error() + (float((r.binned.count >= 2).sum()), g, tr))
            errs = np.array(errs)
            m = np.r_[np.mean(errs[:, :4], axis=0), np.median(errs[:, 4:], axis=0)]
            for key, val in zip(("cl", "cd", "ratio", "bins", "gamma", "trace"), m):
                out[key][i, j] = val
    g0, _, t0, _ = _pitch0_equilibrium(curves)
    return RecoveryStudy(windows, noises, out["cl"], out["cd"], out["ratio"], out["bins"], out["gamma"],
                         out["trace"], int(repeats), float(g0), float(t0))


# ---------------------------------------------------------------------------
# bootstrap over trials
# ---------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class BootstrapResult:
    """Bootstrap over trials of the kinematic curves and the pitch-0 equilibrium.

    Attributes
    ----------
    alpha : ndarray
        Grid of angles (rad) where the curves were evaluated.
    cl, cd : ndarray (n_resamples, n_alpha)
        Resampled curves (NaN outside a resample's valid range).
    gamma_star, v_star : ndarray (n_resamples,)
        Glide angle (rad) and rescaled speed of the pitch-0 equilibrium of
        each resample (the stable one if several; NaN if none).
    trace_star : ndarray (n_resamples,)
        Trace of its Jacobian (6.22): negative for a stable equilibrium.
    n_equilibria : ndarray of int
        Number of pitch-0 equilibria of each resample.
    level : float
        Confidence level of the bands.
    seed : int
    """

    alpha: np.ndarray
    cl: np.ndarray
    cd: np.ndarray
    gamma_star: np.ndarray
    v_star: np.ndarray
    trace_star: np.ndarray
    n_equilibria: np.ndarray
    level: float
    seed: int

    @property
    def stable_fraction(self) -> float:
        """Fraction of the resamples (with an equilibrium) whose pitch-0 equilibrium is stable."""
        t = self.trace_star[np.isfinite(self.trace_star)]
        return float(np.mean(t <= 0)) if t.size else float("nan")

    @property
    def n_resamples(self) -> int:
        return int(self.gamma_star.size)

    def band(self, which: str = "cl"):
        """Pointwise percentile band ``(low, high)`` of 'cl', 'cd' or 'ratio' on :attr:`alpha`."""
        arr = {"cl": self.cl, "cd": self.cd, "ratio": self.cl / self.cd}[which]
        q = 50 * (1 - self.level), 50 * (1 + self.level)
        with np.errstate(invalid="ignore"):
            import warnings

            with warnings.catch_warnings():
                warnings.simplefilter("ignore", RuntimeWarning)
                lo, hi = np.nanpercentile(arr, q, axis=0)
        return lo, hi

    def interval(self, which: str = "gamma_star"):
        """Percentile interval of 'gamma_star' (rad) or 'v_star'."""
        a = getattr(self, which)
        a = a[np.isfinite(a)]
        q = 50 * (1 - self.level), 50 * (1 + self.level)
        return tuple(float(v) for v in np.percentile(a, q)) if a.size else (np.nan, np.nan)

    def __repr__(self) -> str:
        g = np.rad2deg(self.interval("gamma_star"))
        v = self.interval("v_star")
        found = int(np.isfinite(self.gamma_star).sum())
        return (
            f"BootstrapResult({self.n_resamples} resamples (seed {self.seed}), equilibrium found in {found}; "
            f"{100 * self.level:.0f}% intervals: gamma* {g[0]:.2f} to {g[1]:.2f} deg, "
            f"v* {v[0]:.4f} to {v[1]:.4f}; stable in {100 * self.stable_fraction:.0f}%)"
        )


def _pitch0_equilibrium(curves: AeroCurves):
    eqs = equilibria(curves, 0.0, samples=801)
    if not eqs:
        return np.nan, np.nan, np.nan, 0
    stable = [e for e in eqs if e.is_stable]
    e = (stable or eqs)[0]
    return e.gamma, e.v, e.trace, len(eqs)


def bootstrap_curves(
    samples: CoefficientSamples,
    n_resamples: int = 200,
    seed: int = 0,
    alpha=None,
    level: float = 0.95,
    k: int = 3,
    s: float = 1e-4,
    edges=None,
    progress: Callable[[int, int], None] | bool | None = None,
    every: int = 50,
) -> BootstrapResult:
    """Resample the trials with replacement and refit: confidence bands and equilibrium intervals.

    Each resample draws as many trials as there are, with replacement
    (seeded), pools their samples, bins them, fits the splines
    (:func:`fit_kinematic_curves`), evaluates the curves on ``alpha`` and
    finds the pitch-0 equilibrium (gamma*, v*).  Trials are the unit of
    resampling because samples within a trial are strongly correlated (each
    derivative averages 81 neighbouring frames).

    Parameters
    ----------
    samples : CoefficientSamples
        Per-sample coefficients of the selected trials (e.g. from
        :func:`kinematic_samples`).
    progress : callable(done, total) or bool, optional
        Called every ``every`` resamples (and at the end); ``True`` prints a
        line such as ``bootstrap: 50/200 resamples``.
    """
    if n_resamples < 1:
        raise ValueError("n_resamples must be at least 1")
    rng = np.random.default_rng(seed)
    ids = np.array(samples.trials)
    if ids.size < 2:
        raise ValueError("the bootstrap over trials needs at least two trials")
    if progress is True:
        progress = lambda done, total: print(f"bootstrap: {done}/{total} resamples", flush=True)
    edges = glide_angle_bins(*_DEFAULT_EDGES_DEG) if edges is None else np.asarray(edges, float)
    alpha = np.linspace(edges[0], edges[-1], 121) if alpha is None else np.asarray(alpha, float)
    # group the samples by trial once
    order = np.argsort(samples.trial, kind="stable")
    tr_sorted = samples.trial[order]
    starts = np.searchsorted(tr_sorted, ids, side="left")
    stops = np.searchsorted(tr_sorted, ids, side="right")
    g_all, l_all, d_all = samples.gamma[order], samples.cl[order], samples.cd[order]
    cl_b = np.full((n_resamples, alpha.size), np.nan)
    cd_b = np.full((n_resamples, alpha.size), np.nan)
    gs, vs, tr = (np.full(n_resamples, np.nan) for _ in range(3))
    ne = np.zeros(n_resamples, int)
    for b in range(n_resamples):
        pick = rng.integers(0, ids.size, ids.size)
        idx = np.concatenate([np.arange(starts[p], stops[p]) for p in pick])
        binned = bin_coefficients(g_all[idx], l_all[idx], d_all[idx], edges=edges)
        try:
            kc = fit_kinematic_curves(binned, k=k, s=s)
        except ValueError:
            continue
        c = kc.curves
        cl_b[b] = c.cl(alpha, outside="nan")
        cd_b[b] = c.cd(alpha, outside="nan")
        gs[b], vs[b], tr[b], ne[b] = _pitch0_equilibrium(c)
        if progress and ((b + 1) % every == 0 or b + 1 == n_resamples):
            progress(b + 1, n_resamples)
    return BootstrapResult(alpha, cl_b, cd_b, gs, vs, tr, ne, float(level), int(seed))


# ---------------------------------------------------------------------------
# symbolic derivations (for the book and the tests)
# ---------------------------------------------------------------------------


def symbolic_force_balance():
    """Solve Newton's law for lift and drag symbolically (SymPy), as in supplement §4.

    Returns
    -------
    dict
        ``{"F_L": expr, "F_D": expr}`` in the symbols ``m, g, a_x, a_z, gamma``.
    """
    import sympy as sp

    m, g, ax, az, gam, fl, fd = sp.symbols("m g a_x a_z gamma F_L F_D", real=True)
    lift_dir = sp.Matrix([sp.sin(gam), sp.cos(gam)])  # normal to v = (cos, -sin), rotated up
    drag_dir = sp.Matrix([-sp.cos(gam), sp.sin(gam)])  # against the velocity
    newton = m * sp.Matrix([ax, az]) - (fl * lift_dir + fd * drag_dir + sp.Matrix([0, -m * g]))
    sol = sp.solve(list(newton), [fl, fd], dict=True)[0]
    return {"F_L": sp.simplify(sol[fl]), "F_D": sp.simplify(sol[fd])}


def symbolic_ratio_moments():
    """Taylor moments of X/Y derived with SymPy: second-order mean, first-order variance.

    Returns
    -------
    mean, var : sympy expressions
        In the symbols ``mu_X, mu_Y, var_X, var_Y, cov_XY``.
    """
    import sympy as sp

    mx, my = sp.symbols("mu_X mu_Y", positive=True)
    vx, vy, cxy = sp.symbols("var_X var_Y cov_XY", real=True)
    dx, dy = sp.symbols("delta_x delta_y", real=True)
    f = (mx + dx) / (my + dy)
    # Taylor polynomial to second order in the deviations (dx, dy)
    eps = sp.Symbol("eps")
    series = sp.series(f.subs({dx: eps * dx, dy: eps * dy}), eps, 0, 3).removeO().subs(eps, 1)
    poly = sp.Poly(sp.expand(series), dx, dy)
    # E[dx] = E[dy] = 0, E[dx^2] = var_X, E[dy^2] = var_Y, E[dx dy] = cov_XY
    moments = {(0, 0): 1, (1, 0): 0, (0, 1): 0, (2, 0): vx, (0, 2): vy, (1, 1): cxy}
    mean = sum(c * moments[m] for m, c in zip(poly.monoms(), poly.coeffs()))
    lin = sp.diff(f, dx).subs({dx: 0, dy: 0}) * dx + sp.diff(f, dy).subs({dx: 0, dy: 0}) * dy
    lin_sq = sp.Poly(sp.expand(lin**2), dx, dy)
    var = sum(c * moments[m] for m, c in zip(lin_sq.monoms(), lin_sq.coeffs()))
    return sp.simplify(mean), sp.simplify(var)
