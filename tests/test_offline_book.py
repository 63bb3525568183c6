"""The book's Sphinx extension _ext/offline_book.py on small doctrees and pages."""

from __future__ import annotations

import logging
import sys
from pathlib import Path

from docutils import nodes
from docutils.frontend import get_default_settings
from docutils.parsers.rst import Parser
from docutils.utils import new_document
from sphinx.builders.html._assets import _JavaScript

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "_ext"))
import offline_book  # noqa: E402

JSHTML_HEAD = (
    '\n<link rel="stylesheet"\nhref="https://maxcdn.bootstrapcdn.com/font-awesome/4.4.0/css/font-awesome.min.css">\n'
    '<script language="javascript">function Animation(){}</script>\n<div class="animation"><img id="a"></div>'
)
WIDGET = '<script type="application/vnd.jupyter.widget-view+json">{"model_id": "x"}</script>'


def _doctree(*raw_html: str):
    doc = new_document("test", get_default_settings(Parser))
    for text in raw_html:
        doc += nodes.raw(text, text, format="html")
    return doc


def _html(doc) -> list[str]:
    return [n.astext() for n in doc.findall(nodes.raw)]


def _real_jshtml() -> str:
    """matplotlib's own player, as a chapter's cell output holds it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.animation as animation
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(1, 1))
    (line,) = ax.plot([0, 1], [0, 0])
    html = animation.FuncAnimation(fig, lambda i: line.set_ydata([0, i]) or (line,), frames=2).to_jshtml()
    plt.close(fig)
    return html


def test_jshtml_player_loses_its_cdn_stylesheet_and_keeps_the_rest(caplog):
    real = _real_jshtml()
    assert "font-awesome" in real  # what matplotlib writes
    doc = _doctree(JSHTML_HEAD, real)
    with caplog.at_level(logging.WARNING):
        offline_book.strip_outside_assets(None, doc, "book/polar")
    html, fixed_real = _html(doc)
    assert "font-awesome" not in html and "https://" not in html
    assert html.lstrip().startswith('<script language="javascript">') and '<div class="animation">' in html
    assert "font-awesome" not in fixed_real and "https://" not in fixed_real
    assert fixed_real == real.replace(real[real.index("<link"):real.index("<script")], "")
    assert not [r for r in caplog.records if "offline_book" in r.getMessage()]


def test_widget_view_becomes_a_note():
    doc = _doctree(WIDGET)
    offline_book.strip_outside_assets(None, doc, "book/polar")
    (html,) = _html(doc)
    assert "widget-view" not in html and 'class="widget-offline-note"' in html


def test_outside_resources_in_outputs_are_warnings_plain_links_are_not(caplog):
    doc = _doctree(
        '<script src="https://cdn.example.invalid/plotly.js"></script>',
        '<img src="//images.example.invalid/x.png">',
        '<a href="https://doi.org/10.1088/1748-3190/aa5ea8">the paper</a>',
    )
    with caplog.at_level(logging.WARNING):
        offline_book.strip_outside_assets(None, doc, "book/x")
    warned = " ".join(r.getMessage() for r in caplog.records)
    assert "cdn.example.invalid/plotly.js" in warned and "images.example.invalid/x.png" in warned
    assert "doi.org" not in warned


def test_duplicate_scripts_and_widget_state_are_dropped_outside_scripts_warned(caplog):
    thebe = dict(body='const THEBE_JS_URL = "x"')
    context = {
        "script_files": [
            _JavaScript("_static/a.js"),
            _JavaScript(None, priority=500, **thebe),
            _JavaScript(None, priority=501, **thebe),
            _JavaScript(None, type=offline_book.WIDGET_STATE, body="{}"),
            _JavaScript("https://cdn.example.invalid/require.js"),
        ],
        "css_files": [],
    }
    with caplog.at_level(logging.WARNING):
        offline_book.dedupe_and_check_assets(None, "book/x", "page.html", context, None)
    kept = [(js.filename, js.attributes.get("body")) for js in context["script_files"]]
    assert kept == [("_static/a.js", None), (None, thebe["body"]), ("https://cdn.example.invalid/require.js", None)]
    assert "require.js" in " ".join(r.getMessage() for r in caplog.records)


def test_default_theme_mode_is_auto_unless_set():
    class Config:
        html_context = {}

    offline_book.set_default_mode(None, Config)
    assert Config.html_context == {"default_mode": "auto"}
    Config.html_context = {"default_mode": "light"}
    offline_book.set_default_mode(None, Config)
    assert Config.html_context == {"default_mode": "light"}
