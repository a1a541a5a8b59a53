#!/usr/bin/python3
"""Figure of the `beamlqr locality` study: is the optimal feedback local, for every cost?

Usage: /usr/bin/python3 locality.py DATA_DIR FIGURES_DIR

DATA_DIR is the folder of `beamlqr locality --out DATA_DIR` (locality_bands.csv). Writes
locality_costs.png/.svg to FIGURES_DIR, one column per cost (paper's, L2, energy) on the
same axes: the excess cost J(k)/J_LQR - 1 of the LQR with both nodal gain blocks truncated
to half-width k (top, log scale; unstable bands have no cost and break the line) and the
rightmost closed-loop pole (bottom, symmetric log scale; > 0 is unstable), one colour per
actuator layout, one line style per mesh.
"""
import math
import pathlib
import sys

import matplotlib.pyplot as plt
from matplotlib.ticker import NullLocator

from plot_common import read_rows, save

STYLES = ["-", "--", ":", "-."]
FLOOR_MARKER = "v"  # J(k) / J_LQR - 1 <= 0, which a log axis cannot show
LABELS = {"paper": "paper's modal weights", "l2": "consistent L2 cost",
          "energy": "consistent energy cost"}
LAYOUTS = {"nodal": "nodal forces + torques", "point": "3 point forces",
           "field": "control field"}


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: locality.py DATA_DIR FIGURES_DIR")
    data, figures = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    rows = read_rows(data / "locality_bands.csv")
    cases = list(dict.fromkeys(r["case"] for r in rows))
    costs = list(dict.fromkeys(case.split("/")[0] for case in cases))
    meshes = sorted({int(float(r["elements"])) for r in rows})
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    layout_color = {layout: colors[i % len(colors)] for i, layout in
                    enumerate(dict.fromkeys(case.split("/")[1] for case in cases))}
    # One column per cost, the same axes in every column: excess cost (top), pole (bottom).
    fig, axes = plt.subplots(2, len(costs), figsize=(4.6 * len(costs) + 1.2, 7.6),
                             sharex=True, sharey="row", squeeze=False,
                             constrained_layout=True)
    widths = set()
    positive = []  # every plottable excess cost, for the common floor of the top row
    at_floor = [[] for _ in costs]  # per column: ([k + 1, ...], colour) with J(k) <= J_LQR
    for column, cost in enumerate(costs):
        top, bottom = axes[0][column], axes[1][column]
        for case in (c for c in cases if c.split("/")[0] == cost):
            layout = case.split("/")[1]
            for m, elements in enumerate(meshes):
                mine = [r for r in rows
                        if r["case"] == case and int(float(r["elements"])) == elements]
                if not mine:
                    continue
                k = [int(float(r["half_width_nodes"])) for r in mine]
                widths.update(k)
                x = [w + 1 for w in k]  # log axis: plotted at k + 1
                excess = [float(r["J_ratio_to_lqr"]) - 1 if r["stabilizing"] == "1"
                          else math.nan for r in mine]
                positive.extend(e for e in excess if e > 0)
                # A stable band with J(k) <= J_LQR (the band keeps the whole gain, or
                # rounding) has no logarithm: drawn on the axis floor, not dropped.
                zeros = [xi for xi, e in zip(x, excess) if e <= 0]
                if zeros:
                    at_floor[column].append((zeros, layout_color[layout]))
                excess = [e if e > 0 else math.nan for e in excess]
                pole = [float(r["closed_loop_max_real"]) for r in mine]
                style = dict(color=layout_color[layout], linestyle=STYLES[m % len(STYLES)],
                             marker="o", markersize=3.5)
                top.plot(x, excess, label=LAYOUTS.get(layout, layout) if m == 0 else None,
                         **style)
                bottom.plot(x, pole, **style)
        top.set_title(LABELS.get(cost, cost))
        top.set_xscale("log")
        top.set_yscale("log")
        top.grid(True, which="both", alpha=0.3)
        top.legend(loc="upper right", fontsize=8, title="actuators", title_fontsize=8)
        # Linear within 1e-3 1/s of zero, so that lightly damped stable poles are not on the
        # axis.
        bottom.set_yscale("symlog", linthresh=1e-3, linscale=0.5)
        bottom.axhline(0.0, color="black", linewidth=0.8)
        bottom.set_xlabel("band half-width k (nodes), at k + 1")
        bottom.grid(True, which="both", alpha=0.3)
    floor = 10 ** math.floor(math.log10(min(positive)) - 1) if positive else 1e-16
    axes[0][0].set_ylim(bottom=floor)
    for column, marks in enumerate(at_floor):
        for x, color in marks:
            axes[0][column].plot(x, [floor] * len(x), marker=FLOOR_MARKER, linestyle="none",
                                 color=color, markerfacecolor="none", markersize=8,
                                 markeredgewidth=1.4, clip_on=False, zorder=5)
    axes[0][0].set_ylabel("J(k) / J_LQR − 1  (stable bands only)")
    axes[1][0].set_ylabel("rightmost pole Re λ (1/s)\n> 0: unstable")
    ticks = sorted(widths)
    for ax in axes[1]:
        ax.set_xticks([w + 1 for w in ticks], [str(w) for w in ticks])
        ax.xaxis.set_minor_locator(NullLocator())
    handles = [plt.Line2D([], [], color="black", linestyle=STYLES[m % len(STYLES)],
                          marker="o", markersize=3.5, label=f"{elements} elements")
               for m, elements in enumerate(meshes)]
    if any(at_floor):
        handles.append(plt.Line2D([], [], marker=FLOOR_MARKER, linestyle="none", color="black",
                                  markerfacecolor="none", markersize=8, markeredgewidth=1.4,
                                  label="top row: stable band with J(k) ≤ J_LQR\n"
                                        "(whole gain kept, or rounding),\n"
                                        "drawn on the axis floor"))
    # In the last column's pole panel, above its curves: the consistent costs' poles are all
    # stable, the space above zero is free.
    axes[1][-1].legend(handles=handles, loc="upper right", fontsize=8, title="mesh",
                       title_fontsize=8)
    fig.suptitle("banded LQR: nodal gains zeroed beyond k nodes, one column per cost")
    save(fig, figures, "locality_costs")


if __name__ == "__main__":
    main()
