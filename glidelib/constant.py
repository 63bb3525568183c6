r"""Gliding with constant lift and drag coefficients (supplement §3), and a small trajectory helper.

With constant :math:`C_L, C_D` the slopes vanish, so the scaled stability
coordinates (6.24) are :math:`\tau = 3` and :math:`\Delta = R^2 + 1` with
:math:`R = C_L/C_D`: the single equilibrium is always stable and never a
saddle, and it is a node when :math:`\tau^2 \ge 8\Delta`, i.e.
:math:`R \le 1/(2\sqrt 2) \approx 0.3536`, a focus (spiral) above.
:func:`node_focus_boundary` derives this with SymPy.

:func:`simulate_glide` integrates one trajectory of the Cartesian
equations (main text 2.5-2.6) with positions, using SciPy's ``solve_ivp``
(Dormand-Prince 5(4), tight tolerances).  It is a plain reference
integrator for single trajectories, independent of the fast batch
integrator of :mod:`glidelib.integrate`.

:func:`in_equilibrium_band` is the equilibrium definition of
Socha et al. (2010) as the supplement uses it: the glide angle lies within
a fraction (5 %) of its equilibrium value, :math:`|\gamma - \gamma^*| \le
0.05\,\gamma^*`.  In velocity space that is a wedge between two rays from
the origin; it says nothing about the speed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

from .curves import AeroCurves
from .equilibria import Equilibrium
from .model import acceleration_magnitude, cartesian_rhs, dimensional_cartesian_rhs, glide_angle
from .stability import derive_equilibrium_jacobian

__all__ = [
    "NodeFocusBoundary",
    "node_focus_boundary",
    "GlideTrajectory",
    "simulate_glide",
    "border_seeds",
    "equilibrium_band",
    "in_equilibrium_band",
    "near_equilibrium",
    "Settling",
    "settling",
    "VelocityGrid",
    "acceleration_grid",
    "simulate_dimensional_glide",
]

DEFAULT_BOX = ((0.0, 1.25), (-1.25, 0.0))


@dataclass(frozen=True)
class NodeFocusBoundary:
    r"""Where the constant-coefficient equilibrium changes from node to focus.

    Attributes
    ----------
    ratio : sympy.Expr
        The boundary value of :math:`C_L/C_D` (exact).
    value : float
        The same as a number.
    discriminant : sympy.Expr
        :math:`\tau^2 - 8\Delta` as a function of the symbol ``R`` (= C_L/C_D);
        negative (complex eigenvalues, a focus) for R above the boundary.
    focus_above : bool
        True if ratios above the boundary give a focus.
    """

    ratio: sp.Expr
    value: float
    discriminant: sp.Expr = field(repr=False)
    focus_above: bool

    def __repr__(self) -> str:
        side = "above" if self.focus_above else "below"
        return (f"NodeFocusBoundary(C_L/C_D = {self.ratio} = {self.value:.4f}; "
                f"focus (spiral) {side} it, node on the other side)")


def node_focus_boundary() -> NodeFocusBoundary:
    r"""Derive the node/focus boundary in the lift-to-drag ratio for constant coefficients.

    With :math:`C_L' = C_D' = 0`, (6.24) gives :math:`\tau = 3` and
    :math:`\Delta = R^2 + 1`; the eigenvalues (6.26) are complex when
    :math:`\tau^2 - 8\Delta = 1 - 8R^2 < 0`.
    """
    jac = derive_equilibrium_jacobian()
    sym = jac.symbols
    R = sp.Symbol("R", positive=True)
    # trace^2 - 4 det of (6.22) with zero slopes and C_L = R C_D, divided by the
    # positive factor v*^2 C_D^2: its sign decides node (>= 0) or focus (< 0)
    disc = jac.discriminant.subs({sym["dcl"]: 0, sym["dcd"]: 0, sym["cl"]: R * sym["cd"]})
    disc = sp.simplify(disc / (sym["v_star"] ** 2 * sym["cd"] ** 2))
    (root,) = sp.solve(sp.Eq(disc, 0), R)
    above = bool(disc.subs(R, 2 * root) < 0)
    return NodeFocusBoundary(ratio=sp.nsimplify(root), value=float(root), discriminant=disc, focus_above=above)


@dataclass(frozen=True)
class GlideTrajectory:
    """One trajectory of the rescaled equations with its positions.

    Attributes
    ----------
    t : ndarray
        Rescaled time.
    vx, vz : ndarray
        Rescaled velocity.
    x, z : ndarray
        Rescaled position (start at 0, z negative downwards).
    status : str
        Why it stopped: "time", "left box" or "left alpha range".
    """

    t: np.ndarray = field(repr=False)
    vx: np.ndarray = field(repr=False)
    vz: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    z: np.ndarray = field(repr=False)
    status: str = "time"

    @property
    def gamma(self) -> np.ndarray:
        """Glide angle along the trajectory (rad)."""
        return glide_angle(self.vx, self.vz)

    def __repr__(self) -> str:
        return (f"GlideTrajectory(t 0 to {self.t[-1]:.3f}, {self.t.size} samples, end (vx, vz) = "
                f"({self.vx[-1]:.4f}, {self.vz[-1]:.4f}), stopped: {self.status})")


def simulate_glide(curves: AeroCurves, pitch: float, vx0: float, vz0: float, t_max: float = 30.0,
                   num: int = 3001, box=None, rtol: float = 1e-10, atol: float = 1e-12) -> GlideTrajectory:
    """Integrate one glide from the rescaled velocity (vx0, vz0) with ``solve_ivp`` (RK45).

    Parameters
    ----------
    curves : AeroCurves
    pitch : float
        Pitch angle (rad).
    vx0, vz0 : float
        Initial rescaled velocity.
    t_max : float
        Final rescaled time.
    num : int
        Output samples, evenly spaced in time (dense output).
    box : ((vx_min, vx_max), (vz_min, vz_max)), optional
        Stop when the velocity leaves this box (as the supplement's §5 does).
    rtol, atol : float
        Solver tolerances.

    The integration also stops where the angle of attack leaves the valid
    range of ``curves`` (no extrapolation).
    """
    lo, hi = curves.alpha_range

    def rhs(t, y):
        ax, az = cartesian_rhs(curves, pitch, y[0], y[1], outside="extrapolate")
        return [ax, az, y[0], y[1]]

    events = []

    def leave_alpha(t, y):
        a = glide_angle(y[0], y[1]) + pitch
        return min(a - lo, hi - a)

    leave_alpha.terminal = True
    if np.isfinite(lo) or np.isfinite(hi):
        events.append(leave_alpha)
    if box is not None:
        (x0, x1), (z0, z1) = box

        def leave_box(t, y):
            return min(y[0] - x0, x1 - y[0], y[1] - z0, z1 - y[1]) + 1e-12

        leave_box.terminal = True
        events.append(leave_box)
    sol = solve_ivp(rhs, (0.0, float(t_max)), [float(vx0), float(vz0), 0.0, 0.0], method="RK45",
                    rtol=rtol, atol=atol, dense_output=True, events=events or None)
    t_end = sol.t[-1]
    status = "time"
    if sol.status == 1:
        hit = [i for i, te in enumerate(sol.t_events) if te.size]
        status = "left alpha range" if events[hit[0]] is leave_alpha else "left box"
    t = np.linspace(0.0, t_end, max(int(num * t_end / t_max), 2))
    y = sol.sol(t)
    return GlideTrajectory(t, y[0], y[1], y[2], y[3], status)


def border_seeds(n_per_side: int = 12, box=DEFAULT_BOX):
    """Initial velocities evenly spaced on the border of the box (supplement §5), corners once.

    Returns
    -------
    vx0, vz0 : ndarray
    """
    (x0, x1), (z0, z1) = box
    s = np.linspace(0.0, 1.0, int(n_per_side), endpoint=False)
    vx = np.concatenate([x0 + (x1 - x0) * s, np.full_like(s, x1), x1 - (x1 - x0) * s, np.full_like(s, x0)])
    vz = np.concatenate([np.full_like(s, z1), z1 - (z1 - z0) * s, np.full_like(s, z0), z0 + (z1 - z0) * s])
    return vx, vz


def equilibrium_band(gamma_star: float, fraction: float = 0.05):
    """Glide angles (rad) within ``fraction`` of the equilibrium glide angle: (0.95 gamma*, 1.05 gamma*)."""
    if not 0 < fraction < 1:
        raise ValueError(f"fraction must lie between 0 and 1, got {fraction}")
    g = float(gamma_star)
    return tuple(sorted((g * (1 - fraction), g * (1 + fraction))))


def in_equilibrium_band(vx, vz, gamma_star: float, fraction: float = 0.05):
    """True where the glide angle is within ``fraction`` of gamma* (Socha et al. 2010): a wedge in (vx, vz)."""
    lo, hi = equilibrium_band(gamma_star, fraction)
    g = glide_angle(np.asarray(vx, float), np.asarray(vz, float))
    return (g >= lo) & (g <= hi) & (np.hypot(vx, vz) > 0)


def near_equilibrium(vx, vz, eq: Equilibrium, fraction: float = 0.05):
    """True where the velocity is within ``fraction`` of the equilibrium speed of ``eq``: ``|v - v*| <= fraction * |v*|``."""
    return np.hypot(np.asarray(vx) - eq.vx, np.asarray(vz) - eq.vz) <= fraction * eq.v


def _stays_from(t, mask):
    """First time after which ``mask`` holds until the end (NaN if it does not hold at the end)."""
    if not mask[-1]:
        return np.nan
    outside = np.flatnonzero(~mask)
    return float(t[0] if outside.size == 0 else t[outside[-1] + 1])


@dataclass(frozen=True)
class Settling:
    """How long a glide takes to reach equilibrium, in rescaled units.

    Attributes
    ----------
    time : float
        Time after which the velocity stays within ``fraction`` of the
        equilibrium velocity (:func:`near_equilibrium`).
    distance, height_loss : float
        Horizontal distance flown and height lost until then.
    band_entry : float
        First time the glide angle enters the 5 % band (:func:`in_equilibrium_band`).
    band_stay : float
        Time after which the glide angle stays in the band.
    fraction : float
    """

    time: float
    distance: float
    height_loss: float
    band_entry: float
    band_stay: float
    fraction: float

    def __repr__(self) -> str:
        return (f"Settling(within {100 * self.fraction:g}% of the equilibrium velocity after t = "
                f"{self.time:.2f}, x = {self.distance:.2f}, height loss {self.height_loss:.2f}; glide angle "
                f"first in the band at t = {self.band_entry:.2f}, stays from t = {self.band_stay:.2f})")


def settling(traj: GlideTrajectory, eq: Equilibrium, fraction: float = 0.05) -> Settling:
    """Settling time and distance of a trajectory towards the equilibrium ``eq`` (rescaled units).

    Resolution is the sample spacing of ``traj``; NaN if the trajectory
    has not settled by its end.
    """
    near = near_equilibrium(traj.vx, traj.vz, eq, fraction)
    t_set = _stays_from(traj.t, near)
    band = in_equilibrium_band(traj.vx, traj.vz, eq.gamma, fraction)
    entry = float(traj.t[np.argmax(band)]) if band.any() else np.nan
    if np.isnan(t_set):
        x = z = np.nan
    else:
        x = float(np.interp(t_set, traj.t, traj.x))
        z = float(-np.interp(t_set, traj.t, traj.z))
    return Settling(t_set, x, z, entry, _stays_from(traj.t, band), fraction)


@dataclass(frozen=True)
class VelocityGrid:
    """The acceleration magnitude ``|a|`` (in g) on a grid of rescaled velocities.

    Attributes
    ----------
    vx, vz : ndarray (n, n)
        Grid (``numpy.meshgrid``, vx along columns).
    accel : ndarray (n, n)
        Acceleration magnitude (supplement §5); NaN where alpha is out of range.
    """

    vx: np.ndarray = field(repr=False)
    vz: np.ndarray = field(repr=False)
    accel: np.ndarray = field(repr=False)

    def area_below(self, threshold: float) -> float:
        """Area of velocity space (rescaled units^2) where ``|a| < threshold``."""
        dvx = self.vx[0, 1] - self.vx[0, 0]
        dvz = self.vz[1, 0] - self.vz[0, 0]
        return float(np.sum(self.accel < threshold) * abs(dvx * dvz))

    def __repr__(self) -> str:
        return (f"VelocityGrid({self.vx.shape[1]} x {self.vx.shape[0]}, |a| from "
                f"{np.nanmin(self.accel):.3g} to {np.nanmax(self.accel):.3g})")


def acceleration_grid(curves: AeroCurves, pitch: float, box=DEFAULT_BOX, n: int = 401) -> VelocityGrid:
    """Evaluate the acceleration magnitude on an ``n`` x ``n`` grid of the velocity box (vectorised)."""
    (x0, x1), (z0, z1) = box
    vx, vz = np.meshgrid(np.linspace(x0, x1, n), np.linspace(z0, z1, n))
    with np.errstate(invalid="ignore", divide="ignore"):
        acc = acceleration_magnitude(curves, pitch, vx, vz, outside="nan")
    return VelocityGrid(vx, vz, acc)


def simulate_dimensional_glide(curves: AeroCurves, pitch: float, mass: float, area: float, vx0: float, vz0: float,
                               t_max: float, num: int = 3001, rho: float = 1.204, g: float = 9.81,
                               rtol: float = 1e-10, atol: float = 1e-12) -> GlideTrajectory:
    r"""Integrate the dimensional equations of motion, in SI units, as an independent check of the rescaling.

    :math:`m\,\dot{\mathbf v} = \tfrac12\rho S |\mathbf v| \big(C_L(-v_z, v_x) - C_D(v_x, v_z)\big) - m g\,\mathbf e_z`
    (lift normal to the velocity, drag against it). With the units of
    supplement (2.1) this becomes the rescaled system of
    :func:`simulate_glide`; the chord does not appear.

    Parameters
    ----------
    mass : kg; area : m^2; vx0, vz0 : m/s; t_max : s; rho : kg/m^3; g : m/s^2.

    Returns
    -------
    GlideTrajectory
        In SI units (s, m/s, m).
    """
    def rhs(t, y):
        ax, az = dimensional_cartesian_rhs(curves, pitch, y[0], y[1], mass, area, rho, g, outside="extrapolate")
        return [ax, az, y[0], y[1]]

    sol = solve_ivp(rhs, (0.0, float(t_max)), [float(vx0), float(vz0), 0.0, 0.0], method="RK45",
                    rtol=rtol, atol=atol, dense_output=True)
    t = np.linspace(0.0, float(t_max), int(num))
    y = sol.sol(t)
    return GlideTrajectory(t, y[0], y[1], y[2], y[3], "time")
