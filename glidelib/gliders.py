"""The catalogue of gliders analysed in the 2017 study.

Each :class:`Glider` bundles the fitted :class:`~glidelib.AeroCurves`, the
measured points they were fitted to, and the pitch angles the paper's
figures use.  The fit settings (spline degree ``k``, FITPACK smoothing ``s``,
valid range) are listed in :data:`FIT_SETTINGS` and explained in the book's
introduction; for the airfoil snake they reproduce the 2017 authors' own
tabulated curve values to 1e-10 (see ``tests/test_gliders.py``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from . import data
from .curves import AeroCurves
from .errors import UnknownGliderError

__all__ = ["Glider", "FitSetting", "FIT_SETTINGS", "gliders", "load_glider", "register_glider"]


@dataclass(frozen=True)
class FitSetting:
    """How one glider's curves are made from its data files."""

    source: str
    files: tuple[str, ...]
    k: int
    s: tuple[float, float]
    pitches_deg: tuple[float, ...]
    note: str
    alpha_range_deg: tuple[float, float] | None = None


@dataclass(frozen=True, eq=False)
class Glider:
    """A glider: its name, coefficient curves, raw data and the paper's pitches.

    Attributes
    ----------
    name : str
    curves : AeroCurves
    alpha_cl, cl : ndarray
        Measured lift points (angles in rad).
    alpha_cd, cd : ndarray
        Measured drag points (angles in rad).
    pitches : tuple of float
        Pitch angles (rad) of the paper's figures for this glider.
    source : str
        Where the data come from.
    note : str
        The fit choices, in words.
    """

    name: str
    curves: AeroCurves
    alpha_cl: np.ndarray = field(repr=False)
    cl: np.ndarray = field(repr=False)
    alpha_cd: np.ndarray = field(repr=False)
    cd: np.ndarray = field(repr=False)
    pitches: tuple[float, ...]
    source: str
    note: str = ""

    @property
    def pitches_deg(self) -> tuple[float, ...]:
        return tuple(float(np.round(np.rad2deg(p), 10)) for p in self.pitches)

    def __repr__(self) -> str:
        lo, hi = self.curves.alpha_range_deg
        pit = ", ".join(f"{p:g}" for p in self.pitches_deg)
        return (
            f"Glider({self.name!r}: {self.source}; alpha {lo:.1f} to {hi:.1f} deg; "
            f"pitches [{pit}] deg)"
        )


FIT_SETTINGS: dict[str, FitSetting] = {
    "airfoil squirrel": FitSetting(
        source="Song et al. (2008), 0.25 mm compliant membrane wing",
        files=("Song2008/cl_025mm.csv", "Song2008/cd_025mm.csv"),
        k=3,
        s=(0.005, 0.005),
        pitches_deg=(0.0, 2.0),
        note="cubic smoothing spline; the digitised points are dense and smooth",
    ),
    "airfoil snake": FitSetting(
        source="Holden et al. (2014), flying-snake cross-section airfoil",
        files=("Holden2014/aero_data_mod360.mat",),
        k=2,
        s=(1e-4, 1e-4),
        pitches_deg=(0.0, 5.0),
        note=(
            "quadratic spline with s = 1e-4 on the measured -10 to 60 deg only; "
            "reproduces the 2017 authors' tabulated C_L, C_D and slopes to 1e-10"
        ),
    ),
    "chukar": FitSetting(
        source="Heers et al. (2011), chukar wing at 20 days post hatch",
        files=("Heers2011/cl_alpha_20.csv", "Heers2011/cd_alpha_20.csv"),
        k=3,
        s=(0.01, 0.01),
        pitches_deg=(0.0, 13.0),
        note="cubic smoothing spline through the densely digitised curves",
    ),
    "sugar glider": FitSetting(
        source="Nachtigall (1979), whole-animal model F1 at 10.1 m/s",
        files=("Nachtigall1974/F1_polar_10.1ms.csv",),
        k=3,
        s=(0.003, 0.003),
        pitches_deg=(0.0, 10.0),
        note="cubic smoothing spline through ten measured points",
    ),
    "dragonfly": FitSetting(
        source="Wakeling & Ellington (1997), Sympetrum sanguineum body and wings",
        files=("Wakeling1997/wakeling1997_cl.csv", "Wakeling1997/wakeling1997_cd.csv"),
        k=3,
        s=(0.0, 0.0),
        pitches_deg=(-10.0, -25.0),
        note="interpolating cubic spline through eight measured points",
    ),
    "flying fish": FitSetting(
        source="Park & Choi (2010), Cypselurus hiraii model L2",
        files=("Park2010/park2010_cl_L2.csv", "Park2010/park2010_cd_L2.csv"),
        k=3,
        s=(0.001, 0.001),
        pitches_deg=(-10.0, -25.0),
        note="cubic smoothing spline through thirteen measured points",
    ),
    "sugar glider (fur plate)": FitSetting(
        source="Nachtigall (1974), fur-covered flat plate",
        files=("Nachtigall1974/polar_plate_with_fur.csv",),
        k=3,
        s=(0.05, 0.05),
        pitches_deg=(0.0, 10.0),
        note="variant of the sugar glider: a fur-covered plate instead of the whole-animal model",
    ),
}

# gliders that other modules add (the kinematic squirrel comes from glidelib.kinematics)
_EXTRA: dict[str, callable] = {}


def register_glider(name: str, factory) -> None:
    """Add a glider to the catalogue: ``factory()`` must return a :class:`Glider`."""
    _EXTRA[name] = factory
    _load.cache_clear()


def gliders() -> list[str]:
    """Names accepted by :func:`load_glider`, in the order of the paper's figures."""
    return list(FIT_SETTINGS) + list(_EXTRA)


def _raw_points(setting: FitSetting):
    files = setting.files
    if files[0].startswith("Holden2014"):
        alpha, cl, cd = data.load_holden_snake(measured_only=True)
        return alpha, cl, alpha, cd
    if files[0].startswith("Nachtigall1974"):
        alpha, cl, cd = data.load_polar_table(files[0])
        return alpha, cl, alpha, cd
    lift = data.load_coefficient_table(files[0])
    drag = data.load_coefficient_table(files[1])
    return lift.alpha, lift.value, drag.alpha, drag.value


def load_glider(name: str) -> Glider:
    """Load a glider of the catalogue by name (see :func:`gliders`).

    Raises
    ------
    UnknownGliderError
        If the name is not in the catalogue (the message lists the names).
    """
    key = str(name).strip().lower()
    if key not in FIT_SETTINGS and key not in _EXTRA:
        raise UnknownGliderError(
            f"unknown glider {name!r}; the catalogue has: {', '.join(gliders())}"
        )
    return _load(key)


@lru_cache(maxsize=None)
def _load(key: str) -> Glider:
    """Build (once) the glider of a normalised catalogue name."""
    if key in _EXTRA:
        return _EXTRA[key]()
    st = FIT_SETTINGS[key]
    a_cl, cl, a_cd, cd = _raw_points(st)
    rng = None if st.alpha_range_deg is None else tuple(np.deg2rad(st.alpha_range_deg))
    curves = AeroCurves.fit(a_cl, cl, cd, k=st.k, s=st.s, alpha_range=rng, alpha_cd=a_cd, label=key)
    return Glider(
        name=key,
        curves=curves,
        alpha_cl=a_cl,
        cl=cl,
        alpha_cd=a_cd,
        cd=cd,
        pitches=tuple(np.deg2rad(st.pitches_deg)),
        source=st.source,
        note=st.note,
    )
