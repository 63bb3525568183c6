"""Figures of the kinematic-coefficient chapter (supplement §4, figure 2; paper figure 7a).

Every function takes an ``ax`` (a new one is made when it is None) and
returns it.  Angles are shown in degrees.
"""

from __future__ import annotations

import numpy as np

from .style import new_axes

__all__ = [
    "COEFFICIENT_COLORS",
    "plot_trials",
    "plot_velocities",
    "plot_accelerations",
    "plot_coefficient_scatter",
    "plot_kinematic_curves",
    "plot_recovery",
    "plot_recovery_study",
    "plot_bootstrap_band",
    "plot_bootstrap_equilibria",
    "plot_measured_velocity",
]

#: colours of C_L, C_D and C_L/C_D (Okabe-Ito)
COEFFICIENT_COLORS = {"cl": "#0072B2", "cd": "#D55E00", "ratio": "#009E73"}
_LABELS = {"cl": "$C_L$", "cd": "$C_D$", "ratio": "$C_L/C_D$"}


def _deg(a):
    return np.rad2deg(np.asarray(a, dtype=float))


def plot_trials(trials, ax=None, label=True, color=None, lw=1.0, **kwargs):
    """Paths (x, z) of trials in metres, each labelled with its number at its end."""
    ax = new_axes(ax, figsize=(7, 3.2))
    for tr in trials:
        (ln,) = ax.plot(tr.x, tr.z, lw=lw, color=color, **kwargs)
        if label:
            ax.annotate(str(tr.trial), (tr.x[-1], tr.z[-1]), color=ln.get_color(), fontsize=7,
                        xytext=(2, 0), textcoords="offset points", va="center")
    ax.set_xlabel("horizontal distance $x$ (m)")
    ax.set_ylabel("height $z$ (m)")
    ax.set_aspect("equal", adjustable="datalim")
    return ax


def plot_velocities(smoothed, ax=None, alpha=0.7):
    """Moving-window velocities v_x (blue) and v_z (vermillion) against time."""
    ax = new_axes(ax)
    for s in smoothed:
        ax.plot(s.t, s.vx, color=COEFFICIENT_COLORS["cl"], lw=0.8, alpha=alpha)
        ax.plot(s.t, s.vz, color=COEFFICIENT_COLORS["cd"], lw=0.8, alpha=alpha)
    ax.axhline(0, color="0.6", lw=0.6)
    ax.text(0.98, 0.95, "$v_x$", color=COEFFICIENT_COLORS["cl"], transform=ax.transAxes, ha="right", va="top")
    ax.text(0.98, 0.05, "$v_z$", color=COEFFICIENT_COLORS["cd"], transform=ax.transAxes, ha="right", va="bottom")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("velocity (m/s)")
    return ax


def plot_accelerations(smoothed, ax=None, g=9.81, alpha=0.7):
    """Moving-window accelerations a_x/g and a_z/g against time."""
    ax = new_axes(ax)
    for s in smoothed:
        ax.plot(s.t, s.ax / g, color=COEFFICIENT_COLORS["cl"], lw=0.8, alpha=alpha)
        ax.plot(s.t, s.az / g, color=COEFFICIENT_COLORS["cd"], lw=0.8, alpha=alpha)
    ax.axhline(0, color="0.6", lw=0.6)
    ax.text(0.98, 0.95, "$a_z/g$", color=COEFFICIENT_COLORS["cd"], transform=ax.transAxes, ha="right", va="top")
    ax.text(0.98, 0.05, "$a_x/g$", color=COEFFICIENT_COLORS["cl"], transform=ax.transAxes, ha="right", va="bottom")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("acceleration / $g$")
    return ax


def _binned_values(binned, which):
    if which == "cl":
        return binned.cl_mean, binned.cl_std
    if which == "cd":
        return binned.cd_mean, binned.cd_std
    if which == "ratio":
        return binned.ratio_mean, binned.ratio_std
    raise ValueError(f"which must be 'cl', 'cd' or 'ratio', got {which!r}")


def plot_coefficient_scatter(samples, binned, which="cl", ax=None, xlim_deg=(-10, 50), ylim=None, cot=True):
    """Per-sample coefficient against glide angle, bin edges and bin means +- std (supplement figure 2).

    For ``which='ratio'`` the curve cot(gamma) (the equilibrium condition
    C_L/C_D = cot gamma) is drawn too when ``cot`` is True.
    """
    ax = new_axes(ax)
    y = {"cl": samples.cl, "cd": samples.cd, "ratio": samples.cl / samples.cd}[which]
    col = COEFFICIENT_COLORS[which]
    ax.plot(_deg(samples.gamma), y, ".", ms=1.5, color="0.55", alpha=0.5, label="samples", rasterized=True)
    for e in _deg(binned.edges):
        ax.axvline(e, color="0.85", lw=0.5, zorder=0)
    m, s = _binned_values(binned, which)
    ok = binned.count > 1
    ax.errorbar(_deg(binned.gamma_mean[ok]), m[ok], yerr=s[ok], color=col, lw=1.4, capsize=2,
                label="bin mean $\\pm$ std" + (" (delta method)" if which == "ratio" else ""))
    if which == "ratio" and cot:
        g = np.linspace(np.deg2rad(5), np.deg2rad(xlim_deg[1]), 200)
        ax.plot(_deg(g), 1 / np.tan(g), color="black", lw=1, ls="--", label="$\\cot\\gamma$")
    ax.set_xlim(*xlim_deg)
    if ylim is not None:
        ax.set_ylim(*ylim)
    ax.set_xlabel("glide angle $\\gamma$ (deg)")
    ax.set_ylabel(_LABELS[which])
    ax.legend(loc="best", fontsize=8)
    return ax


def plot_kinematic_curves(kc, ax=None, which=("cl", "cd"), n=300):
    """Spline curves with the bin means and their standard deviations (paper figure 7a)."""
    ax = new_axes(ax)
    b = kc.binned
    a = np.linspace(*kc.curves.alpha_range, n)
    for w in which:
        col = COEFFICIENT_COLORS[w]
        m, s = _binned_values(b, w)
        ok = b.count > 1
        ax.errorbar(_deg(b.gamma_mean[ok]), m[ok], yerr=s[ok], fmt="o", ms=3, color=col, capsize=2, lw=0.8)
        curve = {"cl": kc.curves.cl(a), "cd": kc.curves.cd(a), "ratio": kc.curves.lift_to_drag(a)}[w]
        ax.plot(_deg(a), curve, color=col, lw=1.6, label=_LABELS[w])
    ax.set_xlabel("angle of attack $\\alpha = \\gamma$ (deg)")
    ax.set_ylabel("force coefficient")
    ax.legend(loc="best")
    return ax


def plot_recovery(table, which="cl", ax=None):
    """Recovered bin means (dots) against the true curve (line) for synthetic glides."""
    ax = new_axes(ax)
    b = table.binned
    col = COEFFICIENT_COLORS[which]
    true = {"cl": table.cl_true, "cd": table.cd_true, "ratio": table.ratio_true}[which]
    m, s = _binned_values(b, which)
    ok = b.count > 1
    ax.plot(_deg(b.gamma_mean[ok]), true[ok], color=col, lw=1.4, label=f"true {_LABELS[which]}")
    ax.errorbar(_deg(b.gamma_mean[ok]), m[ok], yerr=s[ok], fmt="o", ms=3, color="black", lw=0.7, capsize=2,
                label="recovered")
    ax.set_xlabel("glide angle $\\gamma$ (deg)")
    ax.set_ylabel(_LABELS[which])
    ax.set_title(f"window {table.window}, noise {100 * table.noise:.0f} cm", fontsize=9)
    ax.legend(loc="best", fontsize=8)
    return ax


def plot_recovery_study(study, which="ratio", ax=None):
    """RMS relative error of the recovered bins against position noise, one line per window."""
    ax = new_axes(ax)
    err = getattr(study, which)
    for i, w in enumerate(study.windows):
        ax.plot(100 * study.noises, 100 * err[i], "o-", ms=3, label=f"window {w}")
    ax.set_xlabel("position noise $\\sigma$ (cm)")
    ax.set_ylabel(f"rms relative error of {_LABELS[which]} (%)")
    ax.legend(loc="best", fontsize=8)
    return ax


def plot_bootstrap_band(result, which="cl", curves=None, ax=None):
    """Pointwise bootstrap band of a curve, with the full-data curve if given."""
    ax = new_axes(ax)
    col = COEFFICIENT_COLORS[which]
    lo, hi = result.band(which)
    ok = np.isfinite(lo) & np.isfinite(hi)
    a = _deg(result.alpha)
    ax.fill_between(a[ok], lo[ok], hi[ok], color=col, alpha=0.25, lw=0,
                    label=f"{100 * result.level:.0f}% bootstrap band")
    if curves is not None:
        inside = curves.in_range(result.alpha)
        y = {"cl": curves.cl, "cd": curves.cd, "ratio": curves.lift_to_drag}[which](result.alpha[inside])
        ax.plot(a[inside], y, color=col, lw=1.5, label=f"{_LABELS[which]}, all trials")
    ax.set_xlabel("angle of attack $\\alpha$ (deg)")
    ax.set_ylabel(_LABELS[which])
    ax.legend(loc="best", fontsize=8)
    return ax


def plot_bootstrap_equilibria(result, equilibrium=None, ax=None):
    """Pitch-0 equilibria (gamma*, v*) of the bootstrap resamples, and the full-data one."""
    ax = new_axes(ax)
    ax.plot(_deg(result.gamma_star), result.v_star, ".", color="0.4", ms=3, alpha=0.6, label="resamples")
    if equilibrium is not None:
        ax.plot(equilibrium.gamma_deg, equilibrium.v, "o", color=COEFFICIENT_COLORS["cl"], mec="black",
                ms=8, label="all trials")
    ax.set_xlabel("glide angle $\\gamma^*$ (deg)")
    ax.set_ylabel("rescaled speed $\\hat v^*$")
    ax.legend(loc="best", fontsize=8)
    return ax


def plot_measured_velocity(vx_hat, vz_hat, ax=None, color="black", **kwargs):
    """A trial's measured velocity path in rescaled units, start marked, for a velocity polar diagram."""
    ax = new_axes(ax)
    ax.plot(vx_hat, vz_hat, color=color, lw=kwargs.pop("lw", 2.0), **kwargs)
    ax.plot(vx_hat[0], vz_hat[0], "o", color=color, ms=4)
    return ax
