"""Shared helpers of the plot scripts: reading the studies' CSV/JSON, saving figures.

Figures are written to a temporary name and renamed into place, so an interrupted run never
leaves a half-written file.
"""
import csv
import json
import os
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams.update({"font.size": 11, "axes.titlesize": 11, "legend.fontsize": 9})


def read_columns(path):
    """A numeric CSV as {column name: [float, ...]}."""
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    header, body = rows[0], rows[1:]
    return {name: [float(row[i]) for row in body] for i, name in enumerate(header)}


def read_rows(path):
    """A CSV as a list of {column name: text} rows."""
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def read_summary(data):
    with open(pathlib.Path(data) / "summary.json") as handle:
        return json.load(handle)


def save(fig, figures, name, **savefig_options):
    """Writes figures/name.png and figures/name.svg atomically and closes the figure."""
    figures = pathlib.Path(figures)
    figures.mkdir(parents=True, exist_ok=True)
    options = {"dpi": 150}
    options.update(savefig_options)
    for suffix in ("png", "svg"):
        final = figures / f"{name}.{suffix}"
        temporary = figures / f".{name}.{os.getpid()}.tmp.{suffix}"
        fig.savefig(temporary, format=suffix, **options)
        os.replace(temporary, final)
    plt.close(fig)
