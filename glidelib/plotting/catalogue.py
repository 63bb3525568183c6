"""Figures of the introduction: each glider's measured coefficients and fitted curves."""

from __future__ import annotations

import numpy as np

from .style import new_axes

__all__ = ["plot_glider_curves"]

CL_COLOR, CD_COLOR = "#0072B2", "#D55E00"


def plot_glider_curves(ax, glider, num=400, legend=True):
    """Measured C_L, C_D (points) and the fitted curves (lines) of a :class:`~glidelib.Glider`, against alpha in degrees."""
    ax = new_axes(ax)
    lo, hi = glider.curves.alpha_range
    a = np.linspace(lo, hi, num)
    ax.plot(np.rad2deg(glider.alpha_cl), glider.cl, "o", ms=3, color=CL_COLOR, alpha=0.6)
    ax.plot(np.rad2deg(glider.alpha_cd), glider.cd, "s", ms=3, color=CD_COLOR, alpha=0.6)
    ax.plot(np.rad2deg(a), glider.curves.cl(a), color=CL_COLOR, lw=1.5, label="$C_L$")
    ax.plot(np.rad2deg(a), glider.curves.cd(a), color=CD_COLOR, lw=1.5, label="$C_D$")
    ax.axhline(0, color="0.7", lw=0.6)
    ax.set_xlabel(r"angle of attack $\alpha$ (deg)")
    ax.set_title(glider.name, fontsize=10)
    if legend:
        ax.legend(fontsize=8, loc="upper left")
    return ax
