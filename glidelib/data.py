"""Reference data: the registry, fetching with pooch, and loaders returning tidy arrays.

The data files are never part of this repository.  The registry
(``data/registry.txt``; the package reads the same file as
``glidelib/registry.txt``) lists each file's path below ``Data/`` of the
2017 authors' public repository and its SHA-256.  :func:`fetch` returns a
local path to a verified file:

* if the environment variable ``GLIDELIB_DATA`` names a folder, the file is
  read from there (same relative path) and nothing is downloaded;
* otherwise pooch downloads it on first use, at the pinned upstream commit,
  into the user cache (``pooch.os_cache("glidelib")``), and checks its hash.

All loaders return angles in radians.
"""

from __future__ import annotations

import csv
import hashlib
import os
import urllib.parse
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import DataFileError

__all__ = [
    "UPSTREAM_REPOSITORY",
    "UPSTREAM_COMMIT",
    "BASE_URL",
    "ENV_VAR",
    "registry",
    "url_of",
    "fetch",
    "data_folder",
    "CoefficientTable",
    "load_coefficient_table",
    "load_polar_table",
    "load_holden_snake",
    "load_epsilon_table",
    "load_csv_columns",
]

UPSTREAM_REPOSITORY = "TheSochaLab/Global-dynamics-of-non-equilibrium-gliding-in-animals"
UPSTREAM_COMMIT = "e1a4b8ea2c6f3cb75b38ec475ad1876d4a1957f8"
BASE_URL = (
    f"https://raw.githubusercontent.com/{UPSTREAM_REPOSITORY}/{UPSTREAM_COMMIT}/Data/"
)
ENV_VAR = "GLIDELIB_DATA"

_REGISTRY_FILE = Path(__file__).with_name("registry.txt")


def _read_registry(path: Path = _REGISTRY_FILE) -> dict[str, str]:
    entries: dict[str, str] = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        digest, name = line.split("  ", 1)
        entries[name] = digest.strip().lower()
    return entries


_REGISTRY = _read_registry()


def registry() -> dict[str, str]:
    """Return a copy of the registry: relative file name -> SHA-256 (hex)."""
    return dict(_REGISTRY)


def url_of(name: str) -> str:
    """Download address of a registered file at the pinned upstream commit."""
    _check_registered(name)
    return BASE_URL + urllib.parse.quote(name)


def data_folder() -> Path | None:
    """The folder named by ``GLIDELIB_DATA`` (made absolute), or None."""
    folder = os.environ.get(ENV_VAR)
    if not folder:
        return None
    return Path(folder).expanduser().resolve()


def _check_registered(name: str) -> None:
    if name not in _REGISTRY:
        known = ", ".join(sorted(_REGISTRY))
        raise DataFileError(
            f"{name!r} is not a registered glidelib data file. Registered files: {known}."
        )


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _verify(path: Path, name: str, where: str) -> Path:
    expected = _REGISTRY[name]
    actual = _sha256(path)
    if actual != expected:
        raise DataFileError(
            f"The data file {name!r} in {where} is corrupted or is not the "
            f"published version: its SHA-256 is {actual}, the registry expects "
            f"{expected}. Remedy: replace it with a fresh copy (delete it and, "
            f"without {ENV_VAR} set, glidelib downloads it again from "
            f"{url_of(name)})."
        )
    return path


def fetch(name: str) -> Path:
    """Return the local path of a verified reference data file.

    Parameters
    ----------
    name : str
        Path relative to ``Data/`` of the upstream repository, for example
        ``"Holden2014/aero_data_mod360.mat"``.

    Raises
    ------
    DataFileError
        If the name is not registered, the file is missing (in the
        ``GLIDELIB_DATA`` folder, or cannot be downloaded), or its SHA-256
        does not match the registry.  The message names the file, the folder
        searched and the remedy.
    """
    _check_registered(name)
    folder = data_folder()
    if folder is not None:
        path = folder / name
        if not path.is_file():
            raise DataFileError(
                f"The data file {name!r} was not found in {folder} (the folder "
                f"named by the environment variable {ENV_VAR}). Remedy: copy the "
                f"file there from {url_of(name)}, point {ENV_VAR} at the folder "
                f"that holds it, or unset {ENV_VAR} to let glidelib download it."
            )
        return _verify(path, name, str(folder))

    import pooch  # imported here: only needed when downloading

    cache = Path(pooch.os_cache("glidelib"))
    try:
        local = pooch.retrieve(
            url=url_of(name),
            known_hash=f"sha256:{_REGISTRY[name]}",
            fname=name.replace("/", "__"),
            path=cache,
            progressbar=False,
        )
    except ValueError as exc:  # pooch raises ValueError on a hash mismatch
        raise DataFileError(
            f"The download of {name!r} into {cache} does not match the registry "
            f"hash ({exc}). Remedy: delete {cache} and try again, or set "
            f"{ENV_VAR} to a folder holding verified copies."
        ) from None
    except Exception as exc:  # network errors come in many types
        raise DataFileError(
            f"The data file {name!r} is not in the cache {cache} and could not be "
            f"downloaded from {url_of(name)} ({type(exc).__name__}: {exc}). "
            f"Remedy: connect to the internet, or set {ENV_VAR} to a folder "
            f"holding the published data files under the same relative paths."
        ) from None
    return Path(local)


# ---------------------------------------------------------------------------
# loaders
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class CoefficientTable:
    """Measured points of one coefficient curve (angles in radians)."""

    alpha: np.ndarray
    value: np.ndarray
    source: str

    def __repr__(self) -> str:
        return (
            f"CoefficientTable({self.source!r}, {self.alpha.size} points, "
            f"alpha {np.rad2deg(self.alpha.min()):.1f} to "
            f"{np.rad2deg(self.alpha.max()):.1f} deg)"
        )


def _wrap_parse(name: str, func):
    try:
        return func()
    except DataFileError:
        raise
    except Exception as exc:
        raise DataFileError(
            f"The data file {name!r} could not be read ({type(exc).__name__}: "
            f"{exc}). Remedy: check that it is the published file (see "
            f"data/README.md)."
        ) from None


def load_csv_columns(name: str) -> dict[str, np.ndarray]:
    """Read a CSV with a header row into a dict of float arrays (empty cells -> NaN)."""

    def parse():
        with open(fetch(name), newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
        header = [h.strip() for h in rows[0]]
        cols = {h: [] for h in header}
        for row in rows[1:]:
            for h, cell in zip(header, row):
                cols[h].append(cell.strip())
        out = {}
        for h, cells in cols.items():
            try:
                out[h] = np.array([float(c) if c else np.nan for c in cells])
            except ValueError:
                out[h] = np.array(cells, dtype=object)
        return out

    return _wrap_parse(name, parse)


def load_coefficient_table(name: str) -> CoefficientTable:
    """Load a two-column digitised curve (angle of attack in degrees, coefficient).

    The rows are returned sorted by angle.
    """

    def parse():
        arr = np.loadtxt(fetch(name), delimiter=",", ndmin=2)
        if arr.shape[1] != 2:
            raise ValueError(f"expected 2 columns, found {arr.shape[1]}")
        order = np.argsort(arr[:, 0], kind="stable")
        return CoefficientTable(np.deg2rad(arr[order, 0]), arr[order, 1], name)

    return _wrap_parse(name, parse)


def load_polar_table(name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Load a Nachtigall polar (columns aoa [deg], cw = C_D, ca = C_L).

    Returns ``(alpha [rad], cl, cd)`` sorted by angle.
    """

    def parse():
        cols = load_csv_columns(name)
        keys = list(cols)
        aoa = cols[keys[0]]
        cw = next(cols[k] for k in keys if k.startswith("cw"))
        ca = next(cols[k] for k in keys if k.startswith("ca"))
        ok = np.isfinite(aoa) & np.isfinite(cw) & np.isfinite(ca)
        order = np.argsort(aoa[ok], kind="stable")
        return np.deg2rad(aoa[ok][order]), ca[ok][order], cw[ok][order]

    return _wrap_parse(name, parse)


def load_holden_snake(measured_only: bool = True):
    """Load the flying-snake airfoil data of Holden et al. (2014).

    Parameters
    ----------
    measured_only : bool
        If True (default), keep only the measured angles, -10 to 60 degrees;
        the file pads the rest of the circle for periodicity.

    Returns
    -------
    alpha, cl, cd : ndarray
        Angle of attack (rad), lift and drag coefficients.
    """
    name = "Holden2014/aero_data_mod360.mat"

    def parse():
        from scipy.io import loadmat

        mat = loadmat(fetch(name))
        alpha = np.asarray(mat["alpha"], float).ravel()
        cl = np.asarray(mat["C_lift"], float).ravel()
        cd = np.asarray(mat["C_drag"], float).ravel()
        if measured_only:
            keep = (alpha >= np.deg2rad(-10) - 1e-9) & (alpha <= np.deg2rad(60) + 1e-9)
            alpha, cl, cd = alpha[keep], cl[keep], cd[keep]
        return alpha, cl, cd

    return _wrap_parse(name, parse)


def load_epsilon_table() -> dict[str, np.ndarray]:
    """Load ``epsilon.csv``: body size and the glide parameter of gliding animals.

    Returns a dict of columns (numbers as float arrays with NaN for empty
    cells, text as object arrays) keyed by the file's header.
    """
    return load_csv_columns("epsilon.csv")
