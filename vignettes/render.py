"""Execute every vignette in a fresh kernel and write the site: one HTML page each and an index.

python -m vignettes.render --out build/vignettes [--only robot_arm.py ...]

The pages are nbconvert's HTML export (figures inline as PNG, code highlighted); the index lists
the vignettes in reading order with each one's first paragraph and figure count.
"""

from __future__ import annotations

import argparse
import html
import sys
from collections.abc import Mapping
from pathlib import Path

from vignettes._run import execute, figure_count, vignette_paths

INDEX = "index.html"


def _title_and_summary(notebook) -> tuple[str, str]:
    """The first markdown cell's heading and its first paragraph (the page's one idea)."""
    for cell in notebook.cells:
        if cell.cell_type != "markdown":
            continue
        lines = cell.source.strip().splitlines()
        title = lines[0].lstrip("# ").strip() if lines and lines[0].startswith("#") else "untitled"
        paragraph: list[str] = []
        for line in lines[1:]:
            if line.strip():
                paragraph.append(line.strip())
            elif paragraph:
                break
        return title, " ".join(paragraph)
    return "untitled", ""


def write_site(notebooks: Mapping[str, object], out: Path) -> list[Path]:
    """Write one HTML page per executed notebook (keyed by vignette file name) and ``index.html``.

    Parameters
    ----------
    notebooks : mapping of str to nbformat.NotebookNode
        Executed notebooks, in reading order, e.g. ``{"robot_arm.py": execute(path)[0]}``.
    out : pathlib.Path
        The site's folder (created if missing).

    Returns
    -------
    list of pathlib.Path
        The pages written, the index last.
    """
    try:
        from nbconvert import HTMLExporter
    except ImportError as err:
        raise ImportError('the site needs nbconvert: pip install ".[test]" (or ".[docs]")') from err
    if not notebooks:
        raise ValueError("write_site() got no notebooks; execute at least one vignette first")
    out.mkdir(parents=True, exist_ok=True)
    exporter = HTMLExporter()
    pages, rows = [], []
    for name, notebook in notebooks.items():
        title, summary = _title_and_summary(notebook)
        page, _ = exporter.from_notebook_node(notebook, resources={"metadata": {"name": title}})
        target = out / (Path(name).stem + ".html")
        target.write_text(page, encoding="utf-8")
        pages.append(target)
        rows.append(
            f'<li><a href="{html.escape(target.name)}">{html.escape(title)}</a> '
            f"<small>({figure_count(notebook)} figures)</small><p>{html.escape(summary)}</p></li>"
        )
    index = out / INDEX
    index.write_text(
        "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>mocapfda vignettes</title>"
        "<style>body{font-family:sans-serif;max-width:52em;margin:2em auto;line-height:1.4}"
        "li{margin-bottom:1em}p{margin:0.2em 0}</style></head><body>"
        "<h1>mocapfda vignettes</h1><p>Executable tutorials, in reading order; each page was run top to "
        "bottom to make it.</p><ol>" + "".join(rows) + "</ol></body></html>\n",
        encoding="utf-8",
    )
    return [*pages, index]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m vignettes.render", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, help="directory for the HTML files")
    parser.add_argument("--only", nargs="*", default=None, help="vignette file names to render (default: all)")
    args = parser.parse_args(argv)
    try:
        import nbconvert  # noqa: F401
    except ImportError:
        print(
            'python -m vignettes.render: error: nbconvert is missing; install the test extra: pip install ".[test]"',
            file=sys.stderr,
        )
        return 2
    paths = [p for p in vignette_paths() if not args.only or p.name in args.only]
    if not paths:
        print(f"python -m vignettes.render: error: no vignette called {args.only}", file=sys.stderr)
        return 2
    notebooks = {}
    for path in paths:
        notebooks[path.name], seconds = execute(path)
        print(f"{path.name}: executed in {seconds:.1f} s, {figure_count(notebooks[path.name])} figures")
    for page in write_site(notebooks, args.out):
        print("wrote", page)
    return 0


if __name__ == "__main__":
    sys.exit(main())
