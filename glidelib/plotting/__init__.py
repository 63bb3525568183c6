"""Figures: one style for the whole book. Every function takes an ``ax`` and returns it.

Sub-modules by subject (``stability``, ``polar``, ``kinematics``,
``bifurcation``, ``manifolds``) draw their figures with the colours and
markers of :mod:`glidelib.plotting.style`.
"""

from . import manifolds
from .style import KIND_COLORS, KIND_MARKERS, book_style, equilibrium_legend_handles, new_axes, plot_equilibria

__all__ = ["KIND_COLORS", "KIND_MARKERS", "book_style", "equilibrium_legend_handles", "new_axes", "plot_equilibria"]
