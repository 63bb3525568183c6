r"""Terminal velocity manifolds: local expansions (supplement §6.3-6.4, 6.44-6.70) and global curves.

Local part.  At an equilibrium with real eigenvalues the polar field
:math:`(\psi', r') = A(\psi, r) + F(\psi, r)` (6.18) is written in the
eigenbasis :math:`(\psi, r)^T = P (x, y)^T`, :math:`P = [e_u\; e_s]`,
:math:`e_u = [-1, -\bar m]^T`, :math:`e_s = [-1, -\bar n]^T` (6.61):

.. math::

    x' = \lambda_u x + f(x, y), \qquad y' = \lambda_s y + g(x, y).

The terminal velocity manifold is the invariant curve :math:`y = h(x) = a x^2 + b x^3`
tangent to :math:`e_u` (6.67).  :func:`symbolic_manifold_coefficients`
derives :math:`a`, :math:`b` and the reduced flow
:math:`u' = \lambda_u u + c_1 u^2 + (c_2 a + k_1) u^3` (6.69)-(6.70) from the
invariance equation :math:`h'(x)\,x' = y'` with SymPy, for arbitrary
second- and third-order terms; :func:`manifold_expansion` evaluates them
for given curves and an equilibrium.

At a saddle, ``lambda_u`` is the unstable eigenvalue and ``lambda_s`` the
stable one.  At a stable node the same construction applies with the slow
eigenvalue (the supplement's :math:`\lambda_s`, 6.45) in the role of
``lambda_u`` and the fast one (:math:`\lambda_{ss}`, 6.44) in that of
``lambda_s``: the manifold is tangent to the slow direction.

Global part.  :func:`terminal_velocity_manifold` integrates the equations of
motion with :func:`scipy.integrate.solve_ivp` (DOP853, tight tolerances):
the saddle's unstable branch that ends at the stable node (a heteroclinic
orbit), or, with no saddle, the orbits that reach the node along its slow
direction (integrated backward in time).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.spatial import cKDTree

from .curves import AeroCurves
from .equilibria import Equilibrium, equilibria
from .errors import GlidelibError, NoEquilibriumError
from .expansion import MAX_ORDER, polar_expansion, supplement_printed_coefficients
from .model import acceleration_magnitude, cartesian_rhs

__all__ = [
    "symbolic_manifold_coefficients",
    "ManifoldExpansion",
    "manifold_expansion",
    "supplement_manifold_coefficients",
    "TerminalVelocityManifold",
    "terminal_velocity_manifold",
    "arclength",
    "distance_to_curve",
    "ExpansionReach",
    "expansion_reach",
    "ManifoldFit",
    "fit_manifold_coefficients",
    "saddle_node_fold",
    "NodeEstimate",
    "node_estimate",
    "TrajectoryBundle",
    "integrate_trajectories",
    "ApproachTimes",
    "approach_times",
]

# ---------------------------------------------------------------------------
# Symbolic derivation: eigenbasis, invariance equation, reduced flow
# ---------------------------------------------------------------------------

_TERMS = [(i, j) for n in (2, 3) for i in range(n, -1, -1) for j in [n - i]]  # psi^i r^j, degree 2 then 3


@lru_cache(maxsize=None)
def symbolic_manifold_coefficients():
    r"""Derive the terminal-velocity-manifold coefficients with SymPy (6.61)-(6.70).

    Two steps, both symbolic:

    1. Eigenbasis.  The nonlinear terms are generic: ``F[k, i, j]`` multiplies
       :math:`\psi^i r^j` in component k (0: psi', 1: r').  With
       :math:`\psi = -x - y`, :math:`r = -\bar m x - \bar n y` (6.61) and
       :math:`(f, g) = P^{-1} F` (6.62)-(6.65) this gives the coefficients
       ``f[(i, j)]``, ``g[(i, j)]`` of :math:`x^i y^j` in terms of F, m-bar, n-bar.
    2. Invariance.  For generic f, g (symbols ``c1, c2, c3, k1..k4`` and
       ``d1, d2, d3, g1..g4`` as in the supplement) the invariance equation
       :math:`h'(x)(\lambda_u x + f(x, h)) - \lambda_s h - g(x, h) = 0` is
       solved order by order for :math:`h = a x^2 + b x^3`, and the flow on
       the manifold :math:`u' = \lambda_u u + f(u, h(u))` is expanded.

    Returns
    -------
    dict
        ``symbols``: the input symbols (``F`` a dict keyed by (k, i, j),
        ``mbar``, ``nbar``, ``lambda_u``, ``lambda_s``, and ``fg``, a dict of
        the generic f, g coefficient symbols by name);
        ``f``, ``g``: dicts {(i, j): expr in F, mbar, nbar};
        ``a``, ``b``: the manifold coefficients in terms of the generic
        symbols; ``reduced``: {2: ..., 3: ...} coefficients of the flow on
        the manifold (6.69)-(6.70), in terms of the generic symbols.
    """
    x, y, a, b = sp.symbols("x y a b")
    mbar, nbar = sp.symbols("mbar nbar", real=True)
    lu, ls = sp.symbols("lambda_u lambda_s", real=True)
    F = {(k, i, j): sp.Symbol(f"F{k}_{i}{j}") for k in range(2) for (i, j) in _TERMS}
    # step 1: eigenbasis (6.61)-(6.65)
    psi, r = -x - y, -mbar * x - nbar * y
    Fx = [sum(F[(k, i, j)] * psi**i * r**j for (i, j) in _TERMS) for k in range(2)]
    pinv = sp.Matrix([[nbar, -1], [-mbar, 1]]) / (mbar - nbar)  # (6.62)
    fg = pinv * sp.Matrix(Fx)
    polys = [sp.Poly(sp.expand(e), x, y) for e in fg]
    f = {m: sp.factor(c) for m, c in zip(polys[0].monoms(), polys[0].coeffs())}
    g = {m: sp.factor(c) for m, c in zip(polys[1].monoms(), polys[1].coeffs())}
    # step 2: invariance equation with generic f, g
    names = {"c1": (2, 0), "c2": (1, 1), "c3": (0, 2), "k1": (3, 0), "k2": (2, 1), "k3": (1, 2), "k4": (0, 3)}
    gnames = {"d1": (2, 0), "d2": (1, 1), "d3": (0, 2), "g1": (3, 0), "g2": (2, 1), "g3": (1, 2), "g4": (0, 3)}
    sym = {n: sp.Symbol(n) for n in list(names) + list(gnames)}
    fs = sum(sym[n] * x**i * y**j for n, (i, j) in names.items())
    gs = sum(sym[n] * x**i * y**j for n, (i, j) in gnames.items())
    h = a * x**2 + b * x**3
    residual = sp.expand(sp.diff(h, x) * (lu * x + fs.subs(y, h)) - (ls * h + gs.subs(y, h)))
    res_poly = sp.Poly(residual, x)
    a_sol = sp.solve(res_poly.coeff_monomial(x**2), a)[0]
    b_sol = sp.solve(res_poly.coeff_monomial(x**3), b)[0]
    flow = sp.Poly(sp.expand(lu * x + fs.subs(y, h)), x)
    reduced = {2: flow.coeff_monomial(x**2), 3: flow.coeff_monomial(x**3)}
    return {
        "symbols": {"F": F, "mbar": mbar, "nbar": nbar, "lambda_u": lu, "lambda_s": ls, "a": a, "fg": sym},
        "f": f,
        "g": g,
        "fg_names": {**{n: ("f", ij) for n, ij in names.items()}, **{n: ("g", ij) for n, ij in gnames.items()}},
        "a": sp.factor(a_sol),
        "b": sp.factor(b_sol),
        "reduced": reduced,
    }


@lru_cache(maxsize=None)
def _manifold_function():
    d = symbolic_manifold_coefficients()
    s = d["symbols"]
    fkeys = sorted(s["F"])
    args = [s["F"][k] for k in fkeys] + [s["mbar"], s["nbar"]]
    order = list(d["fg_names"])
    step1 = sp.lambdify(args, [d[fg][ij] for fg, ij in d["fg_names"].values()], modules="numpy")
    gen = [s["fg"][n] for n in order] + [s["lambda_u"], s["lambda_s"]]
    a_expr = d["a"]
    b_expr = d["b"]  # contains the symbol a: substitute it
    cubic = d["reduced"][3]
    step2 = sp.lambdify(gen + [s["a"]], [b_expr, cubic], modules="numpy")
    step2a = sp.lambdify(gen, a_expr, modules="numpy")
    return fkeys, order, step1, step2a, step2


def _manifold_numbers(coefficients, mbar, nbar, lu, ls):
    """Evaluate the SymPy-derived formulas for a (2, 4, 4) coefficient array."""
    fkeys, order, step1, step2a, step2 = _manifold_function()
    c = np.asarray(coefficients, dtype=float)
    fg = dict(zip(order, (float(v) for v in step1(*[c[k] for k in fkeys], mbar, nbar))))
    gen = [fg[n] for n in order] + [lu, ls]
    a = float(step2a(*gen))
    b, cubic = (float(v) for v in step2(*gen, a))
    return dict(a=a, b=b, c1=fg["c1"], c2=fg["c2"], k1=fg["k1"], d1=fg["d1"], d2=fg["d2"], g1=fg["g1"],
                reduced_cubic=cubic)


# ---------------------------------------------------------------------------
# The local expansion as a record
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class ManifoldExpansion:
    r"""Local expansion of the terminal velocity manifold at a saddle or a stable node (6.44)-(6.70).

    Attributes
    ----------
    equilibrium : Equilibrium
    order : int
        Order of the expansion (1: the eigen-direction only, 2: :math:`h = a x^2`,
        3: :math:`h = a x^2 + b x^3`).
    lambda_u, lambda_s : float
        Eigenvalue along the manifold and across it: at a saddle the unstable
        (6.53) and stable (6.52) ones; at a stable node the slow (6.45) and the
        fast (6.44) ones.
    mbar, nbar : float
        Slopes dr/dpsi of the eigenvectors ``e_u = [-1, -mbar]`` and
        ``e_s = [-1, -nbar]`` (6.48)/(6.56) and (6.51)/(6.60).
    m, n : float
        The same directions as slopes dvz/dvx in the velocity plane (6.50)/(6.59).
    a, b : float
        Second- and third-order coefficients of :math:`y = h(x)` (6.67)
        (``b`` is NaN for ``order < 3``, and both for ``order < 2``).
    c1, reduced_cubic : float
        Flow on the manifold :math:`u' = \lambda_u u + c_1 u^2 + \text{reduced\_cubic}\, u^3`
        (6.69)-(6.70).
    c2, k1, d1, d2, g1 : float
        The intermediate coefficients of (6.65) and §6.4 (f = c1 x^2 + c2 x y + ... + k1 x^3 + ...,
        g = d1 x^2 + d2 x y + ... + g1 x^3 + ...).
    u_estimate : float
        :math:`u = -\lambda_u / c_1`, the second-order estimate of where the
        flow on the manifold has its next equilibrium (at a saddle: the node).
    """

    equilibrium: Equilibrium
    order: int
    lambda_u: float
    lambda_s: float
    mbar: float
    nbar: float
    m: float
    n: float
    a: float
    b: float
    c1: float
    reduced_cubic: float
    c2: float = field(repr=False)
    k1: float = field(repr=False)
    d1: float = field(repr=False)
    d2: float = field(repr=False)
    g1: float = field(repr=False)
    u_estimate: float = 0.0

    # -- curves -------------------------------------------------------------
    def h(self, u, order: int | None = None):
        """The manifold y = h(u) in eigen-coordinates (6.67), truncated at ``order``."""
        order = self.order if order is None else self._check_order(order)
        u = np.asarray(u, dtype=float)
        out = np.zeros_like(u)
        if order >= 2:
            out = out + self.a * u**2
        if order >= 3:
            out = out + self.b * u**3
        return out

    def polar_curve(self, u, order: int | None = None):
        """(gamma, v) along the manifold: psi = -u - h, r = -mbar u - nbar h (6.61)."""
        hu = self.h(u, order)
        u = np.asarray(u, dtype=float)
        eq = self.equilibrium
        return eq.gamma - u - hu, eq.v - self.mbar * u - self.nbar * hu

    def curve(self, u, order: int | None = None):
        """The parametric curve (vx(u), vz(u)) of the manifold (6.68)."""
        gamma, v = self.polar_curve(u, order)
        return v * np.cos(gamma), -v * np.sin(gamma)

    def reduced_flow(self, u, order: int | None = None):
        """u' on the manifold (6.69) for order 2, (6.70) for order 3 (order 1: lambda_u u)."""
        order = self.order if order is None else self._check_order(order)
        u = np.asarray(u, dtype=float)
        out = self.lambda_u * u
        if order >= 2:
            out = out + self.c1 * u**2
        if order >= 3:
            out = out + self.reduced_cubic * u**3
        return out

    def estimated_equilibrium(self, order: int = 2):
        """Where the reduced flow predicts the next equilibrium: (u, vx, vz).

        ``order=2`` uses u = -lambda_u/c1 (6.69); ``order=3`` the root of
        lambda_u + c1 u + reduced_cubic u^2 = 0 nearest to it (6.70).
        """
        u = self.u_estimate
        if order >= 3 and np.isfinite(self.reduced_cubic) and self.reduced_cubic != 0:
            roots = np.roots([self.reduced_cubic, self.c1, self.lambda_u])
            roots = roots[np.abs(roots.imag) < 1e-12].real
            if roots.size:
                u = float(roots[np.argmin(np.abs(roots - self.u_estimate))])
        vx, vz = self.curve(u, min(order, self.order))
        return float(u), float(vx), float(vz)

    def eigen_coordinates(self, vx, vz):
        """(x, y) of velocity points in the eigenbasis: (x, y) = P^-1 (psi, r) (6.61)-(6.62)."""
        vx = np.asarray(vx, dtype=float)
        vz = np.asarray(vz, dtype=float)
        psi = -np.arctan2(vz, vx) - self.equilibrium.gamma
        r = np.hypot(vx, vz) - self.equilibrium.v
        det = self.mbar - self.nbar
        return (self.nbar * psi - r) / det, (-self.mbar * psi + r) / det

    def _check_order(self, order: int) -> int:
        if order not in range(1, self.order + 1):
            raise ValueError(f"order must be between 1 and {self.order} for this expansion, got {order}")
        return order

    def __repr__(self) -> str:
        eq = self.equilibrium
        return (
            f"ManifoldExpansion(order {self.order} at the {eq.kind}, pitch {eq.pitch_deg:.2f} deg, "
            f"alpha {eq.alpha_deg:.2f} deg: lambda_u {self.lambda_u:.4g}, lambda_s {self.lambda_s:.4g}, "
            f"mbar {self.mbar:.4g}, nbar {self.nbar:.4g}, m {self.m:.4g}, a {self.a:.4g}, b {self.b:.4g}, "
            f"c1 {self.c1:.4g}, cubic {self.reduced_cubic:.4g}, u = -lambda_u/c1 = {self.u_estimate:.4g})"
        )


def _cartesian_slope(eq: Equilibrium, slope_polar: float) -> float:
    """dvz/dvx of the direction dr = slope dpsi at the equilibrium (6.49)-(6.50)."""
    g, v = eq.gamma, eq.v
    return (v * np.cos(g) + slope_polar * np.sin(g)) / (v * np.sin(g) - slope_polar * np.cos(g))


def _eigen_setup(eq: Equilibrium, A: np.ndarray):
    ev = np.linalg.eigvals(A)
    if np.any(np.abs(np.imag(ev)) > 1e-12 * (1 + np.abs(ev).max())):
        raise GlidelibError(
            f"the {eq.kind} at pitch {eq.pitch_deg:.3f} deg has complex eigenvalues: trajectories spiral into it "
            "and there is no single direction along which a terminal velocity manifold arrives."
        )
    ev = np.sort(np.real(ev))[::-1]
    if eq.kind == "saddle" or eq.kind == "stable node":
        lam_along, lam_across = ev[0], ev[1]  # unstable/slow first
    else:
        raise GlidelibError(
            f"manifold expansions are defined here at saddles and stable nodes, not at a {eq.kind}."
        )
    if A[0, 1] == 0:
        raise GlidelibError("C_L = 0 at this equilibrium: the eigenvectors are not of the form [-1, -slope].")
    mbar = (lam_along - A[0, 0]) / A[0, 1]  # (6.47)/(6.55)
    nbar = (lam_across - A[0, 0]) / A[0, 1]
    return float(lam_along), float(lam_across), float(mbar), float(nbar)


def manifold_expansion(curves: AeroCurves, equilibrium: Equilibrium, order: int = MAX_ORDER) -> ManifoldExpansion:
    r"""Local terminal velocity manifold at a saddle (6.52)-(6.70) or a stable node (6.44)-(6.51).

    Parameters
    ----------
    curves : AeroCurves
    equilibrium : Equilibrium
        A saddle or a stable node of ``curves`` (for example from :func:`glidelib.equilibria`).
    order : int
        1, 2 or 3: how many terms of y = h(x) and of the reduced flow to keep.

    Returns
    -------
    ManifoldExpansion

    Raises
    ------
    GlidelibError
        At a focus (complex eigenvalues) or an unstable equilibrium.
    """
    if order not in range(1, MAX_ORDER + 1):
        raise ValueError(f"order must be 1, 2 or 3, got {order}")
    ex = polar_expansion(curves, equilibrium, MAX_ORDER)
    lam_u, lam_s, mbar, nbar = _eigen_setup(equilibrium, ex.linear)
    nums = _manifold_numbers(ex.coefficients, mbar, nbar, lam_u, lam_s)
    if order < 3:
        nums["b"] = np.nan
        nums["reduced_cubic"] = np.nan
    if order < 2:
        nums["a"] = np.nan
        nums["c1"] = np.nan
    c1 = nums["c1"]
    u_est = -lam_u / c1 if (np.isfinite(c1) and c1 != 0) else np.nan
    return ManifoldExpansion(
        equilibrium=equilibrium,
        order=order,
        lambda_u=lam_u,
        lambda_s=lam_s,
        mbar=mbar,
        nbar=nbar,
        m=float(_cartesian_slope(equilibrium, mbar)),
        n=float(_cartesian_slope(equilibrium, nbar)),
        u_estimate=float(u_est),
        **nums,
    )


def supplement_manifold_coefficients(curves: AeroCurves, equilibrium: Equilibrium, printed=None) -> ManifoldExpansion:
    """The same expansion, but with second- and third-order terms AS PRINTED IN THE SUPPLEMENT.

    Uses the list under (6.63) (a^i, b^i, c^i) and the A_i, B_i of §6.4 in
    place of the derived terms; everything else (eigenvalues, the
    invariance-equation formulas) is as in :func:`manifold_expansion`.  For
    comparison only: it shows what the printed errata do to a, b and c1.

    Parameters
    ----------
    printed : iterable of str, optional
        Names of the printed coefficients to use (e.g. ``("B_3",)``); the
        others keep their derived values.  Default: all of them (only
        ``b^1`` and ``B_3`` differ from the derivation).
    """
    from .expansion import _curve_values, expansion_symbols

    ex = polar_expansion(curves, equilibrium, MAX_ORDER)
    lam_u, lam_s, mbar, nbar = _eigen_setup(equilibrium, ex.linear)
    s = expansion_symbols()
    cl, cd = _curve_values(curves, equilibrium.alpha)
    subs = {s["v"]: float(equilibrium.v), **dict(zip(s["CL"], cl)), **dict(zip(s["CD"], cd))}
    rows = [r for r in supplement_printed_coefficients() if r[0].startswith(("list under", "§6.4"))]
    names = {r[1] for r in rows}
    chosen = names if printed is None else set(printed)
    unknown = chosen - names
    if unknown:
        raise ValueError(f"unknown printed coefficient(s) {sorted(unknown)}; choose from {sorted(names)}")
    c = ex.coefficients.copy()
    for _, name, key, expr in rows:
        if name in chosen:
            c[key] = float(expr.subs(subs))
    nums = _manifold_numbers(c, mbar, nbar, lam_u, lam_s)
    return ManifoldExpansion(
        equilibrium=equilibrium, order=3, lambda_u=lam_u, lambda_s=lam_s, mbar=mbar, nbar=nbar,
        m=float(_cartesian_slope(equilibrium, mbar)), n=float(_cartesian_slope(equilibrium, nbar)),
        u_estimate=float(-lam_u / nums["c1"]), **nums,
    )


# ---------------------------------------------------------------------------
# Global manifolds by integration
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class TerminalVelocityManifold:
    """A terminal velocity manifold computed by integrating the equations of motion.

    Attributes
    ----------
    vx, vz : ndarray
        Points of the curve. For ``kind == "heteroclinic"``: from the saddle
        (its first point) to the last integrated point, next to the node.
        For ``kind == "slow orbit"``: the two orbits arriving at the node
        along its slow direction, joined through the node
        (``vx[node_index]`` is the node).
    kind : str
        "heteroclinic" (a saddle and a stable node coexist) or "slow orbit" (only a node).
    pitch : float
    saddle : Equilibrium or None
    node : Equilibrium
        The stable equilibrium the manifold ends at (a node, or at some pitches
        just below a fold a focus, reached by a heteroclinic orbit).
    end_distance : float
        Distance in the velocity plane between the last integrated point and
        the node (heteroclinic case), or between the starting points and the
        node (slow-orbit case).
    node_index : int
        Index of the point closest to the node.
    beyond_vx, beyond_vz : ndarray
        Heteroclinic case: the orbit reaching the node along its slow direction
        from the side away from the saddle (the manifold's continuation past
        the node), ordered from the node outward.  Empty otherwise.
    """

    vx: np.ndarray
    vz: np.ndarray
    kind: str
    pitch: float
    saddle: Equilibrium | None
    node: Equilibrium
    end_distance: float
    node_index: int
    beyond_vx: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)
    beyond_vz: np.ndarray = field(default_factory=lambda: np.empty(0), repr=False)

    def full_curve(self):
        """The whole curve: the manifold and, if computed, its continuation past the node."""
        if self.beyond_vx.size:
            return np.concatenate([self.vx, self.beyond_vx]), np.concatenate([self.vz, self.beyond_vz])
        return self.vx, self.vz

    @property
    def length(self) -> float:
        """Arc length of ``(vx, vz)``."""
        return float(arclength(self.vx, self.vz)[-1])

    def __repr__(self) -> str:
        s = "" if self.saddle is None else f"saddle at alpha {self.saddle.alpha_deg:.2f} deg, "
        return (f"TerminalVelocityManifold({self.kind} at pitch {np.rad2deg(self.pitch):.2f} deg: {s}"
                f"node at alpha {self.node.alpha_deg:.2f} deg, {self.vx.size} points, length {self.length:.4f}, "
                f"end distance {self.end_distance:.1e})")


def _integrate_orbit(curves, pitch, start, direction, max_time, max_length, stop_at=None, stop_tol=1e-10,
                     rtol=1e-12, atol=1e-14):
    """Integrate one orbit (forward if direction=+1) with arc length as a third state."""
    lo, hi = curves.alpha_range

    def rhs(t, y):
        ax, az = cartesian_rhs(curves, pitch, y[0], y[1], outside="extrapolate")
        return [ax, az, np.hypot(ax, az)]

    events = []

    def alpha_low(t, y):
        return -np.arctan2(y[1], y[0]) + pitch - lo

    def alpha_high(t, y):
        return hi - (-np.arctan2(y[1], y[0]) + pitch)

    def too_long(t, y):
        return max_length - abs(y[2])

    for ev in (alpha_low, alpha_high, too_long):
        ev.terminal = True
        events.append(ev)
    for point in stop_at or ():
        def arrived(t, y, point=point):
            return np.hypot(y[0] - point[0], y[1] - point[1]) - stop_tol
        arrived.terminal = True
        events.append(arrived)
    sol = solve_ivp(rhs, (0.0, direction * max_time), [start[0], start[1], 0.0], method="DOP853",
                    rtol=rtol, atol=atol, events=events, dense_output=True)
    return sol


def _resample_by_arclength(sol, points):
    """Points of a dense solve_ivp solution evenly spaced in arc length (state 2), last point exact."""
    t_end = sol.t[-1]
    t_fine = np.linspace(0.0, t_end, 40 * points)
    s_fine = np.abs(sol.sol(t_fine)[2])
    s_fine = np.maximum.accumulate(s_fine)
    targets = np.linspace(0.0, s_fine[-1], points)
    t_at = np.interp(targets, s_fine, t_fine)
    y = sol.sol(t_at)[:2]
    y[:, -1] = sol.y[:2, -1]
    y[:, 0] = sol.y[:2, 0]
    return y


def _stable_nodes(eqs):
    return [e for e in eqs if e.kind == "stable node"]


def _stable(eqs):
    return [e for e in eqs if e.kind in ("stable node", "stable focus")]


def terminal_velocity_manifold(
    curves: AeroCurves,
    pitch: float,
    *,
    offset: float = 1e-5,
    arrival_tolerance: float = 1e-10,
    max_time: float = 200.0,
    max_length: float = 1.0,
    beyond: bool = True,
    points: int = 2000,
    target: Equilibrium | None = None,
) -> TerminalVelocityManifold:
    """The terminal velocity manifold at ``pitch``, computed by integration (supplement §6.4, main text §3).

    * If a saddle and a stable node (or focus) coexist: the branch of the
      saddle's unstable manifold that ends at it, a heteroclinic orbit.  It is
      started at distance ``offset`` from the saddle on the third-order local
      manifold (:func:`manifold_expansion`) and integrated with DOP853
      (rtol 1e-12) until it is within ``arrival_tolerance`` of the node.
      With ``beyond=True`` the continuation past the node (the orbit that
      reaches the node along its slow direction from the other side) is
      added as ``beyond_vx``, ``beyond_vz``.
    * If there is a stable node but no saddle: the two orbits that arrive at
      the node along its slow direction, integrated backward in time from
      the node's third-order local slow manifold at distance ``offset`` (they
      are stopped after arc length ``max_length``, or where the angle of
      attack leaves the curves' valid range).

    The integrated orbits are resampled to ``points`` points evenly spaced in
    arc length (from the solver's dense output).

    Where several heteroclinic orbits exist (some pitches have two saddles and
    three nodes), the one ending at the stable equilibrium of lowest angle of
    attack is returned (then the saddle of lowest angle of attack); pass
    ``target`` (one of the stable equilibria) to choose another.

    Parameters
    ----------
    curves : AeroCurves
    pitch : float
        Pitch angle in radians.

    Returns
    -------
    TerminalVelocityManifold

    Raises
    ------
    NoEquilibriumError
        If there is no stable equilibrium at this pitch, or only a focus and no saddle.
    GlidelibError
        If no branch of the saddle's unstable manifold reaches a node.
    """
    for name, value in (("offset", offset), ("arrival_tolerance", arrival_tolerance), ("max_time", max_time),
                        ("max_length", max_length)):
        if not (np.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive finite number, got {value}")
    if points < 10:
        raise ValueError(f"points must be at least 10, got {points}")
    eqs = equilibria(curves, pitch)
    nodes = _stable(eqs)
    if not nodes:
        kinds = ", ".join(e.kind for e in eqs) or "none"
        raise NoEquilibriumError(
            f"no stable equilibrium at pitch {np.rad2deg(pitch):.3f} deg (equilibria: {kinds}); a terminal "
            "velocity manifold ends at one."
        )
    saddles = [e for e in eqs if e.kind == "saddle"]
    if target is not None:
        nodes = [e for e in nodes if abs(e.alpha - target.alpha) < 1e-9]
        if not nodes:
            raise ValueError("target must be one of the stable equilibria at this pitch (from glidelib.equilibria)")
    found = []
    for saddle in saddles:
        ex = manifold_expansion(curves, saddle, 3)
        for sign in (1.0, -1.0):
            start = ex.curve(sign * offset)
            sol = _integrate_orbit(curves, pitch, start, +1, max_time, np.inf,
                                   stop_at=[(e.vx, e.vz) for e in nodes], stop_tol=arrival_tolerance)
            hit = [k for k, te in enumerate(sol.t_events[3:]) if te.size]
            if sol.status == 1 and hit:
                found.append((saddle, nodes[hit[0]], sol))
    if found:
        saddle, node, sol = min(found, key=lambda f: (f[1].alpha, f[0].alpha))
        y = _resample_by_arclength(sol, points)
        vx = np.concatenate([[saddle.vx], y[0]])
        vz = np.concatenate([[saddle.vz], y[1]])
        end = float(np.hypot(vx[-1] - node.vx, vz[-1] - node.vz))
        bx, bz = np.empty(0), np.empty(0)
        if beyond and node.kind == "stable node":
            bx, bz = _slow_branch_beyond(curves, pitch, node, (vx[-2], vz[-2]), offset, max_time, max_length, points)
        return TerminalVelocityManifold(vx, vz, "heteroclinic", float(pitch), saddle, node, end, vx.size - 1, bx, bz)
    if saddles:
        raise GlidelibError(
            f"at pitch {np.rad2deg(pitch):.3f} deg no branch of a saddle's unstable manifold reaches "
            f"{'the target' if target is not None else 'a stable equilibrium'} within time {max_time}."
        )
    nodes = _stable_nodes(eqs)
    if not nodes:
        raise NoEquilibriumError(
            f"at pitch {np.rad2deg(pitch):.3f} deg the only stable equilibrium is a focus: trajectories spiral "
            "into it and no orbit arrives along a single slow direction."
        )
    node = nodes[0]
    branches = []
    starts = []
    ex = manifold_expansion(curves, node, 3)
    for sign in (1.0, -1.0):
        start = ex.curve(sign * offset)
        starts.append(np.hypot(start[0] - node.vx, start[1] - node.vz))
        sol = _integrate_orbit(curves, pitch, start, -1, max_time, max_length)
        branches.append(_resample_by_arclength(sol, points))
    first, second = branches
    vx = np.concatenate([first[0][::-1], [node.vx], second[0]])
    vz = np.concatenate([first[1][::-1], [node.vz], second[1]])
    return TerminalVelocityManifold(vx, vz, "slow orbit", float(pitch), None, node, float(max(starts)),
                                    first.shape[1])


def _slow_branch_beyond(curves, pitch, node, arriving_point, offset, max_time, max_length, points):
    """The orbit reaching ``node`` along its slow direction from the side opposite ``arriving_point``."""
    ex = manifold_expansion(curves, node, 3)
    x_arr, _ = ex.eigen_coordinates(*arriving_point)
    sign = -np.sign(x_arr)
    start = ex.curve(sign * offset)
    sol = _integrate_orbit(curves, pitch, start, -1, max_time, max_length)
    y = _resample_by_arclength(sol, points)
    return y[0], y[1]


# ---------------------------------------------------------------------------
# Comparisons
# ---------------------------------------------------------------------------

def arclength(vx, vz):
    """Cumulative arc length along a polyline, starting at 0."""
    vx = np.asarray(vx, dtype=float)
    vz = np.asarray(vz, dtype=float)
    return np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(vx), np.diff(vz)))])


def distance_to_curve(px, py, cx, cy):
    """Distance from each point (px, py) to the polyline (cx, cy), exact to the segments.

    The nearest vertex is found with a KD-tree; the distance is then taken
    to the two segments meeting there.
    """
    px = np.asarray(px, dtype=float)
    py = np.asarray(py, dtype=float)
    cx = np.asarray(cx, dtype=float)
    cy = np.asarray(cy, dtype=float)
    if cx.size < 2:
        raise ValueError("the curve needs at least two points")
    tree = cKDTree(np.column_stack([cx, cy]))
    pts = np.column_stack([px.ravel(), py.ravel()])
    _, idx = tree.query(pts)
    best = np.full(len(pts), np.inf)
    for shift in (-1, 0):
        i0 = np.clip(idx + shift, 0, cx.size - 2)
        ax, ay = cx[i0], cy[i0]
        bx, by = cx[i0 + 1], cy[i0 + 1]
        dx, dy = bx - ax, by - ay
        L2 = dx**2 + dy**2
        t = np.clip(((pts[:, 0] - ax) * dx + (pts[:, 1] - ay) * dy) / np.where(L2 > 0, L2, 1.0), 0.0, 1.0)
        d = np.hypot(pts[:, 0] - ax - t * dx, pts[:, 1] - ay - t * dy)
        best = np.minimum(best, d)
    return best.reshape(px.shape)


@dataclass(frozen=True)
class ExpansionReach:
    """How far along the numerical manifold a local expansion stays close to it.

    Attributes
    ----------
    order : int
    tolerance : float
        Distance in the velocity plane allowed.
    length : float
        Arc length along the numerical manifold, from the saddle, up to the
        first point farther than ``tolerance`` from the expansion's curve.
    fraction : float
        ``length`` divided by the manifold's whole length (saddle to node).
    """

    order: int
    tolerance: float
    length: float
    fraction: float

    def __repr__(self) -> str:
        return (f"ExpansionReach(order {self.order}: within {self.tolerance:.0e} for arc length "
                f"{self.length:.4f}, {100 * self.fraction:.1f}% of the way to the node)")


def expansion_reach(expansion: ManifoldExpansion, manifold: TerminalVelocityManifold, tolerance: float,
                    orders=(1, 2, 3), samples: int = 20001):
    """For each order, how far from the saddle the local expansion stays within ``tolerance`` of ``manifold``.

    The expansion's curve (6.68) is sampled densely over the u-interval
    covering the manifold; each point of the numerical manifold is measured
    against it with :func:`distance_to_curve`.

    Returns
    -------
    list of ExpansionReach
    """
    if manifold.kind != "heteroclinic":
        raise GlidelibError("expansion_reach compares a saddle's expansion with a heteroclinic manifold.")
    s = arclength(manifold.vx, manifold.vz)
    x_end, _ = expansion.eigen_coordinates(manifold.vx[-1], manifold.vz[-1])
    u = np.linspace(-0.5 * x_end, 2.0 * x_end, samples)
    out = []
    for order in orders:
        cx, cy = expansion.curve(u, order)
        d = distance_to_curve(manifold.vx, manifold.vz, cx, cy)
        bad = np.flatnonzero(d > tolerance)
        length = s[bad[0]] if bad.size else s[-1]
        out.append(ExpansionReach(order, float(tolerance), float(length), float(length / s[-1])))
    return out


@dataclass(frozen=True)
class ManifoldFit:
    """Coefficients read off a computed manifold near its saddle (an independent check of (6.67)-(6.70)).

    Attributes
    ----------
    a, b : float
        Least-squares fit of y = a x^2 + b x^3 + ... to the manifold's points in eigen-coordinates.
    c1, reduced_cubic : float
        Fit of x' = lambda_u x + c1 x^2 + cubic x^3 + ..., with x' from the true vector field at those points.
    u_max : float
        The fit used the points with 0 < abs(x) <= u_max.
    points : int
        How many.
    """

    a: float
    b: float
    c1: float
    reduced_cubic: float
    u_max: float
    points: int

    def __repr__(self) -> str:
        return (f"ManifoldFit(a {self.a:.5g}, b {self.b:.5g}, c1 {self.c1:.5g}, cubic {self.reduced_cubic:.5g}; "
                f"{self.points} points with |x| <= {self.u_max:.3g})")


def fit_manifold_coefficients(curves: AeroCurves, expansion: ManifoldExpansion, vx, vz, u_max: float,
                              degree: int = 6) -> ManifoldFit:
    """Fit h(x) and the flow along a numerically computed manifold near the expansion's equilibrium.

    Parameters
    ----------
    curves : AeroCurves
    expansion : ManifoldExpansion
        Gives the equilibrium and the eigenbasis (x, y).
    vx, vz : array_like
        Points of the computed manifold (e.g. :attr:`TerminalVelocityManifold.vx`).
    u_max : float
        Only points with ``0 < |x| <= u_max`` are used (stay inside the
        region where the curves are smooth, see :func:`glidelib.expansion.smooth_radius`).
    degree : int
        Degree of the fitted polynomials (>= 3). The constant and linear terms are fixed
        (h(0) = h'(0) = 0; the linear rate of x' is lambda_u).
    """
    from .model import polar_rhs

    if degree < 3:
        raise ValueError("degree must be at least 3")
    eq = expansion.equilibrium
    x, y = expansion.eigen_coordinates(vx, vz)
    keep = (np.abs(x) > 0) & (np.abs(x) <= u_max)
    if keep.sum() < 2 * degree:
        raise ValueError(f"only {int(keep.sum())} manifold points with |x| <= {u_max}; lower degree or raise u_max")
    x, y = x[keep], y[keep]
    gamma, v = -np.arctan2(np.asarray(vz)[keep], np.asarray(vx)[keep]), np.hypot(np.asarray(vx)[keep], np.asarray(vz)[keep])
    dg, dv = polar_rhs(curves, eq.pitch, gamma, v)
    xdot = (expansion.nbar * dg - dv) / (expansion.mbar - expansion.nbar)
    scale = u_max
    design = np.stack([(x / scale) ** k for k in range(2, degree + 1)], axis=1)
    ch, *_ = np.linalg.lstsq(design, y, rcond=None)
    cf, *_ = np.linalg.lstsq(design, xdot - expansion.lambda_u * x, rcond=None)
    return ManifoldFit(float(ch[0] / scale**2), float(ch[1] / scale**3), float(cf[0] / scale**2),
                       float(cf[1] / scale**3), float(u_max), int(keep.sum()))


def saddle_node_fold(curves: AeroCurves, alpha_low: float, alpha_high: float):
    """The saddle-node fold of the equilibrium family inside ``[alpha_low, alpha_high]`` (radians).

    Every angle of attack is an equilibrium for one pitch, theta(alpha) = alpha - gamma*(alpha)
    (supplement §6); where theta(alpha) has a local extremum, a node and a saddle are born
    together.  The extremum is located with a bounded scalar minimisation.

    Returns
    -------
    (pitch, alpha) : (float, float)
        Pitch and angle of attack of the fold.
    """
    from scipy.optimize import minimize_scalar

    from .equilibria import equilibrium_state

    lo, hi = float(alpha_low), float(alpha_high)
    if not lo < hi:
        raise ValueError("alpha_low must be smaller than alpha_high")
    ends = equilibrium_state(curves, np.array([lo, hi]))[0]
    mid = float(equilibrium_state(curves, 0.5 * (lo + hi))[0])
    sign = 1.0 if mid >= max(ends) else (-1.0 if mid <= min(ends) else None)
    if sign is None:
        raise GlidelibError("pitch(alpha) has no interior extremum in this bracket: no fold inside it")
    res = minimize_scalar(lambda a: -sign * equilibrium_state(curves, a)[0], bounds=(lo, hi), method="bounded",
                          options={"xatol": 1e-12})
    return float(-sign * res.fun), float(res.x)


@dataclass(frozen=True)
class NodeEstimate:
    """How well the reduced flow at the saddle predicts the stable node (6.69)-(6.70).

    Attributes
    ----------
    u_node : float
        The node's eigen-coordinate x at the saddle (its exact position along e_u).
    u_estimate2, u_estimate3 : float
        -lambda_u/c1 (6.69) and the root of the cubic reduced flow (6.70).
    relative_error2, relative_error3 : float
        (u_estimate - u_node) / u_node.
    distance2, distance3 : float
        Distance in the velocity plane from the predicted point (6.68) to the node.
    """

    u_node: float
    u_estimate2: float
    u_estimate3: float
    relative_error2: float
    relative_error3: float
    distance2: float
    distance3: float

    def __repr__(self) -> str:
        return (f"NodeEstimate(u_node {self.u_node:.4g}; -lambda_u/c1 = {self.u_estimate2:.4g} "
                f"(rel. error {self.relative_error2:+.2%}, {self.distance2:.2e} from the node); cubic root "
                f"{self.u_estimate3:.4g} (rel. error {self.relative_error3:+.2%}, {self.distance3:.2e} from the node))")


def node_estimate(expansion: ManifoldExpansion, node: Equilibrium) -> NodeEstimate:
    """Compare u = -lambda_u/c1 (and the cubic root) with the node's true eigen-coordinate."""
    u_node, _ = expansion.eigen_coordinates(node.vx, node.vz)
    u_node = float(u_node)
    u2, x2, z2 = expansion.estimated_equilibrium(2)
    u3, x3, z3 = expansion.estimated_equilibrium(3)
    return NodeEstimate(u_node, u2, u3, (u2 - u_node) / u_node, (u3 - u_node) / u_node,
                        float(np.hypot(x2 - node.vx, z2 - node.vz)), float(np.hypot(x3 - node.vx, z3 - node.vz)))


# ---------------------------------------------------------------------------
# Many trajectories at once, and the slow-manifold view (§6.5)
# ---------------------------------------------------------------------------

@dataclass(frozen=True)
class TrajectoryBundle:
    """Trajectories sampled at common times.

    Attributes
    ----------
    t : ndarray (n_times,)
    vx, vz : ndarray (n_trajectories, n_times)
    in_range : ndarray of bool (n_trajectories,)
        Whether the angle of attack stayed in the curves' valid range
        along the whole trajectory (outside it the coefficients were held
        at their values at the edge of the range only to keep the
        integration going; such trajectories should be discarded).
    """

    t: np.ndarray
    vx: np.ndarray
    vz: np.ndarray
    in_range: np.ndarray

    def __repr__(self) -> str:
        return (f"TrajectoryBundle({self.vx.shape[0]} trajectories, t from {self.t[0]:.3g} to {self.t[-1]:.3g}, "
                f"{int(self.in_range.sum())} stay in the valid range)")


def integrate_trajectories(curves: AeroCurves, pitch: float, vx0, vz0, t_max: float, n_times: int = 2001,
                           rtol: float = 1e-9, atol: float = 1e-11) -> TrajectoryBundle:
    """Integrate many trajectories together: one DOP853 solve of the stacked system.

    The right-hand side is evaluated for all trajectories in one vectorised
    call; the step size is shared (set by the most demanding trajectory).

    Parameters
    ----------
    vx0, vz0 : array_like
        Initial velocities (rescaled), same shape.
    t_max : float
        Final (rescaled) time.
    """
    vx0 = np.atleast_1d(np.asarray(vx0, dtype=float)).ravel()
    vz0 = np.atleast_1d(np.asarray(vz0, dtype=float)).ravel()
    if vx0.shape != vz0.shape:
        raise ValueError("vx0 and vz0 must have the same shape")
    if not (np.all(np.isfinite(vx0)) and np.all(np.isfinite(vz0))):
        raise ValueError("initial velocities must be finite numbers")
    if np.any(np.hypot(vx0, vz0) == 0):
        raise ValueError("a glider at rest has no glide angle; start every trajectory with a nonzero velocity")
    n = vx0.size
    lo, hi = curves.alpha_range

    def rhs(t, y):
        vx, vz = y[:n], y[n:]
        v = np.hypot(vx, vz)
        # outside the valid range the coefficients are held at their edge values (such
        # trajectories are flagged and should be discarded); this keeps the shared step finite
        alpha = np.clip(-np.arctan2(vz, vx) + pitch, lo, hi)
        cl, cd = curves.cl(alpha), curves.cd(alpha)
        return np.concatenate([v * (-cl * vz - cd * vx), v * (cl * vx - cd * vz) - 1.0])

    t = np.linspace(0.0, t_max, n_times)
    sol = solve_ivp(rhs, (0.0, t_max), np.concatenate([vx0, vz0]), method="DOP853", t_eval=t,
                    rtol=rtol, atol=atol)
    if not sol.success:
        raise GlidelibError(f"integration failed: {sol.message}")
    vx, vz = sol.y[:n], sol.y[n:]
    alpha = -np.arctan2(vz, vx) + pitch
    lo, hi = curves.alpha_range
    in_range = np.all((alpha >= lo) & (alpha <= hi), axis=1)
    return TrajectoryBundle(sol.t, vx, vz, in_range)


@dataclass(frozen=True)
class ApproachTimes:
    """Time for each trajectory to come near the manifold and near the equilibrium (§6.5).

    Attributes
    ----------
    distance : float
        What "near" means: a distance in the rescaled velocity plane.
    t_manifold, t_equilibrium : ndarray
        First time within ``distance`` of the manifold curve and of the node
        (NaN if never within the integration time), for the trajectories kept.
    vx0, vz0 : ndarray
        Their starting points.
    landing_distance : ndarray
        Distance from the node at the moment the trajectory first comes
        within ``distance`` of the manifold: large values mean the
        trajectory joins the manifold far from the equilibrium and then
        slides along it.
    """

    distance: float
    t_manifold: np.ndarray
    t_equilibrium: np.ndarray
    vx0: np.ndarray
    vz0: np.ndarray
    landing_distance: np.ndarray

    @property
    def ratio(self) -> np.ndarray:
        return self.t_manifold / self.t_equilibrium

    def summary(self) -> dict:
        """Rounded statistics (for printing in the book)."""
        r = self.ratio
        return {
            "trajectories": int(r.size),
            "median time to manifold": round(float(np.median(self.t_manifold)), 2),
            "median time to equilibrium": round(float(np.median(self.t_equilibrium)), 2),
            "median ratio": round(float(np.median(r)), 2),
            "90th percentile ratio": round(float(np.percentile(r, 90)), 2),
            "median landing distance from the node": round(float(np.median(self.landing_distance)), 3),
        }

    def __repr__(self) -> str:
        return "ApproachTimes(" + ", ".join(f"{k} {v}" for k, v in self.summary().items()) + ")"


def _first_time(t, mask):
    hit = mask.any(axis=1)
    first = np.argmax(mask, axis=1)
    return np.where(hit, t[first], np.nan)


def approach_times(bundle: TrajectoryBundle, manifold: TerminalVelocityManifold, distance: float = 1e-2,
                   extra_curves=()) -> ApproachTimes:
    """First times at which trajectories come within ``distance`` of the manifold and of its node.

    Parameters
    ----------
    bundle : TrajectoryBundle
    manifold : TerminalVelocityManifold
        Its :meth:`~TerminalVelocityManifold.full_curve` is the curve measured against.
    distance : float
        What "near" means, in the rescaled velocity plane.
    extra_curves : sequence of (vx, vz)
        Further curves counted as part of the manifold (for example a
        trajectory that the others are seen to converge onto).

    Trajectories that leave the valid range or never reach the node are dropped.
    """
    if not distance > 0:
        raise ValueError(f"distance must be positive, got {distance}")
    cx, cy = manifold.full_curve()
    d_man = distance_to_curve(bundle.vx, bundle.vz, cx, cy)
    for ex_x, ex_z in extra_curves:
        d_man = np.minimum(d_man, distance_to_curve(bundle.vx, bundle.vz, ex_x, ex_z))
    d_eq = np.hypot(bundle.vx - manifold.node.vx, bundle.vz - manifold.node.vz)
    near = d_man <= distance
    t_m = _first_time(bundle.t, near)
    t_e = _first_time(bundle.t, d_eq <= distance)
    landing = d_eq[np.arange(len(near)), np.argmax(near, axis=1)]
    keep = bundle.in_range & np.isfinite(t_e) & np.isfinite(t_m)
    return ApproachTimes(float(distance), t_m[keep], t_e[keep], bundle.vx[keep, 0], bundle.vz[keep, 0],
                         landing[keep])


def authors_manifold_curves():
    """The 2017 authors' 2nd- and 3rd-order manifold approximations for the airfoil snake at pitch 5 deg.

    Read from the reference data (``airfoil snake manifold/manifold_2nd_order.csv`` and
    ``manifold_3rd_order.csv``, columns vx, vz) with :func:`glidelib.data.fetch`.

    Returns
    -------
    dict
        ``{2: (vx, vz), 3: (vx, vz)}``.
    """
    from .data import fetch

    out = {}
    for order, word in ((2, "2nd"), (3, "3rd")):
        table = np.loadtxt(fetch(f"airfoil snake manifold/manifold_{word}_order.csv"), delimiter=",", ndmin=2)
        out[order] = (table[:, 0], table[:, 1])
    return out


def authors_manifold_saddle():
    """The row of the 2017 authors' saddle table on which their manifold curves are centred.

    Their curves (:func:`authors_manifold_curves`) pass through a point that
    is a saddle of their table
    ``airfoil snake manifold/airfoil_snake_manifold_saddle_data.csv`` (pitch
    grid of 0.0125 deg); this returns the pitch (rad), glide angle (rad) and
    speed of the row nearest to the middle point of the 2nd-order curve, and
    that point's distance from it.
    """
    from .data import load_csv_columns

    table = load_csv_columns("airfoil snake manifold/airfoil_snake_manifold_saddle_data.csv")
    gamma = table["gamma"]
    v = (table["cl"] ** 2 + table["cd"] ** 2) ** -0.25
    vx, vz = v * np.cos(gamma), -v * np.sin(gamma)
    cx, cz = authors_manifold_curves()[2]
    mid = cx.size // 2
    d = np.hypot(vx - cx[mid], vz - cz[mid])
    i = int(np.argmin(d))
    return float(table["pitch"][i]), float(gamma[i]), float(v[i]), float(d[i])


def acceleration_along(curves: AeroCurves, pitch: float, vx, vz):
    """Arc length from the first point and the acceleration magnitude (supplement §6.6, figure 3) along a curve."""
    return arclength(vx, vz), acceleration_magnitude(curves, pitch, np.asarray(vx), np.asarray(vz), outside="nan")


__all__ += ["acceleration_along", "authors_manifold_curves", "authors_manifold_saddle"]
