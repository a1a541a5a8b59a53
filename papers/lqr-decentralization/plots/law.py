#!/usr/bin/python3
"""Figures of the `beamlqr law` study: when is the optimal beam controller decentralized?

Usage: /usr/bin/python3 law.py DATA_DIR FIGURES_DIR

DATA_DIR is the folder of `beamlqr law --out DATA_DIR` (law_points.csv, law_thresholds.csv).
Writes to FIGURES_DIR:
  law_phase.png/.svg        J/J* - 1 of the best u = -d w_t against the locality number Lambda,
                            FEM (solid, markers) and the infinite beam's prediction (dashed),
                            one colour per damping model; the 1 % crossing Lambda* marked.
                            Columns: L2 and energy cost; rows: the paper's initial state and
                            the equal-energy covariance.
  law_decay_rates.png/.svg  slowest decay rate of the LQR (solid) and of u = -d w_t (dashed)
                            against Lambda, L2 and energy cost, the paper's initial state.
"""
import math
import pathlib
import sys

import matplotlib.pyplot as plt

from damping_label import damping_label
from plot_common import read_rows, save

COSTS = {"l2": "consistent L² cost", "energy": "consistent energy cost"}
STATES = {"equal-amplitude": "paper's x₀ (modes 1–15, equal amplitude)",
          "equal-energy": "trace(P X₀), equal energy in modes 1–15"}


MARKERS = ["o", "s", "^", "D", "v", "P"]


def number(text):
    return float(text) if text not in ("", "nan", "NaN") else math.nan


FLOOR = 1e-8


def floor(values, low=FLOOR):
    """Excesses at or below round-off are drawn at `low`, the panel's floor."""
    return [max(v, low) for v in values]


def phase_figure(points, thresholds, figures):
    costs = [c for c in COSTS if any(p["cost"] == c for p in points)]
    states = [s for s in STATES if any(p["initial_states"] == s for p in points)]
    dampings = list(dict.fromkeys(p["damping"] for p in points))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, axes = plt.subplots(len(states), len(costs), figsize=(6.2 * len(costs), 4.6 * len(states)),
                             sharex=True, sharey=True, squeeze=False, constrained_layout=True)
    for row, state in enumerate(states):
        for col, cost in enumerate(costs):
            ax = axes[row][col]
            for d, damping in enumerate(dampings):
                mine = [p for p in points if p["cost"] == cost and p["initial_states"] == state
                        and p["damping"] == damping]
                lam = [number(p["lambda"]) for p in mine]
                color = colors[d % len(colors)]
                marker = MARKERS[d % len(MARKERS)]
                # Later curves are drawn thinner, so that equal curves (no and external
                # damping) stay visible one inside the other.
                width = 2.6 - 0.4 * d
                ax.plot(lam, floor([number(p["fem_damping_excess"]) for p in mine]), "-",
                        marker=marker, color=color, markersize=3.5, linewidth=width,
                        markerfacecolor="none", label=damping_label(damping))
                ax.plot(lam, floor([number(p["infinite_damping_excess"]) for p in mine]), "--",
                        color=color, linewidth=1.0)
                ax.plot(lam, floor([number(p["fem_stiffness_damping_excess"]) for p in mine]),
                        ":", color=color, linewidth=1.4)
                for t in thresholds:
                    if (t["cost"] == cost and t["initial_states"] == state and t["damping"] == damping
                            and t["law"] == "damping" and abs(number(t["threshold"]) - 0.01) < 1e-12):
                        star = number(t["fem_upper"])
                        if math.isfinite(star):
                            ax.plot([star], [0.01], marker="*", markersize=11, color=color,
                                    markeredgecolor="black", linestyle="none")
            ax.axhline(0.01, color="gray", linewidth=0.8, linestyle=":")
            ax.axhline(0.1, color="gray", linewidth=0.8, linestyle=":")
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_ylim(FLOOR / 2, 1e2)
            ax.grid(True, which="major", alpha=0.3)
            ax.set_title(f"{COSTS[cost]}; {STATES[state]}", fontsize=10)
            if row == len(states) - 1:
                ax.set_xlabel("locality number Λ = L (a/c)^{1/8} (ρA/EI)^{1/4}  (–)")
            if col == 0:
                ax.set_ylabel("J / J* − 1  (–)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    handles += [plt.Line2D([], [], color="black", linestyle="-", marker="o", markersize=3,
                           markerfacecolor="none"),
                plt.Line2D([], [], color="black", linestyle="--"),
                plt.Line2D([], [], color="black", linestyle=":"),
                plt.Line2D([], [], color="black", marker="*", markersize=10, linestyle="none")]
    labels += ["u = −d w_t, best d, FEM (mesh resolving 3.27 L/Λ)",
               "u = −d w_t, infinite beam's prediction",
               "u = −(k w + d w_t), best k ≥ 0 and d, FEM",
               "Λ*: u = −d w_t crosses 1 % (FEM)"]
    legend = fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0),
                        ncol=2, fontsize=8.5, title=f"excesses at or below {FLOOR:g} drawn at the floor")
    save(fig, figures, "law_phase", bbox_inches="tight", bbox_extra_artists=[legend])


def decay_figure(points, figures):
    costs = [c for c in COSTS if any(p["cost"] == c for p in points)]
    dampings = list(dict.fromkeys(p["damping"] for p in points))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, axes = plt.subplots(1, len(costs), figsize=(6.2 * len(costs), 4.4), sharey=True,
                             squeeze=False, constrained_layout=True)
    for col, cost in enumerate(costs):
        ax = axes[0][col]
        for d, damping in enumerate(dampings):
            mine = [p for p in points if p["cost"] == cost and p["damping"] == damping
                    and p["initial_states"] == "equal-amplitude"]
            lam = [number(p["lambda"]) for p in mine]
            color = colors[d % len(colors)]
            ax.plot(lam, [number(p["optimal_decay_rate"]) for p in mine], "-", color=color,
                    linewidth=2.6 - 0.4 * d, label=damping_label(damping))
            ax.plot(lam, [number(p["damping_decay_rate"]) for p in mine], "--", color=color)
        ax.axhline(10.0, color="gray", linewidth=0.8, linestyle=":")
        ax.text(15.0, 9.0, "10 1/s: the matched-performance target", fontsize=8, color="gray",
                va="top", ha="center")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(True, which="major", alpha=0.3)
        ax.set_title(COSTS[cost], fontsize=10)
        ax.set_xlabel("locality number Λ  (–)")
        if col == 0:
            ax.set_ylabel("slowest decay rate −max Re s  (1/s)")
    handles, labels = axes[0][0].get_legend_handles_labels()
    handles += [plt.Line2D([], [], color="black", linestyle="-"),
                plt.Line2D([], [], color="black", linestyle="--")]
    labels += ["LQR", "best u = −d w_t"]
    legend = fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=2,
                        fontsize=8.5)
    save(fig, figures, "law_decay_rates", bbox_inches="tight", bbox_extra_artists=[legend])


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: law.py DATA_DIR FIGURES_DIR")
    data, figures = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    points = read_rows(data / "law_points.csv")
    thresholds = read_rows(data / "law_thresholds.csv")
    phase_figure(points, thresholds, figures)
    decay_figure(points, figures)


if __name__ == "__main__":
    main()
