"""Fixtures of the browser test: the built book, a local server, headless Chromium.

This folder is not in pytest's ``testpaths``: the default ``pytest --nbval``
run comes before the book is built. ``.ci/run`` runs ``pytest tests_browser``
after ``jupyter-book build``.

Without Chromium (a laptop without root) the tests are skipped with a message
saying how to install it; under CI (``CI=true``) a missing browser or a
missing book is a failure, never a skip.
"""

from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import bookcheck  # noqa: E402

ROOT = HERE.parent
BOOK_HTML = Path(os.environ.get("BOOK_HTML", ROOT / "_build" / "html"))
SCREENSHOTS = Path(os.environ.get("BOOK_SCREENSHOTS", ROOT / "_build" / "browser-failures"))
IN_CI = os.environ.get("CI", "").lower() == "true"


def _cannot(message: str):
    if IN_CI:
        pytest.fail(message + " (CI=true: the browser test must run)", pytrace=False)
    pytest.skip(message)


def pytest_sessionstart(session):
    shutil.rmtree(SCREENSHOTS, ignore_errors=True)


@pytest.fixture(scope="session")
def driver():
    problem = bookcheck.browser_problem()
    if problem:
        _cannot(problem)
    with bookcheck.chromium() as drv:
        yield drv


@pytest.fixture(scope="session")
def book_html():
    if not (BOOK_HTML / "index.html").is_file():
        _cannot(f"no built book at {BOOK_HTML}; run `jupyter-book build .` first")
    return BOOK_HTML


@pytest.fixture(scope="session")
def book_url(book_html):
    with bookcheck.serve(book_html) as url:
        yield url


@pytest.fixture(scope="session")
def screenshots():
    return SCREENSHOTS
