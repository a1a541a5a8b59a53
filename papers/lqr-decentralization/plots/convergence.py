#!/usr/bin/python3
"""Figures of the `beamlqr convergence` study: the FEM controller against the PDE kernels.

Usage: /usr/bin/python3 convergence.py DATA_DIR FIGURES_DIR

DATA_DIR is the folder of `beamlqr convergence --out DATA_DIR`. Writes to FIGURES_DIR:
- convergence_profiles: the regular parts of the FEM position and velocity kernels at
  x0 = 1/3 on the three coarsest meshes over the analytic limit, per cost;
- convergence_errors: the largest error of each FEM kernel against N_e (log-log), with the
  fitted orders, for both costs and both diagonal points, and the fitted delta weight's error;
- kernel_width: the decay rate, oscillation and width of the position kernel measured on the
  clamped beam (analytic module and FEM) against the infinite beam's prediction over the
  control weight c.
"""
import math
import pathlib
import sys

import matplotlib.pyplot as plt

from plot_common import read_rows, read_summary, save

COSTS = {"l2": "L2 cost", "energy": "energy cost"}
KERNELS = {"position": "position kernel $K_p$", "velocity": "velocity kernel $K_v$ (regular part)"}


def as_float(text):
    return float(text) if text not in ("", "nan") else math.nan


def x0_label(x0):
    return "1/3" if abs(x0 - 1 / 3) < 1e-12 else f"{x0:g}"


def profiles_figure(data, figures, summary):
    """Per cost: the regular parts over the analytic limit (left) and |FEM - PDE| (right)."""
    rows = read_rows(data / "kernel_profiles.csv")
    meshes = summary["convergence"]["elements"][:3]
    costs = list(dict.fromkeys(r["cost"] for r in rows))
    x0s = sorted({float(r["x0"]) for r in rows})
    x0 = min(x0s, key=lambda v: abs(v - 1 / 3))
    fig, axes = plt.subplots(len(costs), 2, figsize=(12, 3.9 * len(costs)), squeeze=False,
                             constrained_layout=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, cost in enumerate(costs):
        left, right = axes[i]
        for kernel, style in (("position", "-"), ("velocity", "--")):
            mine = [r for r in rows if r["cost"] == cost and r["kernel"] == kernel
                    and float(r["x0"]) == x0]
            xi = [float(r["xi"]) for r in mine]
            exact = [float(r["analytic"]) for r in mine]
            left.plot(xi, exact, color="black", linewidth=2.4, linestyle=style,
                      label=f"PDE {kernel}, $N_{{tr}} \\to \\infty$")
            for m, elements in enumerate(meshes):
                fem = [float(r[f"fem_{elements}"]) for r in mine]
                if kernel == "position":
                    left.plot(xi, fem, color=colors[m], linewidth=1.0, linestyle=":",
                              label=f"FEM, $N_e$ = {elements}")
                error = [max(abs(f - e), 1e-18) for f, e in zip(fem, exact)]
                right.semilogy(xi, error, color=colors[m], linestyle=style, linewidth=1.0,
                               label=f"{kernel}, $N_e$ = {elements}")
        for ax in (left, right):
            ax.axvline(x0, color="grey", linewidth=0.6, linestyle=":")
            ax.set_xlabel(r"$\xi$ (normalised length)")
            ax.grid(alpha=0.3)
        left.set_title(f"{COSTS.get(cost, cost)}: regular parts of $K_p$ (solid) and $K_v$ "
                       f"(dashed), $x_0$ = {x0_label(x0)}")
        left.set_ylabel(r"$K_{reg}(x_0, \xi)$ (normalised)")
        right.set_title(f"{COSTS.get(cost, cost)}: $|K_{{reg,h}} - K_{{reg}}|$, largest in the "
                        "element holding $x_0$")
        right.set_ylabel("absolute error (normalised)")
        left.legend(fontsize=8)
        right.legend(fontsize=7.5, ncol=2)
    save(fig, figures, "convergence_profiles")


def errors_figure(data, figures, summary):
    series = summary["convergence"]["series"]
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5), constrained_layout=True)
    markers = {"position": "o", "velocity": "s"}
    styles = {"l2": "-", "energy": "--"}
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    x0s = sorted({s["x0"] for s in series})
    for s in series:
        color = colors[x0s.index(s["x0"]) * 2 + (s["kernel"] == "velocity")]
        n = [p["elements"] for p in s["samples"]]
        order = s["max_error_order"]
        slope = f", slope {-order:.2f}" if order is not None else ""
        label = (f"{s['cost']}, {s['kernel']}, $x_0$ = {x0_label(s['x0'])}{slope}")
        left.loglog(n, [p["max_error"] for p in s["samples"]], linestyle=styles[s["cost"]],
                    color=color, label=label)
        # Filled: in the order fit; hollow: at the mesh's rounding level.
        for fit, face in ((True, color), (False, "none")):
            mine = [p for p in s["samples"] if p["in_fit"] == fit]
            left.loglog([p["elements"] for p in mine], [p["max_error"] for p in mine],
                        marker=markers[s["kernel"]], linestyle="none", color=color,
                        markerfacecolor=face, markersize=5)
        if s["x0"] == 0.5 and (s["kernel"] == "velocity" or s["cost"] == "energy"):
            d = s["delta_weight_order"]
            errors = [p["delta_weight_error"] if p["delta_weight_error"] > 0 else math.nan
                      for p in s["samples"]]
            right.loglog(n, errors, marker=markers[s["kernel"]], linestyle=styles[s["cost"]],
                         markersize=4, label=f"{s['cost']}, {s['kernel']}"
                         + (f", slope {-d:.2f}" if d is not None else ""))
    left.set_xlabel("elements $N_e$")
    left.set_ylabel(r"max$_\xi$ $|K_{reg,h}(x_0,\xi) - K_{reg}(x_0,\xi)|$ (normalised)")
    left.set_title("FEM kernel error against the untruncated PDE kernel")
    left.grid(alpha=0.3, which="both")
    bottom, top = left.get_ylim()
    left.set_ylim(bottom / 1e4, top)  # room for the legend below the curves
    left.legend(fontsize=7, loc="lower left", ncol=2,
                title="hollow markers: at the rounding level, not fitted", title_fontsize=7)
    right.set_xlabel("elements $N_e$")
    right.set_ylabel(r"$|w_h - w_\infty|$ (fitted delta weight)")
    right.set_title(r"delta weight $w_h = tr(CK)/tr(DK)$ against $w_\infty$")
    right.grid(alpha=0.3, which="both")
    right.legend(fontsize=8)
    save(fig, figures, "convergence_errors")


def width_figure(data, figures):
    rows = read_rows(data / "kernel_width.csv")
    c = [float(r["control_weight"]) for r in rows]
    fig, (rates, widths) = plt.subplots(1, 2, figsize=(12, 5), constrained_layout=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for key, label, color in (("decay_rate", r"decay rate $\alpha$", colors[0]),
                              ("wavenumber", r"oscillation $\beta$", colors[1])):
        rates.loglog(c, [float(r[f"predicted_{key}"]) for r in rows], color=color,
                     label=f"{label}, infinite beam")
        rates.loglog(c, [as_float(r[f"analytic_{key}"]) for r in rows], "o", color=color,
                     markerfacecolor="none", label=f"{label}, clamped beam (PDE)")
        rates.loglog(c, [as_float(r[f"fem_{key}"]) for r in rows], "x", color=color,
                     label=f"{label}, clamped beam (FEM)")
    rates.set_xlabel("control weight $c$ (cost $w^2 + w_t^2 + c\\,u^2$)")
    rates.set_ylabel("rate (1 / normalised length)")
    rates.set_title(r"tails of $K_p(1/2, 1/2+s) \sim s^{-3/2} e^{-\alpha s}\cos(\beta s+\phi)$")
    rates.grid(alpha=0.3, which="both")
    rates.legend(fontsize=8)
    widths.loglog(c, [float(r["predicted_fwhm"]) for r in rows], color="black",
                  label=r"infinite beam, $W c^{1/8}$")
    widths.loglog(c, [float(r["analytic_fwhm"]) for r in rows], "o", markerfacecolor="none",
                  color=colors[2], label="clamped beam (PDE)")
    widths.loglog(c, [float(r["fem_fwhm"]) for r in rows], "x", color=colors[3],
                  label="clamped beam (FEM)")
    widths.axhline(1.0, color="grey", linewidth=0.8, linestyle=":")
    widths.text(c[0], 1.05, "beam length", fontsize=8, color="grey")
    widths.set_xlabel("control weight $c$")
    widths.set_ylabel("full width at half maximum of $K_p$ (normalised length)")
    widths.set_title("width of the optimal position feedback")
    widths.grid(alpha=0.3, which="both")
    widths.legend(fontsize=8)
    save(fig, figures, "kernel_width")


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: convergence.py DATA_DIR FIGURES_DIR")
    data, figures = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    summary = read_summary(data)
    profiles_figure(data, figures, summary)
    errors_figure(data, figures, summary)
    width_figure(data, figures)


if __name__ == "__main__":
    main()
