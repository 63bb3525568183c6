r"""Figures of the linear-stability chapter: the (tau, Delta) plane of (6.24)-(6.26).

In the scaled coordinates the trace is :math:`-C_D\hat v^*\tau` and the
determinant :math:`2C_D^2\hat v^{*2}\Delta` (6.25), so the regions are:
saddle below :math:`\Delta = 0`; stable (right, :math:`\tau > 0`) or
unstable (left); node outside the parabola :math:`\tau^2 = 8\Delta`,
focus inside it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from matplotlib.collections import LineCollection

from ..equilibria import tau_delta
from .style import KIND_COLORS, new_axes, plot_equilibria

__all__ = ["plot_tau_delta_regions", "plot_branch_tau_delta", "plot_equilibria_tau_delta"]


def plot_tau_delta_regions(ax=None, tau_lim=(-6.0, 14.0), delta_lim=(-6.0, 14.0), labels=True, alpha=0.18):
    """Shade the saddle, node and focus regions of the (tau, Delta) plane and draw their borders.

    Borders: Delta = 0 (saddle), tau^2 = 8 Delta (node/focus), tau = 0
    for Delta > 0 (stable/unstable; a Hopf bifurcation crosses it).
    """
    ax = new_axes(ax)
    t = np.linspace(*tau_lim, 801)
    top = delta_lim[1]
    para = t**2 / 8
    ax.axhspan(delta_lim[0], 0, color=KIND_COLORS["saddle"], alpha=alpha, lw=0)
    stable, unstable = t >= 0, t <= 0
    # nodes: between Delta = 0 and the parabola; foci: above the parabola
    ax.fill_between(t[stable], 0, np.minimum(para[stable], top), color=KIND_COLORS["stable node"], alpha=alpha, lw=0)
    ax.fill_between(t[stable], np.minimum(para[stable], top), top, color=KIND_COLORS["stable focus"], alpha=alpha, lw=0)
    ax.fill_between(t[unstable], 0, np.minimum(para[unstable], top), color=KIND_COLORS["unstable node"], alpha=alpha, lw=0)
    ax.fill_between(t[unstable], np.minimum(para[unstable], top), top, color=KIND_COLORS["unstable focus"], alpha=alpha, lw=0)
    ax.plot(t, para, color="0.3", lw=1, ls="--")
    ax.axhline(0, color="0.3", lw=1)
    ax.plot([0, 0], [0, top], color="0.3", lw=1, ls=":")
    if labels:
        kw = dict(fontsize=8, ha="center", va="center", color="0.15")
        tr, dr = tau_lim[1] - tau_lim[0], delta_lim[1] - delta_lim[0]
        ax.text(tau_lim[0] + 0.5 * tr, delta_lim[0] + 0.1 * dr, "saddle", **kw)
        t_node = 0.8 * tau_lim[1]
        ax.text(t_node, 0.45 * min(t_node**2 / 8, top), "stable\nnode", **kw)
        ax.text(0.3 * tau_lim[1], top - 0.08 * dr, "stable\nfocus", **kw)
        ax.text(0.3 * tau_lim[0], top - 0.08 * dr, "unstable\nfocus", **kw)
        if tau_lim[0] < -4:
            t_un = 0.8 * tau_lim[0]
            ax.text(t_un, 0.45 * min(t_un**2 / 8, top), "unstable\nnode", **kw)
    ax.set_xlim(tau_lim)
    ax.set_ylim(delta_lim)
    ax.set_xlabel(r"$\tau = C_L'/C_D + 3$")
    ax.set_ylabel(r"$\Delta = (C_L/C_D)' + (C_L/C_D)^2 + 1$")
    return ax


def plot_branch_tau_delta(ax, branch, pitch_lim_deg=(-40.0, 40.0), cmap="viridis", lw=2.0, add_colorbar=True):
    """Trace one glider's equilibria (a :class:`~glidelib.stability.BranchStability`) in the (tau, Delta) plane.

    The line is coloured by the pitch (deg) at which each point is an
    equilibrium; pitches outside ``pitch_lim_deg`` are drawn grey.
    """
    ax = new_axes(ax)
    pts = np.column_stack([branch.tau, branch.delta])
    segs = np.stack([pts[:-1], pts[1:]], axis=1)
    pitch = np.rad2deg(0.5 * (branch.pitch[:-1] + branch.pitch[1:]))
    inside = (pitch >= pitch_lim_deg[0]) & (pitch <= pitch_lim_deg[1])
    ax.add_collection(LineCollection(segs[~inside], colors="0.7", linewidths=0.8 * lw, zorder=2))
    lc = LineCollection(segs[inside], cmap=cmap, linewidths=lw, zorder=3)
    lc.set_array(pitch[inside])
    lc.set_clim(*pitch_lim_deg)
    ax.add_collection(lc)
    if add_colorbar:
        cb = ax.figure.colorbar(lc, ax=ax, shrink=0.85)
        cb.set_label("pitch (deg)")
    if branch.label:
        ax.set_title(branch.label, fontsize=10)
    return ax


def plot_equilibria_tau_delta(ax, curves, equilibria, size=50):
    """Mark equilibria (e.g. those at the paper's pitches) at their (tau, Delta) with their kind's marker."""
    records = []
    for eq in equilibria:
        tau, delta = tau_delta(curves, eq.alpha)
        records.append(_TauDeltaPoint(eq.kind, float(tau), float(delta)))
    return plot_equilibria(ax, records, x="tau", y="delta", size=size)


@dataclass(frozen=True)
class _TauDeltaPoint:
    kind: str
    tau: float
    delta: float
