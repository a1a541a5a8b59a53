#!/usr/bin/python3
"""Figures of the `beamlqr lqr` studies (seed paper Section 3.4, Figures 3-7).

Usage: /usr/bin/python3 lqr.py DATA_DIR FIGURES_DIR

DATA_DIR holds one folder per run of `beamlqr lqr --out DATA_DIR/<run>`: `distributed`,
`point`, `collocated` and optionally `distributed-unit-max`, `point-saturated` (run with
--saturation), and the consistent costs `distributed-l2` (nodal loads), `field-l2` and
`field-energy` (a control field). Each figure is drawn when its folder exists; PNG + SVG go
to FIGURES_DIR:
  lqr_<run>_response      (Figures 3, 5, 7) the band of nodal deflections over the horizon
                          (open and closed loop), every node in the first 50 ms (resolved),
                          the total mechanical energy (log scale) and max |u|;
  lqr_<run>_gains         (Figure 4, all eight blocks) heat maps of log10 |f_1z| ...
                          |tau_2theta|, each floored at 1e-8 of its block's largest gain;
  lqr_point_profiles      (Figure 6) f_1z and f_2z along the beam for each point actuator;
  lqr_collocated_scale    J / J_LQR of the collocated controller against its gain scale;
  lqr_band_tradeoff       J / J_LQR of the LQR gains truncated to bandwidth k, and the
                          rightmost closed-loop pole (unstable: x).
"""
import math
import pathlib
import sys

import matplotlib.pyplot as plt
from matplotlib.ticker import NullLocator
import numpy as np

from plot_common import read_columns, read_rows, read_summary, save

GAIN_FLOOR = 1e-8  # gain maps: log10 |F| from 1e-8 of each block's largest |F| up


def deflection_matrix(path):
    table = read_columns(path)
    times = np.array(table.pop("t_s"))
    nodes = sorted(table, key=lambda name: int(name.split("_")[1]))
    return times, np.array([table[name] for name in nodes])


def plot_response(data, run, figures):
    summary = read_summary(data)
    envelope = {name: np.array(values)
                for name, values in read_columns(data / "deflection_envelope.csv").items()}
    t_open, w_open = deflection_matrix(data / "deflection_open.csv")
    t_closed, w_closed = deflection_matrix(data / "deflection_closed.csv")
    energy = read_columns(data / "energy.csv")
    control = read_columns(data / "control.csv")
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), constrained_layout=True)
    scale = 1e6  # micrometres
    middle = w_closed.shape[0] // 2
    # Whole horizon: the band between the smallest and largest nodal deflection at each
    # sample (every node at a step coarser than the mode periods would alias).
    ax = axes[0, 0]
    t = envelope["t_s"]
    for loop, color in (("open", "tab:blue"), ("closed", "tab:orange")):
        ax.fill_between(t, scale * envelope[f"{loop}_min_m"], scale * envelope[f"{loop}_max_m"],
                        color=color, alpha=0.35, linewidth=0,
                        label=f"{loop} loop: min..max over the nodes")
    ax.plot(t, scale * envelope["closed_mid_m"], color="black", linewidth=0.8,
            label=f"closed loop, node {middle} (mid-span)")
    step_ms = 1e3 * (t[1] - t[0])
    ax.set_title(f"whole horizon, every {step_ms:.3g} ms: deflection band over the nodes")
    ax.legend(loc="upper right", fontsize=8)
    # First window, resolved: every node of the closed loop, the open-loop mid-span.
    ax = axes[0, 1]
    for row in w_closed:
        ax.plot(1e3 * t_closed, scale * row, linewidth=0.5, color="tab:orange", alpha=0.45)
    ax.plot(1e3 * t_closed, scale * w_closed[middle], color="black", linewidth=1.0,
            label=f"closed loop, node {middle}")
    ax.plot(1e3 * t_open, scale * w_open[middle], color="tab:blue", linewidth=1.0,
            linestyle="--", label=f"open loop, node {middle}")
    window_step_us = 1e6 * (t_closed[1] - t_closed[0])
    ax.set_title(f"first {1e3 * t_closed[-1]:.3g} ms, every {window_step_us:.3g} us: "
                 f"all {w_closed.shape[0]} nodes")
    ax.legend(loc="upper right", fontsize=8)
    limit = 1.05 * scale * max(np.abs(envelope["open_min_m"]).max(),
                               np.abs(envelope["open_max_m"]).max(),
                               np.abs(w_closed).max())
    for ax, unit in ((axes[0, 0], "s"), (axes[0, 1], "ms")):
        ax.set_ylim(-limit, limit)
        ax.set_xlabel(f"time t ({unit})")
        ax.set_ylabel(r"nodal deflection w ($\mu$m)")
        ax.grid(True, alpha=0.3)
    ax = axes[1, 0]
    ax.semilogy(energy["t_s"], energy["energy_open_J"], label="open loop")
    ax.semilogy(energy["t_s"], energy["energy_closed_J"], label="closed loop")
    if "energy_saturated_J" in energy:
        ax.semilogy(energy["t_s"], energy["energy_saturated_J"], "--",
                    label=f"saturated |u| <= {summary['saturation']['limit']:g}")
    ax.axhline(0.01 * energy["energy_closed_J"][0], color="grey", linestyle=":",
               label="1% of E(0)")
    settle = summary["settling_time_s"]
    if settle is not None:
        ax.axvline(settle, color="tab:orange", linestyle=":",
                   label=f"1% settling {settle:.3g} s")
    ax.set_ylim(bottom=max(1e-8 * energy["energy_closed_J"][0],
                           0.5 * min(e for e in energy["energy_closed_J"] if e > 0)))
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("mechanical energy E (J)")
    ax.set_title("total mechanical energy")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    ax = axes[1, 1]
    layout = summary.get("layout", "nodal")
    # A control field's coefficients are accelerations: m/s^2 (deflection), 1/s^2 (slope).
    unit = {"field": "m/s², 1/s²", "point": "N"}.get(layout, "N, N m")
    ax.plot(control["t_s"], control["max_abs_u"], label="closed loop")
    if "max_abs_u_saturated" in control:
        ax.plot(control["t_s"], control["max_abs_u_saturated"], "--", label="saturated")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(f"max over actuators |u| ({unit})")
    ax.set_title(f"control effort (peak {summary['peak_control_effort']:.3g})")
    ax.set_xscale("symlog", linthresh=0.01)
    ax.grid(True, alpha=0.3)
    ax.legend()
    ratio = f", J/J_LQR = {summary['J_ratio_to_lqr']:.4g}" if "J_ratio_to_lqr" in summary else ""
    saturation = summary.get("saturation")
    if saturation:
        settle = saturation["settling_time_s"]
        ratio += (f"; saturated |u| <= {saturation['limit']:g}: 1% settling "
                  + (f"{settle:.3g} s" if settle is not None else "not reached"))
    fig.suptitle(f"{run}: {summary['elements']} elements, J = {summary['J']:.4g}{ratio}")
    save(fig, figures, f"lqr_{run}_response")


def plot_distributed_gains(data, run, figures):
    rows = read_rows(data / "gain_blocks.csv")
    names = ["f_1z", "f_2z", "f_1theta", "f_2theta", "tau_1z", "tau_2z", "tau_1theta",
             "tau_2theta"]
    nodes = sorted({int(float(r["actuator_node"])) for r in rows})
    n = len(nodes)
    index = {node: i for i, node in enumerate(nodes)}
    summary = read_summary(data)
    field = summary.get("layout") == "field"
    # Nodal loads: forces (N) and torques (N m). A control field: its coefficients at the
    # deflection (m/s^2) and slope (1/s^2) DOFs of the Hermite basis.
    units = ({"f_1z": "1/s²", "f_2z": "1/s", "f_1theta": "m/(s² rad)", "f_2theta": "m/(s rad)",
              "tau_1z": "1/(m s²)", "tau_2z": "1/(m s)", "tau_1theta": "1/(s² rad)",
              "tau_2theta": "1/(s rad)"} if field else
             {"f_1z": "N/m", "f_2z": "N s/m", "f_1theta": "N/rad", "f_2theta": "N s/rad",
              "tau_1z": "N m/m", "tau_2z": "N m s/m", "tau_1theta": "N m/rad",
              "tau_2theta": "N m s/rad"})
    # log10 |F| over 8 decades below each block's largest gain: on a linear scale a gain
    # that is small at every distance but spread over the beam looks like 0, and a
    # non-local block looks diagonally dominant.
    fig, axes = plt.subplots(2, 4, figsize=(16, 8), constrained_layout=True)
    for ax, name in zip(axes.flat, names):
        block = np.zeros((n, n))
        for r in rows:
            block[index[int(float(r["actuator_node"]))], index[int(float(r["sensor_node"]))]] = \
                float(r[name])
        largest = np.abs(block).max()
        top = np.log10(largest) if largest > 0 else 0.0  # an all-zero block: all at the floor
        floor = top + math.log10(GAIN_FLOOR)
        with np.errstate(divide="ignore"):
            magnitude = np.maximum(np.log10(np.abs(block)), floor)
        image = ax.imshow(magnitude, cmap="viridis", vmin=floor, vmax=top, origin="upper",
                          extent=(nodes[0] - 0.5, nodes[-1] + 0.5, nodes[-1] + 0.5,
                                  nodes[0] - 0.5))
        label = name.replace("theta", r"\theta").replace("tau", r"\tau")
        symbol = rf"{label.split('_')[0]}_{{{label.split('_')[1]}}}"
        ax.set_title(rf"${symbol}$")
        ax.set_xlabel("sensor node j")
        ax.set_ylabel("actuator node i")
        fig.colorbar(image, ax=ax, shrink=0.8,
                     label=rf"$\log_{{10}}|{symbol}|$ ({units[name]})" "\n"
                           rf"floor: $10^{{{math.log10(GAIN_FLOOR):.0f}}}$ × the block's max")
    cost = summary.get("cost", {}).get("name", "paper")
    what = ("control-field LQR gains" if field else "distributed LQR nodal gains (eq. 44)")
    weights = (f"{summary['normalization']} modes" if cost == "paper" else
               f"consistent {cost} cost, weights " +
               ", ".join(f"{w:g}" for w in summary["cost"]["weights"]))
    fig.suptitle(f"{what}, {summary['elements']} elements, {weights}: magnitude on a log scale")
    save(fig, figures, f"lqr_{run}_gains")


def plot_point_profiles(data, run, figures):
    rows = read_rows(data / "gain_profiles.csv")
    actuators = sorted({int(float(r["actuator"])) for r in rows})
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    for column, unit, ax in (("f_1z", "N/m", axes[0]), ("f_2z", "N s/m", axes[1])):
        for a in actuators:
            mine = [r for r in rows if int(float(r["actuator"])) == a]
            x = [float(r["x_m"]) for r in mine]
            ax.plot(x, [float(r[column]) for r in mine], "o-", markersize=2.5,
                    label=f"actuator at x = {float(mine[0]['actuator_x_m']):.4g} m")
            ax.axvline(float(mine[0]["actuator_x_m"]), color=ax.lines[-1].get_color(),
                       linestyle=":", linewidth=1)
        ax.set_xlabel("sensor position x (m)")
        ax.set_ylabel(f"{column} gain on w(x) ({unit})")
        ax.set_title(rf"${column[0]}_{{{column[2:]}}}$ profile along the beam")
        ax.grid(True, alpha=0.3)
        ax.legend()
    summary = read_summary(data)
    fig.suptitle(f"point-force LQR: nodal gains on the deflection, {summary['elements']} elements")
    save(fig, figures, f"lqr_{run}_profiles")


def plot_scale_sweep(data, run, figures):
    sweep = read_columns(data / "scale_sweep.csv")
    summary = read_summary(data)
    fig, ax = plt.subplots(figsize=(6.4, 4.5), constrained_layout=True)
    finite = [(s, j) for s, j in zip(sweep["scale"], sweep["J_ratio_to_lqr"]) if math.isfinite(j)]
    ax.loglog([s for s, _ in finite], [j for _, j in finite], "o-", markersize=3,
              label="J(s) / J_LQR")
    best = summary["best_scale"]
    ax.loglog([best["scale"]], [best["J_ratio_to_lqr"]], "r*", markersize=12,
              label=f"best s = {best['scale']:.4g}, J/J_LQR = {best['J_ratio_to_lqr']:.4g}")
    ax.loglog([1.0], [summary["J_ratio_to_lqr"]], "ks",
              label=f"inherited (s = 1), J/J_LQR = {summary['J_ratio_to_lqr']:.4g}")
    ax.axhline(1.0, color="grey", linestyle=":", label="LQR")
    ax.set_xlabel(r"gain scale s  ($u_i = -s\,g_i\,\dot w(x_i)$)")
    ax.set_ylabel("J / J_LQR")
    ax.set_title("collocated velocity feedback: one gain scale")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    save(fig, figures, f"lqr_{run}_scale")


def plot_band_tradeoff(runs, figures):
    """Top: J(k)/J_LQR of the stable bandwidths. Bottom: the rightmost closed-loop pole,
    which shows how far each unstable band is from stability (symmetric log scale)."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9.5, 7.4), sharex=True,
                                      constrained_layout=True)
    widths = set()
    for run, data in runs:
        table = read_columns(data / "band_tradeoff.csv")
        k = np.array(table["half_width_nodes"])
        widths.update(int(w) for w in k)
        stable = np.array(table["stabilizing"]) == 1.0
        ratio = np.array(table["J_ratio_to_lqr"])
        x = k + 1  # log axis: plotted at k + 1
        # Unstable bandwidths have no cost (NaN in the CSV): the line breaks there.
        line, = top.plot(x, np.where(stable, ratio, np.nan), "o-", label=run)
        pole = np.array(table["closed_loop_max_real"])
        bottom.plot(x, pole, "-", color=line.get_color(), alpha=0.5)
        bottom.plot(x[stable], pole[stable], "o", color=line.get_color(), label=f"{run}: stable")
        if (~stable).any():
            bottom.plot(x[~stable], pole[~stable], "x", color=line.get_color(), markersize=9,
                        mew=2, label=f"{run}: unstable")
    top.set_xscale("log")
    top.set_yscale("log")
    top.axhline(1.0, color="grey", linestyle=":")
    top.set_yticks([1, 2, 5, 10, 20, 50], ["1", "2", "5", "10", "20", "50"])
    top.set_ylabel("J(k) / J_LQR (stable bands only)")
    top.set_title("locality / performance trade-off of banded nodal gains")
    top.grid(True, which="both", alpha=0.3)
    top.legend(loc="upper right")
    # Linear within 1e-3 1/s of zero: the decentralized point loop's slowest pole sits at
    # -2.8e-3 1/s and must not look as if it were on the axis.
    bottom.set_yscale("symlog", linthresh=1e-3, linscale=0.5)
    bottom.axhline(0.0, color="black", linewidth=0.8)
    bottom.set_ylabel("rightmost pole Re λ (1/s)\n> 0: unstable")
    bottom.set_xlabel("half-width k of the band (nodal gains zeroed beyond k nodes), at k + 1")
    bottom.grid(True, which="both", alpha=0.3)
    bottom.legend(loc="center left", bbox_to_anchor=(1.02, 0.5), fontsize=8)
    ticks = sorted(widths)
    bottom.set_xticks([w + 1 for w in ticks], [str(w) for w in ticks])
    bottom.xaxis.set_minor_locator(NullLocator())
    save(fig, figures, "lqr_band_tradeoff")


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: lqr.py DATA_DIR FIGURES_DIR")
    data, figures = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    band_runs = []
    for run in ("distributed", "distributed-unit-max", "distributed-l2", "field-l2",
                "field-energy", "point", "point-saturated", "collocated"):
        folder = data / run
        if not (folder / "summary.json").exists():
            continue
        plot_response(folder, run, figures)
        if (folder / "gain_blocks.csv").exists():
            plot_distributed_gains(folder, run, figures)
        if (folder / "gain_profiles.csv").exists() and run == "point":
            plot_point_profiles(folder, run, figures)
        if (folder / "scale_sweep.csv").exists():
            plot_scale_sweep(folder, run, figures)
        if (folder / "band_tradeoff.csv").exists() and run in ("distributed", "point",
                                                                "distributed-unit-max"):
            band_runs.append((run, folder))
    if band_runs:
        plot_band_tradeoff(band_runs, figures)


if __name__ == "__main__":
    main()
