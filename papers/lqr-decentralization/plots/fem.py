#!/usr/bin/python3
"""Figures of the `beamlqr fem` study (seed paper Sections 3.1-3.2).

Usage: /usr/bin/python3 fem.py DATA_DIR FIGURES_DIR

Reads DATA_DIR/summary.json, DATA_DIR/convergence.csv, DATA_DIR/convergence_order.csv and
DATA_DIR/mode_shapes.csv written
by `beamlqr fem --out DATA_DIR`, and writes PNG + SVG:
  fem_convergence   relative frequency error |omega_fem / omega - 1| against the element
                    length, log-log, one curve per mode, with an h^4 reference slope; open
                    markers are meshes left out of the fit (pre-asymptotic or at rounding);
  fem_mode_shapes   top: the Hermite-interpolated FEM modes over the analytic ones
                    (mass-normalised); bottom: their difference (clamped-clamped only).
"""
import csv
import json
import pathlib
import sys

import matplotlib.pyplot as plt

from plot_common import read_columns, save


def plot_convergence(data, summary, figures):
    table = read_columns(data / "convergence.csv")
    with open(data / "convergence_order.csv", newline="") as handle:
        orders = {int(row["mode"]): float(row["convergence_order"])
                  for row in csv.DictReader(handle) if row["convergence_order"] != "nan"}
    modes = sorted(set(int(m) for m in table["mode"]))
    cmap = plt.get_cmap("viridis")
    fig, ax = plt.subplots(figsize=(6.4, 4.8), constrained_layout=True)
    for index, mode in enumerate(modes):
        rows = [i for i, m in enumerate(table["mode"]) if int(m) == mode]
        h = [table["element_length_m"][i] for i in rows]
        error = [table["relative_error"][i] for i in rows]
        used = [table["in_fit"][i] == 1.0 for i in rows]
        colour = cmap(0.85 * index / max(len(modes) - 1, 1))
        order = orders.get(mode)
        label = f"mode {mode}" + (f" (order {order:.3f})" if order is not None else "")
        ax.loglog(h, error, "-", color=colour, label=label)
        ax.loglog([x for x, u in zip(h, used) if u], [e for e, u in zip(error, used) if u], "o",
                  color=colour)
        ax.loglog([x for x, u in zip(h, used) if not u],
                  [e for e, u in zip(error, used) if not u], "o", color=colour,
                  markerfacecolor="white")
    # h^4 reference through the first fitted point of mode 1.
    first = [i for i, m in enumerate(table["mode"]) if int(m) == modes[0]
             and table["in_fit"][i] == 1.0]
    if first:
        h0, e0 = table["element_length_m"][first[0]], table["relative_error"][first[0]]
        hs = sorted(set(table["element_length_m"]))
        ax.loglog(hs, [e0 * (x / h0) ** 4 for x in hs], "k--", linewidth=1, label=r"$\propto h^4$")
    ax.loglog([], [], "o", color="grey", label="in the order fit")
    ax.loglog([], [], "o", color="grey", markerfacecolor="white",
              label="left out (k h > 1 or near rounding)")
    ax.set_xlabel("element length h (m)")
    ax.set_ylabel(r"relative frequency error $|\omega_{FEM}/\omega - 1|$")
    ax.set_title(f"FEM frequency convergence, {summary['boundary_condition']} beam")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left")
    save(fig, figures, "fem_convergence")


def plot_mode_shapes(data, summary, figures):
    table = read_columns(data / "mode_shapes.csv")
    x = table["x_m"]
    modes = [name.split("_")[1] for name in table if name.startswith("fem_")]
    has_analytic = all(f"analytic_{m}" in table for m in modes)
    rows = 2 if has_analytic else 1
    fig, axes = plt.subplots(rows, 1, figsize=(6.4, 6.4 if has_analytic else 4.0),
                             sharex=True, constrained_layout=True, squeeze=False)
    top = axes[0][0]
    cmap = plt.get_cmap("tab10")
    for index, mode in enumerate(modes):
        colour = cmap(index)
        if has_analytic:
            top.plot(x, table[f"analytic_{mode}"], "-", color=colour, linewidth=3, alpha=0.35,
                     label=f"analytic mode {mode}")
        top.plot(x, table[f"fem_{mode}"], "--", color=colour, linewidth=1.2,
                 label=f"FEM mode {mode} ({summary['elements']} elements)")
    top.set_ylabel(r"mass-normalised deflection $\phi(x)$ (kg$^{-1/2}$)")
    top.set_title(f"Mode shapes, {summary['boundary_condition']} beam")
    top.grid(True, alpha=0.3)
    low, high = top.get_ylim()
    top.set_ylim(low, high + 0.75 * (high - low))  # room for the legend above the curves
    top.legend(ncol=2, fontsize=8, loc="upper center")
    if has_analytic:
        bottom = axes[1][0]
        for index, mode in enumerate(modes):
            difference = [f - a for f, a in zip(table[f"fem_{mode}"], table[f"analytic_{mode}"])]
            bottom.plot(x, difference, color=cmap(index), linewidth=1, label=f"mode {mode}")
        bottom.set_ylabel(r"$\phi_{FEM} - \phi$ (kg$^{-1/2}$)")
        bottom.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
        bottom.grid(True, alpha=0.3)
        bottom.legend(ncol=4, fontsize=8)
    axes[-1][0].set_xlabel("position x (m)")
    save(fig, figures, "fem_mode_shapes")


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: fem.py DATA_DIR FIGURES_DIR")
    data, figures = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    figures.mkdir(parents=True, exist_ok=True)
    summary = json.loads((data / "summary.json").read_text())
    plot_convergence(data, summary, figures)
    plot_mode_shapes(data, summary, figures)


if __name__ == "__main__":
    main()
