"""Figures of the scaling chapter: epsilon across species against body mass (paper figure 8)."""

from __future__ import annotations

import numpy as np

from .style import new_axes

__all__ = ["GROUP_STYLE", "plot_by_group"]

#: marker and colour of each group of epsilon.csv (Okabe-Ito palette)
GROUP_STYLE = {
    "Mammalian spp.": ("o", "#0072B2"),
    "Draco spp.": ("^", "#009E73"),
    "Fish": ("s", "#56B4E9"),
    "Dragonfly": ("D", "#CC79A7"),
    "Squid": ("v", "#E69F00"),
    "Snake": ("P", "#D55E00"),
}


def plot_by_group(ax, table, y, x=None, ylabel="", open_markers=False, legend=True, size=36, label_suffix=""):
    """Log-log scatter of ``y`` (one value per row of an :class:`~glidelib.scaling_table.EpsilonTable`)
    against body mass in grams (or ``x``), one marker per group."""
    ax = new_axes(ax)
    x = table.mass * 1e3 if x is None else np.asarray(x)
    y = np.asarray(y, dtype=float)
    for group in table.groups():
        marker, color = GROUP_STYLE.get(group, ("o", "0.4"))
        m = (table.group == group) & np.isfinite(y)
        if not m.any():
            continue
        face = "none" if open_markers else color
        ax.scatter(x[m], y[m], s=size, marker=marker, facecolors=face, edgecolors=color, linewidths=1.0,
                   label=(group + label_suffix) if legend else None, zorder=3)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("body mass (g)")
    ax.set_ylabel(ylabel)
    return ax
