#!/usr/bin/python3
"""Fails when a document references a figure that the pipeline did not make.

Usage: check_report_figures.py FIGURES_DIR DOCUMENT...

FIGURES_DIR is a folder freshly filled by scripts/run-studies; every `figures/NAME.png`
referenced by a DOCUMENT (Markdown) must be there, non-empty and a PNG. Exit status 1 names
each missing figure.
"""
import pathlib
import re
import sys

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def main():
    if len(sys.argv) < 3:
        raise SystemExit("usage: check_report_figures.py FIGURES_DIR DOCUMENT...")
    figures = pathlib.Path(sys.argv[1])
    problems = []
    referenced = 0
    for document in map(pathlib.Path, sys.argv[2:]):
        for name in sorted(set(re.findall(r"figures/([\w.-]+\.png)", document.read_text()))):
            referenced += 1
            path = figures / name
            if not path.is_file() or path.stat().st_size == 0:
                problems.append(f"{document.name}: figures/{name} is not made by the pipeline")
            elif path.read_bytes()[:8] != PNG_SIGNATURE:
                problems.append(f"{document.name}: figures/{name} is not a PNG file")
    if referenced == 0:
        problems.append("no figure references found: wrong documents?")
    for problem in problems:
        print(problem, file=sys.stderr)
    print(f"{referenced - len(problems)} passed, {len(problems)} failed")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
