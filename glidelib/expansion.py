r"""Expansion of the polar equations about an equilibrium (supplement §6.1, eqs. 6.1-6.21).

In the shifted coordinates :math:`\psi = \gamma - \gamma^*`, :math:`r = \hat v - \hat v^*`
(6.1) the polar equations of motion (6.3) are

.. math::

    \psi' = -(\hat v^* + r)\, C_L(\alpha^* + \psi) + \frac{\cos(\gamma^* + \psi)}{\hat v^* + r},
    \qquad
    r' = -(\hat v^* + r)^2\, C_D(\alpha^* + \psi) + \sin(\gamma^* + \psi).

This module derives their Taylor expansion to third order in :math:`(\psi, r)`
with SymPy: the coefficient curves are replaced by their Taylor polynomials
:math:`C(\alpha^*+\psi) = C + C'\psi + C''\psi^2/2 + C'''\psi^3/6`, the
equilibrium relations (6.2) :math:`\cos\gamma^* = \hat v^{*2} C_L`,
:math:`\sin\gamma^* = \hat v^{*2} C_D` are substituted, and the result is
expanded in total degree.  Nothing is typed in from the supplement except in
:func:`supplement_printed_coefficients`, which holds the supplement's printed
coefficients *as data, for comparison only*.

The symbolic coefficients are lambdified once (cached) and evaluated for a
given :class:`~glidelib.AeroCurves` and :class:`~glidelib.Equilibrium` by
:func:`polar_expansion`.  :func:`fit_polar_field` is the independent check: a
least-squares polynomial fit to the true vector field
:func:`glidelib.model.polar_rhs` sampled near the equilibrium.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from .curves import AeroCurves
from .equilibria import Equilibrium
from .model import polar_rhs

__all__ = [
    "MAX_ORDER",
    "expansion_symbols",
    "symbolic_polar_expansion",
    "PolarExpansion",
    "polar_expansion",
    "fit_polar_field",
    "smooth_radius",
    "supplement_printed_coefficients",
    "CoefficientCheck",
    "compare_with_supplement",
]

#: highest order available: AeroCurves provide derivatives up to the third
MAX_ORDER = 3


@lru_cache(maxsize=None)
def expansion_symbols():
    """The SymPy symbols of the expansion.

    Returns
    -------
    dict
        ``psi``, ``r`` (the shifted state, 6.1), ``v`` (the equilibrium speed
        v*), ``CL`` and ``CD`` (tuples of four symbols: the coefficient and its
        first three derivatives with respect to alpha at alpha*).
    """
    psi, r = sp.symbols("psi r", real=True)
    v = sp.Symbol("v", positive=True)
    cl = sp.symbols("C_L C_L' C_L'' C_L'''", real=True)
    cd = sp.symbols("C_D C_D' C_D'' C_D'''", real=True)
    return {"psi": psi, "r": r, "v": v, "CL": cl, "CD": cd}


@lru_cache(maxsize=None)
def symbolic_polar_expansion(order: int = MAX_ORDER):
    r"""Taylor coefficients of (psi', r') about an equilibrium, derived with SymPy.

    Implements the derivation of supplement (6.3)-(6.21) from the equations
    of motion (6.3) and the equilibrium relations (6.2).

    Parameters
    ----------
    order : int
        Highest total degree in (psi, r), 1 to 3.

    Returns
    -------
    dict
        ``{(k, i, j): expr}``: the coefficient of :math:`\psi^i r^j` in
        component ``k`` (0: psi', 1: r'), for ``1 <= i + j <= order``, as
        expressions in the symbols of :func:`expansion_symbols`.
    """
    if order not in range(1, MAX_ORDER + 1):
        raise ValueError(f"order must be 1, 2 or 3 (derivatives of C_L, C_D stop at the third), got {order}")
    s = expansion_symbols()
    psi, r, v = s["psi"], s["r"], s["v"]
    t = sp.Symbol("t")
    cl = sum(c * psi**n / sp.factorial(n) for n, c in enumerate(s["CL"]))
    cd = sum(c * psi**n / sp.factorial(n) for n, c in enumerate(s["CD"]))
    cos_g, sin_g = v**2 * s["CL"][0], v**2 * s["CD"][0]  # (6.2)
    cos_shift = cos_g * sp.cos(psi) - sin_g * sp.sin(psi)  # (6.5)
    sin_shift = sin_g * sp.cos(psi) + cos_g * sp.sin(psi)  # (6.14)
    fields = (-(v + r) * cl + cos_shift / (v + r), -((v + r) ** 2) * cd + sin_shift)
    out = {}
    for k, f in enumerate(fields):
        # scale the state by t and expand in t: the t^n term has total degree n
        ft = f.subs({psi: t * psi, r: t * r}, simultaneous=True)
        series = sp.series(ft, t, 0, order + 1).removeO()
        poly = sp.Poly(sp.expand(series.subs(t, 1)), psi, r)
        for (i, j), c in poly.terms():
            if 1 <= i + j <= order:
                out[(k, i, j)] = sp.factor(sp.simplify(c))
        # the constant term must vanish at an equilibrium
        const = sp.simplify(poly.coeff_monomial(1))
        if const != 0:  # pragma: no cover - guards the derivation itself
            raise AssertionError(f"nonzero constant term {const} in component {k}")
    for k in range(2):
        for i in range(order + 1):
            for j in range(order + 1 - i):
                if i + j >= 1:
                    out.setdefault((k, i, j), sp.Integer(0))
    return out


@lru_cache(maxsize=None)
def _lambdified(order: int):
    s = expansion_symbols()
    coefs = symbolic_polar_expansion(order)
    keys = sorted(coefs)
    args = (s["v"],) + tuple(s["CL"]) + tuple(s["CD"])
    fn = sp.lambdify(args, [coefs[key] for key in keys], modules="numpy")
    return keys, fn


def _curve_values(curves: AeroCurves, alpha: float):
    cl = tuple(float(curves.cl(alpha, n)) for n in range(4))
    cd = tuple(float(curves.cd(alpha, n)) for n in range(4))
    return cl, cd


@dataclass(frozen=True)
class PolarExpansion:
    r"""Taylor coefficients of the polar vector field about an equilibrium.

    Attributes
    ----------
    equilibrium : Equilibrium
    order : int
    coefficients : ndarray, shape (2, order+1, order+1)
        ``coefficients[k, i, j]`` multiplies :math:`\psi^i r^j` in component
        ``k`` (0: psi', 1: r'); entries with ``i + j > order`` or ``i + j == 0`` are 0.
    cl, cd : tuple of float
        C_L, C_L', C_L'', C_L''' and C_D, ... at alpha* that went in.
    """

    equilibrium: Equilibrium
    order: int
    coefficients: np.ndarray
    cl: tuple
    cd: tuple

    @property
    def linear(self) -> np.ndarray:
        """The matrix A of (6.18)/(6.22)."""
        c = self.coefficients
        return np.array([[c[0, 1, 0], c[0, 0, 1]], [c[1, 1, 0], c[1, 0, 1]]])

    def homogeneous(self, degree: int) -> np.ndarray:
        """The coefficients of total degree ``degree`` only (same shape, others zeroed)."""
        n = self.order + 1
        i, j = np.indices((n, n))
        return np.where((i + j == degree)[None], self.coefficients, 0.0)

    def __call__(self, psi, r, max_degree: int | None = None):
        """Evaluate the truncated expansion (psi', r') at (psi, r) (arrays broadcast)."""
        return evaluate_bivariate(self.coefficients, psi, r, max_degree)

    def __repr__(self) -> str:
        c = self.coefficients
        rows = []
        for k, name in enumerate(("psi'", "r'")):
            terms = []
            for i in range(self.order + 1):
                for j in range(self.order + 1 - i):
                    if i + j:
                        terms.append(f"{c[k, i, j]:+.4g} {_monomial(i, j)}")
            rows.append(f"  {name} = " + " ".join(terms))
        eq = self.equilibrium
        return (f"PolarExpansion(order {self.order} about the {eq.kind} at alpha "
                f"{eq.alpha_deg:.2f} deg, pitch {eq.pitch_deg:.2f} deg:\n" + "\n".join(rows) + ")")


def _monomial(i: int, j: int) -> str:
    p = "" if i == 0 else ("psi" if i == 1 else f"psi^{i}")
    q = "" if j == 0 else ("r" if j == 1 else f"r^{j}")
    return " ".join(x for x in (p, q) if x)


def evaluate_bivariate(coefficients, psi, r, max_degree: int | None = None):
    """Evaluate ``sum c[k, i, j] psi^i r^j`` for k = 0, 1 (vectorised)."""
    c = np.asarray(coefficients, dtype=float)
    psi = np.asarray(psi, dtype=float)
    r = np.asarray(r, dtype=float)
    n = c.shape[1]
    i, j = np.indices((n, n))
    if max_degree is not None:
        c = np.where((i + j <= max_degree)[None], c, 0.0)
    p_pow = np.stack([psi**m for m in range(n)])  # (n, ...)
    r_pow = np.stack([r**m for m in range(n)])
    out = np.einsum("kij,i...,j...->k...", c, p_pow, r_pow)
    return out[0], out[1]


def polar_expansion(curves: AeroCurves, equilibrium: Equilibrium, order: int = MAX_ORDER) -> PolarExpansion:
    """Numeric Taylor coefficients (6.13), (6.17) of the polar field about ``equilibrium``.

    Parameters
    ----------
    curves : AeroCurves
        The curves the equilibrium belongs to.
    equilibrium : Equilibrium
        From :func:`glidelib.equilibria` or :func:`glidelib.equilibrium_at`.
    order : int
        Highest total degree, 1 to 3.

    Returns
    -------
    PolarExpansion
    """
    keys, fn = _lambdified(order)
    cl, cd = _curve_values(curves, equilibrium.alpha)
    values = fn(float(equilibrium.v), *cl, *cd)
    c = np.zeros((2, order + 1, order + 1))
    for (k, i, j), val in zip(keys, values):
        c[k, i, j] = float(val)
    return PolarExpansion(equilibrium, order, c, cl, cd)


def smooth_radius(curves: AeroCurves, alpha: float) -> float:
    """Distance in alpha (rad) from ``alpha`` to the nearest point where the curves stop being smooth.

    Spline fits are piecewise polynomials: across a knot a derivative jumps,
    so a Taylor expansion (or a polynomial fit of the vector field) only
    describes the field within this distance.  Polynomial curves are smooth
    everywhere, so the distance to the end of the valid range is returned.
    """
    lo, hi = curves.alpha_range
    d = min(alpha - lo, hi - alpha)
    knots = curves.knots
    if knots.size:
        d = min(d, float(np.min(np.abs(knots - alpha))))
    return float(d)


def fit_polar_field(
    curves: AeroCurves,
    equilibrium: Equilibrium,
    radius: float | None = None,
    degree: int = 7,
    points_per_axis: int = 41,
) -> np.ndarray:
    r"""Fit a polynomial to the true polar vector field near an equilibrium (independent check).

    Samples :func:`glidelib.model.polar_rhs` on a Chebyshev grid of
    ``points_per_axis``\ :sup:`2` points in the square
    :math:`|\psi|, |r| \le` ``radius`` and fits all monomials
    :math:`\psi^i r^j`, :math:`i + j \le` ``degree`` by least squares.  The
    low-order coefficients of the fit converge to the Taylor coefficients as
    ``radius**(degree + 1 - n)`` for degree n.

    Parameters
    ----------
    radius : float, optional
        Half-width of the sampled square. Default: 0.8 times
        :func:`smooth_radius` (so spline knots are not crossed), at most 0.05.
    degree : int
        Degree of the fitted polynomial.

    Returns
    -------
    ndarray, shape (2, degree+1, degree+1)
        Fitted coefficients, laid out as :attr:`PolarExpansion.coefficients`.
    """
    if radius is None:
        radius = min(0.05, 0.8 * smooth_radius(curves, equilibrium.alpha))
    if not (radius > 0 and np.isfinite(radius)):
        raise ValueError(f"radius must be a positive number, got {radius}")
    nodes = np.cos(np.pi * (np.arange(points_per_axis) + 0.5) / points_per_axis)
    ps, rs = np.meshgrid(nodes, nodes, indexing="ij")
    ps, rs = ps.ravel(), rs.ravel()
    d_gamma, d_v = polar_rhs(curves, equilibrium.pitch, equilibrium.gamma + radius * ps, equilibrium.v + radius * rs)
    exps = [(i, j) for i in range(degree + 1) for j in range(degree + 1 - i)]
    design = np.stack([ps**i * rs**j for i, j in exps], axis=1)
    sol, *_ = np.linalg.lstsq(design, np.stack([d_gamma, d_v], axis=1), rcond=None)
    c = np.zeros((2, degree + 1, degree + 1))
    for row, (i, j) in enumerate(exps):
        c[:, i, j] = sol[row] / radius ** (i + j)
    return c


# ---------------------------------------------------------------------------
# The supplement's printed coefficients, as data, for comparison only
# ---------------------------------------------------------------------------

def supplement_printed_coefficients():
    r"""The expansion coefficients AS PRINTED IN THE SUPPLEMENT, typed in for comparison only.

    Nothing in glidelib computes with these; they exist so that
    :func:`compare_with_supplement` can show where the printed formulas
    agree with the derivation of :func:`symbolic_polar_expansion` and where
    they do not.

    Returns
    -------
    list of (str, str, tuple, sympy.Expr)
        ``(where, name, (k, i, j), printed_expression)``: the equation or list
        it is printed in, the printed name of the coefficient, the term it
        multiplies (component k: 0 for psi', 1 for r'; psi^i r^j) and the
        expression as printed.
    """
    s = expansion_symbols()
    v = s["v"]
    CL, dCL, ddCL, dddCL = s["CL"]
    CD, dCD, ddCD, dddCD = s["CD"]
    half, sixth = sp.Rational(1, 2), sp.Rational(1, 6)
    # (6.13): psi' expansion as printed
    psi_613 = {
        (1, 0): v * (-dCL - CD), (0, 1): 2 * (-CL),
        (2, 0): v / 2 * (-ddCL - CL), (1, 1): (-dCL + CD), (0, 2): CL / v,
        (3, 0): v / 6 * (CD - dddCL), (2, 1): half * (CL - ddCL), (1, 2): -CD / v, (0, 3): -CL / v**2,
    }
    # (6.17): r' expansion as printed
    r_617 = {
        (1, 0): v**2 * (-dCD + CL), (0, 1): 2 * (-v * CD),
        (2, 0): v**2 / 2 * (-CD - ddCD), (1, 1): 2 * v * (-dCD), (0, 2): -CD,
        (3, 0): v**2 / 6 * (-CL - dddCD), (2, 1): v * (-ddCD), (1, 2): half * (-dCD), (0, 3): sp.Integer(0),
    }
    # (6.20), (6.21): the nonlinear part F as printed
    f1_620 = {
        (2, 0): v / 2 * (-CL - ddCL), (1, 1): (CD - dCL), (0, 2): CL / v,
        (3, 0): v / 6 * (CD - dddCL), (2, 1): half * (CL - ddCL), (1, 2): -CD / v, (0, 3): -CL / v**2,
    }
    f2_621 = {
        (2, 0): v**2 / 2 * (-CD - ddCD), (1, 1): 2 * v * (-dCD), (0, 2): -CD,
        (3, 0): v**2 / 6 * (-CL - dddCD), (2, 1): v * (-ddCD), (1, 2): half * (-dCD), (0, 3): sp.Integer(0),
    }
    # the list under (6.63) and the A_i, B_i of §6.4
    list_663 = [
        ("a^1", (0, 2, 0), v / 2 * (-CL - ddCL)), ("b^1", (0, 1, 1), CD - dCD), ("c^1", (0, 0, 2), CL / v),
        ("a^2", (1, 2, 0), v**2 / 2 * (-CD - ddCD)), ("b^2", (1, 1, 1), 2 * v * (-dCD)), ("c^2", (1, 0, 2), -CD),
    ]
    list_64 = [
        ("A_1", (0, 3, 0), v / 6 * (CD - dddCL)), ("A_2", (0, 2, 1), half * (CL - ddCL)),
        ("A_3", (0, 1, 2), -CD / v), ("A_4", (0, 0, 3), -CL / v**2),
        ("B_1", (1, 3, 0), v**2 / 6 * (-CL - dddCD)), ("B_2", (1, 2, 1), v * (-ddCD)),
        ("B_3", (1, 1, 2), half * (-dCD)), ("B_4", (1, 0, 3), sp.Integer(0)),
    ]
    rows = []
    for where, table, k in (("(6.13)", psi_613, 0), ("(6.17)", r_617, 1), ("(6.20)", f1_620, 0), ("(6.21)", f2_621, 1)):
        for (i, j), expr in table.items():
            rows.append((where, f"{'psi' if k == 0 else 'r'}' [{_monomial(i, j)}]", (k, i, j), expr))
    for name, key, expr in list_663:
        rows.append(("list under (6.63)", name, key, expr))
    for name, key, expr in list_64:
        rows.append(("§6.4 A_i, B_i", name, key, expr))
    return rows


@dataclass(frozen=True)
class CoefficientCheck:
    """One printed coefficient of the supplement against the derivation and the true field.

    Attributes
    ----------
    where, name : str
        Equation (or list) and printed name of the coefficient.
    term : tuple
        (k, i, j): component k (0: psi', 1: r') and monomial psi^i r^j.
    printed, derived : sympy.Expr
        The printed expression and the one derived by :func:`symbolic_polar_expansion`.
    agrees : bool
        Whether they are identical as expressions.
    printed_value, derived_value, fitted_value : float
        Their values for the given curves and equilibrium, and the coefficient
        of a polynomial fit to the true vector field (:func:`fit_polar_field`).
    """

    where: str
    name: str
    term: tuple
    printed: sp.Expr
    derived: sp.Expr
    agrees: bool
    printed_value: float
    derived_value: float
    fitted_value: float

    def __repr__(self) -> str:
        flag = "agrees" if self.agrees else "DIFFERS"
        return (f"{self.where} {self.name}: {flag}; printed {sp.sstr(self.printed)} = {self.printed_value:.5g}, "
                f"derived {sp.sstr(self.derived)} = {self.derived_value:.5g}, fit of true field {self.fitted_value:.5g}")


def compare_with_supplement(curves: AeroCurves, equilibrium: Equilibrium, radius: float | None = None):
    """Every printed coefficient of (6.13), (6.17), (6.20), (6.21), the list under (6.63) and §6.4's A_i, B_i.

    Each row compares the coefficient as printed in the supplement with the
    SymPy derivation, symbolically, and settles any difference numerically
    with a polynomial fit of the true vector field around ``equilibrium``.

    Returns
    -------
    list of CoefficientCheck
    """
    s = expansion_symbols()
    derived = symbolic_polar_expansion(MAX_ORDER)
    cl, cd = _curve_values(curves, equilibrium.alpha)
    subs = {s["v"]: float(equilibrium.v), **dict(zip(s["CL"], cl)), **dict(zip(s["CD"], cd))}
    fit = fit_polar_field(curves, equilibrium, radius=radius)
    out = []
    for where, name, key, printed in supplement_printed_coefficients():
        d = derived[key]
        agrees = sp.simplify(sp.expand(printed - d)) == 0
        out.append(CoefficientCheck(
            where, name, key, printed, d, bool(agrees),
            float(printed.subs(subs)), float(d.subs(subs)), float(fit[key]),
        ))
    return out
