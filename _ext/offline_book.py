"""Sphinx extension: keep the HTML book complete offline and its console clean.

Loaded by ``_config.yml`` (``sphinx.local_extensions``). MathJax itself is
served from the build by ``sphinx-mathjax-offline``; this extension handles
the rest of what a reader's browser would otherwise fetch or trip over:

* matplotlib's ``Animation.to_jshtml`` player links FontAwesome 4 from a CDN
  for its button icons. The link is dropped from every HTML output; the
  theme's own bundled FontAwesome (``_static/scripts/fontawesome.js``) draws
  the same ``fa fa-play``... icons, and ``_static/offline-book.css`` (added
  to every page by Jupyter Book, like any CSS file in ``_static/``) gives each
  button a text fallback.
* Any other ``<script src>``, ``<link href>``, ``<img src>`` or
  ``<iframe src>`` to an outside address in a cell output, and any outside
  script or stylesheet registered for a page, is a build warning (an error
  under ``-W``), naming the page.
* A widget output (ipywidgets) needs a running kernel and, in HTML, a widget
  manager from a CDN (``nb_ipywidgets_js: {}`` in ``_config.yml`` loads
  none); left alone it is an empty box. Each is replaced by a short note that
  sends the reader to the notebook download, and the page's stored widget
  state (unused) is dropped.
* sphinx-thebe registers its inline configuration script (``const
  THEBE_JS_URL = ...``) twice, so every page logs "Identifier 'THEBE_JS_URL'
  has already been declared"; duplicate scripts are dropped per page.
* The theme's first visit logs "Got invalid theme mode" unless a default
  mode is set: ``html_context["default_mode"] = "auto"`` (follows the
  reader's system, light or dark) unless the book's config sets one.
"""

from __future__ import annotations

import re

from docutils import nodes
from sphinx.util import logging

logger = logging.getLogger(__name__)

#: the stylesheet link matplotlib's to_jshtml writes (FontAwesome 4 on a CDN)
JSHTML_FONTAWESOME = re.compile(
    r"""<link\s+rel=["']stylesheet["']\s+href=["']https?://[^"']*font-awesome[^"']*["']\s*/?>\s*""",
    re.IGNORECASE,
)
#: a resource the browser would load on opening the page (not a plain link)
OUTSIDE_RESOURCE = re.compile(
    r"""<(script|link|img|iframe|source|video|audio|embed)\b[^>]*?\b(src|href)\s*=\s*["']((?:https?:)?//[^"']+)""",
    re.IGNORECASE,
)


WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
WIDGET_STATE = "application/vnd.jupyter.widget-state+json"
WIDGET_NOTE = (
    '<p class="widget-offline-note">An interactive widget is shown here when the notebook runs '
    "in Jupyter (download it with the button at the top of the page); a static page has no "
    "kernel to drive it.</p>"
)


def _is_outside(url: str | None) -> bool:
    return bool(url) and url.startswith(("http://", "https://", "//"))


def strip_outside_assets(app, doctree, docname):
    """Drop the jshtml player's CDN stylesheet; warn on any other outside resource."""
    for node in doctree.findall(nodes.raw):
        if "html" not in node.get("format", "").split():
            continue
        text = node.astext()
        if WIDGET_VIEW in text:
            text = re.sub(
                r'<script type="%s">.*?</script>' % re.escape(WIDGET_VIEW), WIDGET_NOTE, text, flags=re.S
            )
            node.children = [nodes.Text(text)]
            node.rawsource = text
        fixed = JSHTML_FONTAWESOME.sub("", text)
        for match in OUTSIDE_RESOURCE.finditer(fixed):
            logger.warning(
                "[offline_book] %s: a cell output loads an outside address, %s, which a reader "
                "offline cannot reach; ship it in _static/ instead",
                docname,
                match.group(3),
                location=node,
            )
        if fixed != text:
            node.children = [nodes.Text(fixed)]
            node.rawsource = fixed


def dedupe_and_check_assets(app, pagename, templatename, context, doctree):
    """Drop duplicate scripts; warn on outside scripts and stylesheets."""
    for key in ("script_files", "css_files"):
        files = context.get(key)
        if not files:
            continue
        seen, kept = set(), []
        for asset in files:
            name = str(getattr(asset, "filename", asset) or "")
            attributes = getattr(asset, "attributes", {})
            key_ = (name, tuple(sorted(attributes.items())))
            if key_ in seen:  # the same script or stylesheet, whatever its priority
                continue
            if attributes.get("type") == WIDGET_STATE:  # no widget manager reads it offline
                continue
            seen.add(key_)
            kept.append(asset)
            if _is_outside(name):
                logger.warning(
                    "[offline_book] %s: the page loads an outside %s, %s, which a reader offline "
                    "cannot reach",
                    pagename,
                    "script" if key == "script_files" else "stylesheet",
                    name,
                )
        files[:] = kept


def set_default_mode(app, config):
    """pydata-sphinx-theme reads ``default_mode`` from ``html_context``."""
    if config.html_context is None:
        config.html_context = {}
    config.html_context.setdefault("default_mode", "auto")


def setup(app):
    app.connect("config-inited", set_default_mode)
    app.connect("doctree-resolved", strip_outside_assets)
    app.connect("html-page-context", dedupe_and_check_assets, priority=900)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
