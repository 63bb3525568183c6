"""Round-trip chapter notebooks to a plain 'percent' text form for editing.

    python tools/nbtext.py to-text book/intro.ipynb > /tmp/intro.py
    python tools/nbtext.py to-notebook /tmp/intro.py book/intro.ipynb

Cells start with ``# %%`` (code) or ``# %% [markdown]``; markdown lines are
written with a leading ``# ``.  Tags go on the marker line as
``# %% tags=["remove-input", "nbval-ignore-output"]``. Outputs are not kept:
run ``python tools/run_notebooks.py NOTEBOOK`` afterwards.
"""

from __future__ import annotations

import json
import re
import sys

import nbformat

MARK = re.compile(r"^# %%(?P<md> \[markdown\])?(?: tags=(?P<tags>\[.*\]))?\s*$")


def to_text(path: str) -> str:
    nb = nbformat.read(path, as_version=4)
    chunks = []
    for cell in nb.cells:
        tags = cell.metadata.get("tags", [])
        t = f" tags={json.dumps(tags)}" if tags else ""
        if cell.cell_type == "markdown":
            body = "\n".join(("# " + ln) if ln else "#" for ln in cell.source.splitlines())
            chunks.append(f"# %% [markdown]{t}\n{body}")
        else:
            chunks.append(f"# %%{t}\n{cell.source}")
    return "\n\n".join(chunks) + "\n"


def to_notebook(text: str):
    nb = nbformat.v4.new_notebook()
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    nb.metadata["language_info"] = {"name": "python"}
    cells, cur = [], None
    for line in text.splitlines():
        m = MARK.match(line)
        if m:
            if cur:
                cells.append(cur)
            cur = {"md": bool(m.group("md")), "tags": json.loads(m.group("tags") or "[]"), "lines": []}
            continue
        if cur is None:
            continue
        cur["lines"].append(line)
    if cur:
        cells.append(cur)
    for c in cells:
        lines = c["lines"]
        while lines and not lines[-1].strip():
            lines.pop()
        if c["md"]:
            src = "\n".join(ln[2:] if ln.startswith("# ") else ln.lstrip("#") for ln in lines)
            cell = nbformat.v4.new_markdown_cell(src)
        else:
            cell = nbformat.v4.new_code_cell("\n".join(lines))
        if c["tags"]:
            cell.metadata["tags"] = c["tags"]
        nb.cells.append(cell)
    return nb


def main(argv):
    if len(argv) == 2 and argv[0] == "to-text":
        sys.stdout.write(to_text(argv[1]))
        return 0
    if len(argv) == 3 and argv[0] == "to-notebook":
        with open(argv[1], encoding="utf-8") as fh:
            nb = to_notebook(fh.read())
        for i, cell in enumerate(nb.cells):
            cell["id"] = f"cell-{i:03d}"
        nbformat.write(nb, argv[2])
        return 0
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
