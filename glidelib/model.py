r"""The rescaled equations of motion of a rigid glider in the vertical plane.

With :math:`\epsilon = \rho c S / 2m` (supplement eq. 2.4) and the rescaled
variables of (2.1), a glider of fixed pitch :math:`\theta` obeys (main text
eqs. 2.5-2.8; derived in the book's *Linear stability* chapter)

.. math::

    \hat v_x' &= \hat v\,(-C_L \hat v_z - C_D \hat v_x), \qquad
    \hat v_z'  = \hat v\,(C_L \hat v_x - C_D \hat v_z) - 1, \\
    \gamma' &= -\hat v\, C_L + \cos\gamma / \hat v, \qquad
    \hat v'  = -\hat v^2 C_D + \sin\gamma,

where :math:`\hat v = |\hat{\mathbf v}|`, the glide angle is
:math:`\gamma = -\operatorname{atan2}(\hat v_z, \hat v_x)` (positive when
descending) and the coefficients are evaluated at the angle of attack
:math:`\alpha = \gamma + \theta`.  Every function here is vectorised over
arrays of any (broadcastable) shape.
"""

from __future__ import annotations

import numpy as np

from .curves import AeroCurves, Outside

__all__ = [
    "glide_angle",
    "angle_of_attack",
    "cartesian_rhs",
    "dimensional_cartesian_rhs",
    "polar_rhs",
    "acceleration_magnitude",
    "cartesian_jacobian",
    "polar_jacobian",
    "polar_to_cartesian",
    "cartesian_to_polar",
]


def glide_angle(vx, vz):
    """Glide angle gamma = -atan2(vz, vx) in radians (positive when descending)."""
    return -np.arctan2(vz, vx)


def angle_of_attack(vx, vz, pitch):
    """Angle of attack alpha = gamma + pitch (radians)."""
    return glide_angle(vx, vz) + pitch


def polar_to_cartesian(gamma, v):
    """(gamma, v) -> (vx, vz) = (v cos gamma, -v sin gamma)."""
    return v * np.cos(gamma), -v * np.sin(gamma)


def cartesian_to_polar(vx, vz):
    """(vx, vz) -> (gamma, v)."""
    return glide_angle(vx, vz), np.hypot(vx, vz)


def cartesian_rhs(curves: AeroCurves, pitch, vx, vz, outside: Outside = "raise"):
    """Right-hand side (vx', vz') of the rescaled Cartesian equations (main text 2.5-2.6).

    Parameters
    ----------
    curves : AeroCurves
    pitch : float or array_like
        Pitch angle theta in radians.
    vx, vz : array_like
        Rescaled velocity components.
    outside : {'raise', 'nan', 'extrapolate'}
        What to do where alpha leaves the valid range (see :class:`AeroCurves`).

    Returns
    -------
    (ndarray, ndarray)
        The accelerations (vx', vz').
    """
    vx = np.asarray(vx, dtype=float)
    vz = np.asarray(vz, dtype=float)
    v = np.hypot(vx, vz)
    alpha = glide_angle(vx, vz) + pitch
    cl = curves.cl(alpha, outside=outside)
    cd = curves.cd(alpha, outside=outside)
    return v * (-cl * vz - cd * vx), v * (cl * vx - cd * vz) - 1.0


def dimensional_cartesian_rhs(curves: AeroCurves, pitch, vx, vz, mass, area, rho, g,
                              outside: Outside = "raise"):
    r"""Accelerations (m/s^2) of the dimensional equations, velocities in m/s.

    .. math::

        a_x = \frac{\rho S v}{2m}(-C_L v_z - C_D v_x), \qquad
        a_z = \frac{\rho S v}{2m}(C_L v_x - C_D v_z) - g,

    lift normal to the velocity, drag against it. With the units (2.1) this
    is :func:`cartesian_rhs`; the chord does not appear.
    """
    vx = np.asarray(vx, dtype=float)
    vz = np.asarray(vz, dtype=float)
    alpha = glide_angle(vx, vz) + pitch
    cl = curves.cl(alpha, outside=outside)
    cd = curves.cd(alpha, outside=outside)
    k = 0.5 * rho * area * np.hypot(vx, vz) / mass
    return k * (-cl * vz - cd * vx), k * (cl * vx - cd * vz) - g


def polar_rhs(curves: AeroCurves, pitch, gamma, v, outside: Outside = "raise"):
    """Right-hand side (gamma', v') of the rescaled polar equations (main text 2.7-2.8)."""
    gamma = np.asarray(gamma, dtype=float)
    v = np.asarray(v, dtype=float)
    alpha = gamma + pitch
    cl = curves.cl(alpha, outside=outside)
    cd = curves.cd(alpha, outside=outside)
    return -v * cl + np.cos(gamma) / v, -(v**2) * cd + np.sin(gamma)


def acceleration_magnitude(curves: AeroCurves, pitch, vx, vz, outside: Outside = "raise"):
    """Acceleration magnitude sqrt(vx'^2 + vz'^2), in units of g (supplement eq. 2.1)."""
    ax, az = cartesian_rhs(curves, pitch, vx, vz, outside=outside)
    return np.hypot(ax, az)


def polar_jacobian(curves: AeroCurves, pitch, gamma, v, outside: Outside = "raise"):
    """Jacobian of (gamma', v') with respect to (gamma, v) at any state.

    At an equilibrium it reduces to the supplement's (1.1)/(6.22).

    Returns
    -------
    ndarray, shape (..., 2, 2)
        ``J[..., 0, :]`` is the gradient of gamma', ``J[..., 1, :]`` that of v'.
    """
    gamma = np.asarray(gamma, dtype=float)
    v = np.asarray(v, dtype=float)
    alpha = gamma + pitch
    cl = curves.cl(alpha, outside=outside)
    dcl = curves.cl(alpha, 1, outside=outside)
    cd = curves.cd(alpha, outside=outside)
    dcd = curves.cd(alpha, 1, outside=outside)
    j = np.empty(np.broadcast(gamma, v, cl).shape + (2, 2))
    j[..., 0, 0] = -v * dcl - np.sin(gamma) / v
    j[..., 0, 1] = -cl - np.cos(gamma) / v**2
    j[..., 1, 0] = -(v**2) * dcd + np.cos(gamma)
    j[..., 1, 1] = -2.0 * v * cd
    return j


def cartesian_jacobian(curves: AeroCurves, pitch, vx, vz, outside: Outside = "raise"):
    """Jacobian of (vx', vz') with respect to (vx, vz) at any state.

    Uses d(alpha)/d(vx) = vz / v^2 and d(alpha)/d(vz) = -vx / v^2.

    Returns
    -------
    ndarray, shape (..., 2, 2)
    """
    vx = np.asarray(vx, dtype=float)
    vz = np.asarray(vz, dtype=float)
    v = np.hypot(vx, vz)
    alpha = glide_angle(vx, vz) + pitch
    cl = curves.cl(alpha, outside=outside)
    dcl = curves.cl(alpha, 1, outside=outside)
    cd = curves.cd(alpha, outside=outside)
    dcd = curves.cd(alpha, 1, outside=outside)
    p = cl * vz + cd * vx  # vx' = -v p
    q = cl * vx - cd * vz  # vz' = v q - 1
    dp = dcl * vz + dcd * vx  # d p / d alpha
    dq = dcl * vx - dcd * vz
    a_x, a_z = vz / v**2, -vx / v**2
    j = np.empty(np.broadcast(vx, vz, cl).shape + (2, 2))
    j[..., 0, 0] = -(vx / v) * p - v * (dp * a_x + cd)
    j[..., 0, 1] = -(vz / v) * p - v * (dp * a_z + cl)
    j[..., 1, 0] = (vx / v) * q + v * (dq * a_x + cl)
    j[..., 1, 1] = (vz / v) * q + v * (dq * a_z - cd)
    return j
