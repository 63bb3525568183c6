"""Execute chapter notebooks in place and keep only their light outputs.

    python tools/run_notebooks.py                # every notebook in book/
    python tools/run_notebooks.py book/intro.ipynb

Each notebook runs top to bottom in its own folder (as the book build and
nbval run it), with GLIDELIB_DATA pointing at ../shared/data if that exists.
Images and HTML (figures, the pitch player) are dropped from the stored
outputs; their text/plain stand-ins stay, so nbval still sees one output per
display and the notebooks stay small in git. The book build executes the
chapters again and draws the figures.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parent.parent
HEAVY = ("image/png", "image/svg+xml", "image/jpeg", "text/html", "application/javascript",
         "application/vnd.jupyter.widget-view+json")


def lighten(nb) -> None:
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        for out in cell.get("outputs", []):
            data = out.get("data")
            if data:
                for key in HEAVY:
                    if key in data and "text/plain" in data:
                        del data[key]
                    elif key in data:
                        data["text/plain"] = "<output not stored: " + key + ">"
                        del data[key]
        cell.metadata.pop("execution", None)
    nb.metadata.pop("widgets", None)


def run(path: Path, timeout: int = 1200) -> float:
    nb = nbformat.read(path, as_version=4)
    start = time.perf_counter()
    NotebookClient(nb, timeout=timeout, kernel_name="python3",
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    lighten(nb)
    nbformat.write(nb, path)
    return time.perf_counter() - start


def main(argv: list[str]) -> int:
    shared = ROOT.parent / "shared" / "data"
    if not os.environ.get("GLIDELIB_DATA") and shared.is_dir():
        os.environ["GLIDELIB_DATA"] = str(shared)
    os.environ.setdefault("MPLBACKEND", "Agg")
    paths = [Path(a).resolve() for a in argv] or sorted((ROOT / "book").glob("*.ipynb"))
    for p in paths:
        print(f"{p.relative_to(ROOT)}: {run(p):.1f} s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
