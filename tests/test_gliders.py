"""The glider catalogue."""

from pathlib import Path

import numpy as np
import pytest

import glidelib as gl
from glidelib import data

SHARED = Path(__file__).resolve().parents[2] / "shared" / "data"


@pytest.mark.parametrize("name", ["airfoil squirrel", "airfoil snake", "chukar", "sugar glider", "dragonfly", "flying fish"])
def test_every_paper_glider_loads_with_its_pitches(name):
    g = gl.load_glider(name)
    assert g.name == name
    assert len(g.pitches) == 2
    lo, hi = g.curves.alpha_range
    assert lo >= min(g.alpha_cl.min(), g.alpha_cd.min()) - 1e-12
    assert hi <= max(g.alpha_cl.max(), g.alpha_cd.max()) + 1e-12
    # the curves follow the data they were fitted to
    inside = g.curves.in_range(g.alpha_cl)
    assert np.sqrt(np.mean((g.curves.cl(g.alpha_cl[inside]) - g.cl[inside]) ** 2)) < 0.05


def test_names_are_listed_and_case_insensitive():
    assert {"airfoil snake", "sugar glider (fur plate)"} <= set(gl.gliders())
    assert gl.load_glider("Airfoil Snake") is gl.load_glider("airfoil snake")


def test_unknown_glider():
    with pytest.raises(gl.UnknownGliderError, match="the catalogue has: airfoil squirrel"):
        gl.load_glider("pterodactyl")
    with pytest.raises(KeyError):
        gl.load_glider("pterodactyl")


@pytest.mark.skipif(not SHARED.is_dir(), reason="../shared/data is not beside the repository")
def test_airfoil_snake_reproduces_the_2017_tabulated_curves():
    table = np.genfromtxt(data.fetch("airfoil snake manifold/airfoil_snake_manifold_saddle_data.csv"), delimiter=",", skip_header=1)
    aoa = table[:, 4]
    c = gl.load_glider("airfoil snake").curves
    for n in range(4):
        np.testing.assert_allclose(c.cl(aoa, n), table[:, 5 + n], atol=1e-9)
        np.testing.assert_allclose(c.cd(aoa, n), table[:, 9 + n], atol=1e-9)
    # and its equilibria are the tabulated saddles (same pitch, same glide angle)
    for row in table[::200]:
        eqs = gl.equilibria(c, row[2])
        saddle = [e for e in eqs if e.kind == "saddle"]
        assert saddle and min(abs(e.gamma - row[3]) for e in saddle) < 5e-5


def test_snake_at_five_degrees_has_a_saddle_and_a_stable_node():
    g = gl.load_glider("airfoil snake")
    kinds = [e.kind for e in gl.equilibria(g.curves, np.deg2rad(5))]
    assert kinds == ["stable node", "saddle"]
