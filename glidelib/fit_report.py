"""How each glider of the catalogue is fitted: settings, data and residuals, for the book's introduction.

The settings themselves live in :data:`glidelib.gliders.FIT_SETTINGS`; this
module only reports them next to what they do to the data.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .gliders import FIT_SETTINGS, gliders, load_glider

__all__ = ["FitSummary", "fit_summary", "fit_table"]


@dataclass(frozen=True)
class FitSummary:
    """One glider's fit: spline degree ``k``, smoothing ``s``, range, pitches, data and residuals.

    Attributes
    ----------
    name, source : str
    k : int
        Spline degree.
    s_cl, s_cd : float
        FITPACK smoothing factors (upper bound of the sum of squared residuals).
    alpha_min_deg, alpha_max_deg : float
        Valid range of the curves, in degrees.
    pitches_deg : tuple of float
        The pitches of the paper's figures.
    n_cl, n_cd : int
        Measured points.
    rms_cl, rms_cd : float
        Root-mean-square residual of the fit at the measured points.
    """

    name: str
    source: str
    k: int
    s_cl: float
    s_cd: float
    alpha_min_deg: float
    alpha_max_deg: float
    pitches_deg: tuple
    n_cl: int
    n_cd: int
    rms_cl: float
    rms_cd: float

    def __repr__(self) -> str:
        pit = ", ".join(f"{p:g}" for p in self.pitches_deg)
        return (f"{self.name:25s} k={self.k} s={self.s_cl:<7g} alpha {self.alpha_min_deg:6.1f} to "
                f"{self.alpha_max_deg:5.1f} deg  pitches [{pit}] deg  points {self.n_cl:3d}/{self.n_cd:3d}  "
                f"rms residual {self.rms_cl:.4f}/{self.rms_cd:.4f}")


def fit_summary(name: str) -> FitSummary:
    """The :class:`FitSummary` of the glider ``name`` (see :func:`glidelib.gliders`)."""
    g = load_glider(name)
    st = FIT_SETTINGS.get(g.name)
    k = st.k if st else -1
    s_cl, s_cd = st.s if st else (np.nan, np.nan)
    res_cl = g.cl - g.curves.cl(g.alpha_cl, outside="extrapolate")
    res_cd = g.cd - g.curves.cd(g.alpha_cd, outside="extrapolate")
    lo, hi = g.curves.alpha_range_deg
    return FitSummary(g.name, g.source, int(k), float(s_cl), float(s_cd), lo, hi, g.pitches_deg,
                      int(g.alpha_cl.size), int(g.alpha_cd.size),
                      float(np.sqrt(np.mean(res_cl**2))), float(np.sqrt(np.mean(res_cd**2))))


def fit_table(names=None) -> list[FitSummary]:
    """:func:`fit_summary` of every glider of :data:`~glidelib.gliders.FIT_SETTINGS` (or of ``names``)."""
    names = [n for n in gliders() if n in FIT_SETTINGS] if names is None else names
    return [fit_summary(n) for n in names]
