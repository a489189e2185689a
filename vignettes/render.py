"""Execute every vignette in a fresh kernel and write it as HTML for reading.

python -m vignettes.render --out build/vignettes [--only robot_arm.py ...]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from vignettes._run import execute, vignette_paths


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m vignettes.render", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, required=True, help="directory for the HTML files")
    parser.add_argument("--only", nargs="*", default=None, help="vignette file names to render (default: all)")
    args = parser.parse_args(argv)

    try:
        from nbconvert import HTMLExporter
    except ImportError:
        print(
            'python -m vignettes.render: error: nbconvert is missing; install the docs extra: pip install ".[docs]"',
            file=sys.stderr,
        )
        return 2

    args.out.mkdir(parents=True, exist_ok=True)
    exporter = HTMLExporter()
    for path in vignette_paths():
        if args.only and path.name not in args.only:
            continue
        notebook, seconds = execute(path)
        html, _ = exporter.from_notebook_node(notebook)
        target = args.out / (path.stem + ".html")
        target.write_text(html, encoding="utf-8")
        print(f"{path.name}: executed in {seconds:.1f} s -> {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
