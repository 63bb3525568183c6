"""Figures of the constant-coefficient chapter: velocity polar diagram with the 5 % band (supplement figure 1)."""

from __future__ import annotations

import numpy as np

from ..constant import DEFAULT_BOX, equilibrium_band
from .style import new_axes, plot_equilibria

__all__ = ["plot_trajectories", "plot_equilibrium_band", "plot_low_acceleration", "finish_velocity_axes"]


def plot_trajectories(ax, trajectories, color="0.35", lw=0.8, arrows=True, **kwargs):
    """Draw velocity trajectories (:class:`~glidelib.constant.GlideTrajectory`) in the (vx, vz) plane."""
    ax = new_axes(ax)
    for tr in trajectories:
        ax.plot(tr.vx, tr.vz, color=color, lw=lw, **kwargs)
        if arrows and tr.t.size > 12:
            i = max(1, tr.t.size // 30)
            ax.annotate("", xy=(tr.vx[i + 1], tr.vz[i + 1]), xytext=(tr.vx[i], tr.vz[i]),
                        arrowprops=dict(arrowstyle="->", color=color, lw=lw))
    return ax


def plot_equilibrium_band(ax, gamma_star, fraction=0.05, box=DEFAULT_BOX, color="#009E73", alpha=0.25,
                          label="glide angle within 5% of $\\gamma^*$"):
    """Shade the wedge of velocities whose glide angle is within ``fraction`` of gamma* (Socha et al. 2010)."""
    ax = new_axes(ax)
    lo, hi = equilibrium_band(gamma_star, fraction)
    r = 2.0 * np.hypot(*(max(abs(a), abs(b)) for a, b in box))
    ang = np.linspace(lo, hi, 50)
    xs = np.concatenate([[0.0], r * np.cos(ang), [0.0]])
    zs = np.concatenate([[0.0], -r * np.sin(ang), [0.0]])
    ax.fill(xs, zs, color=color, alpha=alpha, lw=0, label=label, zorder=1)
    return ax


def plot_low_acceleration(ax, grid, threshold=0.1, color="#F0E442", alpha=0.7, label=None):
    """Shade where the acceleration magnitude of a :class:`~glidelib.constant.VelocityGrid` is below ``threshold``."""
    ax = new_axes(ax)
    ax.contourf(grid.vx, grid.vz, grid.accel, levels=[0, threshold], colors=[color], alpha=alpha, zorder=1.5)
    ax.contour(grid.vx, grid.vz, grid.accel, levels=[threshold], colors=["0.2"], linewidths=0.8, zorder=1.6)
    if label:
        ax.fill([], [], color=color, alpha=alpha, label=label)
    return ax


def finish_velocity_axes(ax, box=DEFAULT_BOX, equilibria=()):
    """Axis limits, equal aspect, labels and equilibrium markers of a velocity polar diagram."""
    (x0, x1), (z0, z1) = box
    plot_equilibria(ax, equilibria)
    ax.set_xlim(x0, x1)
    ax.set_ylim(z0, z1)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$\hat v_x$")
    ax.set_ylabel(r"$\hat v_z$")
    return ax
