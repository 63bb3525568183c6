"""Figures of the Hopf chapter: pitch bifurcation diagrams (figure 6, 7b) and limit cycles (7c).

Every function takes an ``ax`` (a new one if None) and returns it.
"""

from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D

from .style import KIND_COLORS, new_axes

__all__ = [
    "plot_bifurcation_diagram",
    "plot_limit_cycle_branch",
    "plot_cycle_orbit",
    "plot_amplitude_scaling",
    "plot_cycle_polar_diagram",
    "bifurcation_legend_handles",
]

_INVALID_COLOR = "0.88"


def _kind_runs(kind):
    """(start, stop) index pairs of runs of equal kind (stop inclusive, so runs join up)."""
    change = np.flatnonzero(kind[1:] != kind[:-1]) + 1
    starts = np.concatenate([[0], change])
    stops = np.concatenate([change, [kind.size - 1]])
    return zip(starts, stops)


def plot_bifurcation_diagram(diagram, ax=None, *, pitches=(), pitch_lim_deg=(-30.0, 30.0),
                             gamma_lim_deg=(0.0, 90.0), shade_invalid=True, lw=2.2):
    """Equilibrium glide angle against pitch, coloured by kind (figure 6).

    Parameters
    ----------
    diagram : BifurcationDiagram
    pitches : sequence of float
        Pitches (rad) to mark with vertical lines (e.g. ``Glider.pitches``, figure 5).
    pitch_lim_deg, gamma_lim_deg : (float, float)
        Axis limits in degrees.
    shade_invalid : bool
        Shade the (pitch, gamma) region where alpha = gamma + pitch leaves the
        curves' valid range: no equilibrium can be computed there.
    """
    ax = new_axes(ax)
    if shade_invalid:
        lo, hi = diagram.curves.alpha_range_deg
        p = np.linspace(*pitch_lim_deg, 200)
        g0, g1 = gamma_lim_deg
        if np.isfinite(lo):
            ax.fill_between(p, g0, np.clip(lo - p, g0, g1), color=_INVALID_COLOR, lw=0, zorder=0)
        if np.isfinite(hi):
            ax.fill_between(p, np.clip(hi - p, g0, g1), g1, color=_INVALID_COLOR, lw=0, zorder=0)
    for b in diagram.branches:
        p, g = np.rad2deg(b.pitch), np.rad2deg(b.gamma)
        for s, e in _kind_runs(b.kind):
            ax.plot(p[s : e + 1], g[s : e + 1], color=KIND_COLORS[b.kind[s]], lw=lw, solid_capstyle="butt", zorder=2)
    for f in diagram.folds:
        ax.plot(f.pitch_deg, f.gamma_deg, "o", ms=5, mfc="white", mec="black", zorder=4)
    for h in diagram.hopfs:
        ax.plot(h.pitch_deg, h.gamma_deg, "*", ms=11, mfc="black", mec="white", zorder=5)
    for pt in pitches:
        ax.axvline(np.rad2deg(pt), color="0.4", lw=0.8, ls="--", zorder=1)
    ax.set_xlim(*pitch_lim_deg)
    ax.set_ylim(*gamma_lim_deg)
    ax.set_xlabel(r"pitch $\theta$ (deg)")
    ax.set_ylabel(r"glide angle $\gamma^*$ (deg)")
    return ax


def bifurcation_legend_handles(kinds=None, folds=True, hopfs=True, invalid=True):
    """Legend handles for :func:`plot_bifurcation_diagram`."""
    kinds = list(KIND_COLORS) if kinds is None else [k for k in KIND_COLORS if k in set(kinds)]
    h = [Line2D([], [], color=KIND_COLORS[k], lw=2.2, label=k) for k in kinds]
    if folds:
        h.append(Line2D([], [], ls="none", marker="o", ms=5, mfc="white", mec="black", label="fold"))
    if hopfs:
        h.append(Line2D([], [], ls="none", marker="*", ms=11, mfc="black", mec="white", label="Hopf point"))
    if invalid:
        h.append(Line2D([], [], color=_INVALID_COLOR, lw=8, label=r"$\alpha$ outside the data"))
    return h


def plot_limit_cycle_branch(branch, ax=None, *, color="black", label="limit cycle", predicted=True, **kwargs):
    """Glide-angle extremes of the cycles against pitch, solid where stable, dashed where unstable (figure 7b).

    With ``predicted`` the normal-form amplitude (6.43) about the Hopf point is drawn as a thin line.
    """
    ax = new_axes(ax)
    if len(branch) == 0:
        return ax
    p = np.rad2deg(branch.pitch)
    stable = branch.stable
    for j, ext in enumerate((branch.gamma_min, branch.gamma_max)):
        e = np.rad2deg(ext)
        for s, stop in _kind_runs(stable.astype(object)):
            ax.plot(p[s : stop + 1], e[s : stop + 1], color=color, lw=1.6, ls="-" if stable[s] else "--",
                    label=label if (j == 0 and s == 0) else None, zorder=6, **kwargs)
    if predicted:
        hop = branch.hopf
        pp = np.linspace(hop.pitch, branch.pitch[np.argmax(np.abs(branch.pitch - hop.pitch))], 200)
        amp = np.rad2deg(hop.gamma_amplitude(pp))
        g = np.rad2deg(hop.gamma)
        ax.plot(np.rad2deg(pp), g + amp, color="0.45", lw=0.9, ls=":", zorder=5, label="normal form (6.43)")
        ax.plot(np.rad2deg(pp), g - amp, color="0.45", lw=0.9, ls=":", zorder=5)
    return ax


def plot_cycle_orbit(cycle, ax=None, *, coords="cartesian", color="black", **kwargs):
    """One periodic orbit: in (vx, vz) on a velocity polar diagram (figure 7c) or in (gamma, v)."""
    ax = new_axes(ax)
    if coords == "cartesian":
        vx, vz = cycle.cartesian()
        ax.plot(np.append(vx, vx[0]), np.append(vz, vz[0]), color=color, **kwargs)
    elif coords == "polar":
        _, g, v = cycle.state()
        ax.plot(np.rad2deg(np.append(g, g[0])), np.append(v, v[0]), color=color, **kwargs)
    else:
        raise ValueError(f"coords must be 'cartesian' or 'polar', got {coords!r}")
    return ax


def plot_amplitude_scaling(branch, ax=None, *, color="black"):
    """Log-log glide-angle amplitude against abs(theta - theta-bar), with the normal-form line (6.43)."""
    ax = new_axes(ax)
    hop = branch.hopf
    dist = np.abs(branch.pitch - hop.pitch)
    ok = dist > 0
    ax.loglog(np.rad2deg(dist[ok]), np.rad2deg(branch.gamma_amplitude[ok]), "o", ms=3, color=color,
              label="computed cycles")
    dd = np.geomspace(dist[ok].min(), dist[ok].max(), 50)
    ax.loglog(np.rad2deg(dd), np.rad2deg(hop.gamma_amplitude(hop.pitch + hop.cycle_side * dd)), color="0.45",
              lw=1, label=r"(6.43): $\propto\sqrt{|\theta-\bar\theta|}$")
    ax.set_xlabel(r"$|\theta - \bar\theta|$ (deg)")
    ax.set_ylabel("glide-angle amplitude (deg)")
    return ax


def plot_cycle_polar_diagram(curves, pitch, cycle=None, ax=None, *, vx_lim=(0.0, 1.6), vz_lim=(-1.6, 0.0),
                             density=1.1, cycle_color="black"):
    """Velocity polar diagram at one pitch with the flow, its equilibria and a limit cycle (figure 7c).

    The flow (streamlines of the rescaled Cartesian equations) is drawn only
    where the angle of attack lies inside the curves' data; equilibria are
    marked by kind.
    """
    from ..equilibria import equilibria
    from ..model import cartesian_rhs
    from .style import plot_equilibria

    ax = new_axes(ax)
    vx, vz = np.meshgrid(np.linspace(*vx_lim, 160), np.linspace(*vz_lim, 160))
    ax_, az_ = cartesian_rhs(curves, pitch, vx, vz, outside="nan")
    speed = np.hypot(ax_, az_)
    ax.streamplot(vx, vz, ax_, az_, density=density, color="0.65", linewidth=0.6, arrowsize=0.7, zorder=1)
    ax.contour(vx, vz, speed, levels=[0.1], colors="0.35", linewidths=0.6, linestyles=":", zorder=2)
    plot_equilibria(ax, equilibria(curves, pitch))
    if cycle is not None:
        plot_cycle_orbit(cycle, ax, color=cycle_color, lw=1.8, zorder=6,
                         ls="-" if cycle.stable else "--",
                         label=f"{'stable' if cycle.stable else 'unstable'} limit cycle")
    ax.set_xlim(*vx_lim)
    ax.set_ylim(*vz_lim)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$\hat v_x$")
    ax.set_ylabel(r"$\hat v_z$")
    return ax
