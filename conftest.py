"""pytest set-up shared by the unit tests and the notebook checks (pytest --nbval).

* Points ``GLIDELIB_DATA`` at ``../shared/data`` (made absolute) when that
  folder exists and the variable is not set, so tests and notebooks read the
  local reference data instead of downloading.
* Tells nbval which outputs are not claims of the book: images, HTML and
  JavaScript (figures and the pitch player), widget views.
"""

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

_HERE = Path(__file__).resolve().parent
_SHARED = _HERE.parent / "shared" / "data"
if not os.environ.get("GLIDELIB_DATA") and _SHARED.is_dir():
    os.environ["GLIDELIB_DATA"] = str(_SHARED)

# notebooks draw with a non-interactive backend whatever the user's settings
os.environ.setdefault("MPLBACKEND", "Agg")

collect_ignore_glob = ["_build/*", "book/_build/*"]


def pytest_collectstart(collector):
    if getattr(collector, "fspath", None) and collector.fspath.ext == ".ipynb":
        collector.skip_compare += (
            "image/png",
            "image/svg+xml",
            "text/html",
            "text/latex",
            "application/javascript",
            "application/vnd.jupyter.widget-view+json",
            "application/vnd.jupyter.widget-state+json",
            "stderr",
        )
