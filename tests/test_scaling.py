"""Scaling (supplement §2): epsilon and the round trips between unit systems."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from glidelib import scaling
from glidelib.scaling import GlideScales

pos = st.floats(1e-3, 1e3)


def test_average_squirrel_epsilon():
    eps = scaling.epsilon(0.0927, 0.169, 0.0154)
    assert eps == pytest.approx(1.204 * 0.169 * 0.0154 / (2 * 0.0927))
    assert eps == pytest.approx(0.0169, abs=5e-5)


@given(pos, pos, pos)
@settings(max_examples=50, deadline=None)
def test_epsilon_from_wing_loading_is_the_same(m, c, s):
    ws = scaling.wing_loading(m, s)
    assert scaling.epsilon_from_wing_loading(ws, c) == pytest.approx(scaling.epsilon(m, c, s), rel=1e-12)


@given(pos, st.floats(1e-3, 0.5), st.floats(-1e3, 1e3), st.sampled_from(scaling.QUANTITIES), st.sampled_from(["hat", "bar"]))
@settings(max_examples=100, deadline=None)
def test_round_trips(chord, eps, value, quantity, system):
    s = GlideScales(chord, eps)
    back = s.from_dimensional(s.to_dimensional(value, quantity, system), quantity, system)
    assert back == pytest.approx(value, rel=1e-12, abs=1e-12)
    assert s.bar_to_hat(s.hat_to_bar(value, quantity), quantity) == pytest.approx(value, rel=1e-12, abs=1e-12)


@given(pos, st.floats(1e-3, 0.5))
@settings(max_examples=50, deadline=None)
def test_hat_to_bar_is_eq_2_3(chord, eps):
    s = GlideScales(chord, eps)
    assert s.hat_to_bar(1.0, "time") == pytest.approx(1 / np.sqrt(eps))
    assert s.hat_to_bar(1.0, "length") == pytest.approx(1 / eps)
    assert s.hat_to_bar(1.0, "velocity") == pytest.approx(1 / np.sqrt(eps))
    assert s.hat_to_bar(1.0, "acceleration") == pytest.approx(1.0)


@given(pos, pos, pos)
@settings(max_examples=50, deadline=None)
def test_rescaled_units_depend_on_wing_loading_only_eq_2_6(m, c, area):
    s = GlideScales.from_animal(m, c, area)
    ws = scaling.wing_loading(m, area)
    rho, g = scaling.RHO_AIR, scaling.G
    assert s.time == pytest.approx(np.sqrt(2 * ws / (rho * g**2)), rel=1e-12)
    assert s.length == pytest.approx(2 * ws / (rho * g), rel=1e-12)
    assert s.velocity == pytest.approx(np.sqrt(2 * ws / rho), rel=1e-12)
    assert s.length / s.time**2 == pytest.approx(g, rel=1e-12)


def test_bad_input():
    with pytest.raises(ValueError, match="positive"):
        scaling.epsilon(-1, 0.1, 0.1)
    with pytest.raises(ValueError, match="quantity"):
        GlideScales(0.1, 0.02).to_dimensional(1.0, "mass")
    with pytest.raises(ValueError, match="system"):
        GlideScales(0.1, 0.02).to_dimensional(1.0, "time", "metric")
