"""Tests of glidelib.constant: constant-coefficient gliding (supplement §3) and the trajectory helper."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import glidelib as gl
from glidelib import constant

SOCHA = gl.AeroCurves.constant(0.54, 0.29)


def test_node_focus_boundary_is_one_over_two_root_two_with_focus_above():
    b = constant.node_focus_boundary()
    assert b.value == pytest.approx(1 / (2 * np.sqrt(2)), rel=1e-15)
    assert b.focus_above
    # independent numerics: eigenvalues of the analytic Jacobian on both sides
    for ratio, kind in ((0.99 * b.value, "stable node"), (1.01 * b.value, "stable focus"), (1.88, "stable focus"),
                        (0.1, "stable node")):
        (eq,) = gl.equilibria(gl.AeroCurves.constant(ratio * 0.4, 0.4), 0.0)
        assert eq.kind == kind
        complex_pair = np.iscomplexobj(eq.eigenvalues) and abs(eq.eigenvalues[0].imag) > 0
        assert complex_pair == (kind.endswith("focus"))


@settings(max_examples=100, deadline=None)
@given(st.floats(0.05, 3.0), st.floats(0.05, 3.0), st.floats(-1.0, 1.0))
def test_constant_coefficients_have_one_stable_equilibrium(cl, cd, pitch):
    eqs = gl.equilibria(gl.AeroCurves.constant(cl, cd), pitch)
    assert len(eqs) == 1
    assert eqs[0].is_stable


def test_simulate_glide_satisfies_the_equations_and_converges():
    (eq,) = gl.equilibria(SOCHA, 0.0)
    tr = constant.simulate_glide(SOCHA, 0.0, 0.3, -0.1, t_max=40, num=8001)
    # derivative of the dense output against the right-hand side
    dvx = np.gradient(tr.vx, tr.t)
    ax, az = gl.cartesian_rhs(SOCHA, 0.0, tr.vx, tr.vz)
    assert np.max(np.abs(dvx[2:-2] - ax[2:-2])) < 1e-3
    # positions integrate the velocity
    x_trapz = np.concatenate([[0], np.cumsum(0.5 * (tr.vx[1:] + tr.vx[:-1]) * np.diff(tr.t))])
    np.testing.assert_allclose(tr.x, x_trapz, atol=1e-4)
    assert abs(tr.vx[-1] - eq.vx) < 1e-8 and abs(tr.vz[-1] - eq.vz) < 1e-8
    assert tr.status == "time"


def test_simulate_glide_stops_at_box_and_alpha_range():
    tr = constant.simulate_glide(SOCHA, 0.0, 1.25, -1.2, box=constant.DEFAULT_BOX)
    assert tr.status == "left box"
    # the right edge flows outwards where C_L |vz| > C_D vx: it leaves through vx = 1.25
    assert tr.vx[-1] == pytest.approx(1.25, abs=1e-6)
    assert np.all(tr.vx <= 1.25 + 1e-6)
    curves = gl.AeroCurves.from_polynomials([0.5], [0.3], alpha_range=(np.deg2rad(10), np.deg2rad(60)))
    # fast and shallow: lift turns the path up, alpha falls from 10.2 deg below 10 deg
    tr = constant.simulate_glide(curves, 0.0, 2.0, -0.36)
    assert tr.status == "left alpha range"
    assert np.rad2deg(tr.gamma[-1]) == pytest.approx(10.0, abs=1e-6)


def test_border_seeds_lie_on_the_border_once():
    vx, vz = constant.border_seeds(10)
    assert vx.size == 40
    on = np.isclose(vx, 0) | np.isclose(vx, 1.25) | np.isclose(vz, 0) | np.isclose(vz, -1.25)
    assert on.all()
    assert len({(round(a, 9), round(b, 9)) for a, b in zip(vx, vz)}) == 40


@settings(max_examples=200, deadline=None)
@given(st.floats(0.05, 1.4), st.floats(0.01, 0.3), st.floats(0.1, 2.0))
def test_band_is_five_percent_of_the_glide_angle(gamma_star, fraction, speed):
    def velocity(g):
        return speed * np.cos(g), -speed * np.sin(g)

    assert constant.in_equilibrium_band(*velocity(gamma_star * (1 + 0.9 * fraction)), gamma_star, fraction)
    assert constant.in_equilibrium_band(*velocity(gamma_star * (1 - 0.9 * fraction)), gamma_star, fraction)
    assert not constant.in_equilibrium_band(*velocity(gamma_star * (1 + 1.1 * fraction)), gamma_star, fraction)
    assert not constant.in_equilibrium_band(*velocity(gamma_star * (1 - 1.1 * fraction)), gamma_star, fraction)


def test_band_rejects_bad_fraction():
    with pytest.raises(ValueError, match="fraction"):
        constant.equilibrium_band(0.5, 1.5)


def test_settling_from_equilibrium_is_immediate_and_from_rest_takes_time():
    (eq,) = gl.equilibria(SOCHA, 0.0)
    s0 = constant.settling(constant.simulate_glide(SOCHA, 0.0, eq.vx, eq.vz, t_max=5), eq)
    assert s0.time == 0.0 and s0.distance == 0.0 and s0.band_entry == 0.0
    tr = constant.simulate_glide(SOCHA, 0.0, 0.0, 0.0, t_max=30, num=30001)
    s = constant.settling(tr, eq)
    assert 1.0 < s.time < 30.0
    # after the settling time the speed error stays below 5 %, just before it does not
    k = np.searchsorted(tr.t, s.time)
    err = np.hypot(tr.vx - eq.vx, tr.vz - eq.vz) / eq.v
    assert np.all(err[k:] <= 0.05) and err[k - 1] > 0.05
    assert s.band_entry <= s.band_stay


def test_acceleration_grid_vanishes_only_near_the_equilibrium():
    (eq,) = gl.equilibria(SOCHA, 0.0)
    grid = constant.acceleration_grid(SOCHA, 0.0, n=201)
    i = np.unravel_index(np.nanargmin(grid.accel), grid.accel.shape)
    assert abs(grid.vx[i] - eq.vx) < 0.02 and abs(grid.vz[i] - eq.vz) < 0.02
    low = grid.accel < 0.1
    assert np.all(np.hypot(grid.vx[low] - eq.vx, grid.vz[low] - eq.vz) < 0.2)
    assert 0 < grid.area_below(0.1) < 0.1


@settings(max_examples=10, deadline=None)
@given(st.floats(0.005, 2.0), st.floats(0.02, 0.3), st.floats(0.001, 0.5), st.floats(0.0, 1.2), st.floats(-1.2, 0.0))
def test_dimensional_glide_is_the_rescaled_glide_in_si_units(mass, chord, area, vx0, vz0):
    # the rescaling of supplement (2.1) turns the SI equations into the rescaled ones
    sc = gl.GlideScales.from_animal(mass, chord, area)
    hat = constant.simulate_glide(SOCHA, 0.1, vx0, vz0, t_max=10, num=501)
    si = constant.simulate_dimensional_glide(SOCHA, 0.1, mass, area, *sc.to_dimensional([vx0, vz0], "velocity"),
                                             t_max=float(sc.to_dimensional(10, "time")), num=501)
    np.testing.assert_allclose(si.vx / sc.velocity, hat.vx, atol=1e-7)
    np.testing.assert_allclose(si.vz / sc.velocity, hat.vz, atol=1e-7)
    np.testing.assert_allclose(si.x / sc.length, hat.x, atol=1e-7)
    np.testing.assert_allclose(si.z / sc.length, hat.z, atol=1e-7)
