#!/usr/bin/python3
"""Figures of the `beamlqr kernel` study (seed paper Section 2, Figure 2).

Usage: /usr/bin/python3 kernel.py DATA_DIR FIGURES_DIR

Reads DATA_DIR/summary.json, DATA_DIR/metrics.csv and the DATA_DIR/profiles_x0_*.csv files
written by `beamlqr kernel --out DATA_DIR`, and writes PNG + SVG (prefix `kernel`, or
`kernel_energy` for a study run with --cost energy):
  kernel_figure2          the paper's kernel K(x0, xi) (eq. 30), one panel per x0, one
                          curve per N_tr (the reproduction of Figure 2); state cost only:
                          eq. 30 has the paper's modal weights whatever --cost says, so an
                          energy-cost study would redraw the same figure;
  kernel_velocity_position  top: the exact velocity kernel K_v; bottom: the regular part of
                          the exact position kernel (K_p itself for the state cost) with its
                          limit c G (G/2 for the state cost) overlaid;
  kernel_regular          the regular part K_v - w_inf D_N of the velocity kernel, with c G.
"""
import csv
import json
import math
import pathlib
import sys

import matplotlib.pyplot as plt

from plot_common import read_columns, save


def save_tight(fig, figures, name):
    save(fig, figures, name, bbox_inches="tight")


def read_metrics(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def green_coefficient(metrics, kernel):
    for row in metrics:
        if row["kernel"] == kernel:
            return float(row["green_coefficient"])
    raise KeyError(kernel)


def coefficient_label(c):
    """c G with c named when it is one of the limits of the report (c = 1): 1/2 (state cost),
    -1/8 and -1/(8 sqrt 2) (energy cost)."""
    named = ((0.5, "G/2"), (-0.125, "−G/8"), (-0.125 / math.sqrt(2.0), "−G/(8√2)"))
    for value, name in named:
        if math.isclose(c, value, rel_tol=1e-12):
            return name
    return f"{c:.4g} G".replace("-", "−")


def colours(count):
    cmap = plt.get_cmap("viridis")
    return [cmap(0.85 * i / max(count - 1, 1)) for i in range(count)]


def on_top(index, count):
    """z-order that draws the small N_tr (wide, low) curves over the tall large-N_tr ones."""
    return 2 + count - index


def tidy(ax):
    ax.set_xlim(0, 1)
    ax.grid(alpha=0.3)
    ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 3))


def plot_truncations(ax, columns, name, ntrs, palette, lw, labelled=True):
    """One curve per truncation N_tr of the profile columns `name`_N<ntr>."""
    for i, (colour, ntr) in enumerate(zip(palette, ntrs)):
        ax.plot(columns["xi"], columns[f"{name}_N{ntr}"], color=colour, lw=lw,
                zorder=on_top(i, len(ntrs)),
                label=f"$N_{{tr}}$ = {ntr}" if labelled else None)


def plot_green_limit(ax, columns, coefficient):
    """The N_tr -> infinity limit c G(x0, xi) of a kernel's regular part."""
    ax.plot(columns["xi"], [coefficient * g for g in columns["green"]], color="crimson",
            lw=1.6, ls="--", zorder=20, label=coefficient_label(coefficient))


def frame_panel(ax, x0, title, xlabel):
    """The feedback point x0 as a dotted line; the panel's title and xi axis label."""
    ax.axvline(x0, color="0.6", lw=0.6, ls=":")
    if title:
        ax.set_title(f"$x_0$ = {x0:.4g}", pad=12)
    if xlabel:
        ax.set_xlabel(r"$\xi$ (normalised position, L = 1)")
    tidy(ax)


def save_figure2(x0s, profiles, ntrs, figures, prefix="kernel"):
    """The reproduction of Figure 2: the paper's kernel, one panel per x0 (profiles: the
    columns of each profiles_x0_*.csv), one curve per N_tr, as figures/<prefix>_figure2."""
    fig, axes = plt.subplots(1, len(x0s), figsize=(4.2 * len(x0s), 3.6), squeeze=False,
                             gridspec_kw={"wspace": 0.3})
    for ax, x0, columns in zip(axes[0], x0s, profiles):
        plot_truncations(ax, columns, "paper", ntrs, colours(len(ntrs)), lw=1.0)
        frame_panel(ax, x0, title=True, xlabel=True)
    axes[0][0].set_ylabel(r"$K(x_0, \xi)$ (per unit length$^2$)")
    axes[0][-1].legend(loc="upper right")
    fig.suptitle("Paper's feedback kernel, eq. 30 (normalised clamped-clamped beam)", y=1.02)
    save_tight(fig, figures, f"{prefix}_figure2")


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: kernel.py DATA_DIR FIGURES_DIR")
    data = pathlib.Path(sys.argv[1])
    figures = pathlib.Path(sys.argv[2])
    figures.mkdir(parents=True, exist_ok=True)
    summary = json.loads((data / "summary.json").read_text())
    metrics = read_metrics(data / "metrics.csv")
    ntrs = summary["ntr"]
    x0s = summary["x0"]
    cost = summary["cost"]
    prefix = "kernel" if cost == "state" else f"kernel_{cost}"
    profiles = [read_columns(data / name) for name in summary["profile_files"]]
    palette = colours(len(ntrs))
    width = 4.2 * len(x0s)

    # The paper's kernel (eq. 30) does not depend on the cost: drawn once, with the state cost.
    if cost == "state":
        save_figure2(x0s, profiles, ntrs, figures, prefix)

    # Exact velocity kernel versus exact position kernel (regular part) with its limit c G.
    c_position = green_coefficient(metrics, "position")
    fig, axes = plt.subplots(2, len(x0s), figsize=(width, 6.4), squeeze=False,
                             gridspec_kw={"wspace": 0.3, "hspace": 0.25})
    for j, (x0, columns) in enumerate(zip(x0s, profiles)):
        top, bottom = axes[0][j], axes[1][j]
        plot_truncations(top, columns, "velocity", ntrs, palette, lw=1.0)
        plot_truncations(bottom, columns, "position_regular", ntrs, palette, lw=1.1,
                         labelled=False)
        plot_green_limit(bottom, columns, c_position)
        frame_panel(top, x0, title=True, xlabel=False)
        frame_panel(bottom, x0, title=False, xlabel=True)
    axes[0][0].set_ylabel(r"velocity kernel $K_v(x_0, \xi)$")
    position_label = (r"position kernel $K_p(x_0, \xi)$" if cost == "state"
                      else r"$K_p - \frac{1}{2} D_N$ (regular part)")
    axes[1][0].set_ylabel(position_label)
    axes[0][-1].legend(loc="upper right")
    axes[1][-1].legend(loc="best")
    fig.suptitle(f"Exact LQR kernels, {cost} cost: $u = -K_p w - K_v w_t$", y=1.01)
    save_tight(fig, figures, f"{prefix}_velocity_position")

    # Regular part of the velocity kernel (K_v = w_inf delta + K_reg).
    c_velocity = green_coefficient(metrics, "velocity")
    fig, axes = plt.subplots(1, len(x0s), figsize=(width, 3.6), squeeze=False,
                             gridspec_kw={"wspace": 0.3})
    for ax, x0, columns in zip(axes[0], x0s, profiles):
        plot_truncations(ax, columns, "velocity_regular", ntrs, palette, lw=1.1)
        plot_green_limit(ax, columns, c_velocity)
        frame_panel(ax, x0, title=True, xlabel=True)
    axes[0][0].set_ylabel(r"$K_v - w_\infty D_N$ (regular part)")
    axes[0][-1].legend(loc="best")
    fig.suptitle(f"Regular part of the velocity kernel, {cost} cost", y=1.02)
    save_tight(fig, figures, f"{prefix}_regular")


if __name__ == "__main__":
    main()
