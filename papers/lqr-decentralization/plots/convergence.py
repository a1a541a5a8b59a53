#!/usr/bin/python3
"""Figures of the `beamlqr convergence` study: the FEM controller against the PDE kernels.

Usage: /usr/bin/python3 convergence.py DATA_DIR FIGURES_DIR

DATA_DIR is the folder of `beamlqr convergence --out DATA_DIR`. Writes to FIGURES_DIR:
- convergence_profiles: the regular parts of the FEM position and velocity kernels at
  x0 = 1/3 on the three coarsest meshes over the analytic limit, per cost;
- convergence_errors: the largest error of each FEM kernel against N_e (log-log), with the
  fitted orders, for both costs and both diagonal points, and the fitted delta weight's error
  for both costs and both kernels; a value of exactly 0 (no logarithm) is drawn as an open
  triangle on the axis floor, named in the legend;
- kernel_width: the decay rate, oscillation and width of the position kernel measured on the
  clamped beam (analytic module and FEM) against the infinite beam's prediction over the
  control weight c (top), and measured / predicted - 1 on the same c axis (bottom; the weights
  with no tail on the beam to fit are shaded).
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


FLOOR_MARKER = "v"  # a value of 0 (no logarithm), drawn on the axis floor


def floor_handle():
    return plt.Line2D([], [], marker=FLOOR_MARKER, linestyle="none", color="black",
                      markerfacecolor="none", markersize=8, markeredgewidth=1.4)


def mark_at_floor(ax, points, color):
    """Points whose value is not positive cannot sit on a log axis: each is drawn as an open
    triangle in its series' colour on the axis floor (set before this call), not dropped."""
    if points:
        floor = ax.get_ylim()[0]
        ax.plot(points, [floor] * len(points), marker=FLOOR_MARKER, linestyle="none",
                color=color,
                markerfacecolor="none", markersize=8, markeredgewidth=1.4, clip_on=False,
                zorder=5)


def floor_below(values):
    """A log-axis floor a factor 5 below the smallest positive value."""
    return min(v for v in values if v > 0) / 5


def errors_figure(data, figures, summary):
    series = summary["convergence"]["series"]
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5), constrained_layout=True)
    markers = {"position": "o", "velocity": "s"}
    styles = {"l2": "-", "energy": "--"}
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    x0s = sorted({s["x0"] for s in series})
    left_zeros = []  # (elements, colour) of the errors that are not positive
    for s in series:
        color = colors[x0s.index(s["x0"]) * 2 + (s["kernel"] == "velocity")]
        n = [p["elements"] for p in s["samples"]]
        order = s["max_error_order"]
        slope = f", slope {-order:.2f}" if order is not None else ""
        label = (f"{s['cost']}, {s['kernel']}, $x_0$ = {x0_label(s['x0'])}{slope}")
        left.loglog(n, [p["max_error"] if p["max_error"] > 0 else math.nan
                        for p in s["samples"]], linestyle=styles[s["cost"]],
                    color=color, label=label)
        # Filled: in the order fit; hollow: at the mesh's rounding level.
        for fit, face in ((True, color), (False, "none")):
            mine = [p for p in s["samples"] if p["in_fit"] == fit and p["max_error"] > 0]
            left.loglog([p["elements"] for p in mine], [p["max_error"] for p in mine],
                        marker=markers[s["kernel"]], linestyle="none", color=color,
                        markerfacecolor=face, markersize=5)
        left_zeros += [(p["elements"], color) for p in s["samples"]
                       if not p["max_error"] > 0]
    # The fitted delta weight is one number per mesh, cost and kernel (the trace ratio does not
    # depend on x0): one series each, taken at the first diagonal point.
    right_zeros = []
    for c, s in enumerate(x for x in series if x["x0"] == x0s[0]):
        color = colors[4 + c]
        d = s["delta_weight_order"]
        n = [p["elements"] for p in s["samples"]]
        errors = [p["delta_weight_error"] for p in s["samples"]]
        limit = {0.0: "0", 0.5: "1/2", 1.0: "1"}.get(s["delta_weight"], f"{s['delta_weight']:.4g}")
        if math.isclose(s["delta_weight"], math.sqrt(2.0), rel_tol=1e-12):
            limit = "√2"
        # The l2 position and velocity errors nearly coincide: the position series in large
        # open circles around the velocity series' small filled squares.
        position = s["kernel"] == "position"
        right.loglog(n, [e if e > 0 else math.nan for e in errors], marker=markers[s["kernel"]],
                     linestyle=styles[s["cost"]], color=color, markersize=8 if position else 4,
                     markerfacecolor="none" if position else color, zorder=3 if position else 2,
                     label=f"{s['cost']}, {s['kernel']} ($w_\infty$ = {limit})"
                     + (f", slope {-d:.2f}" if d is not None else ""))
        right_zeros += [(m, color) for m, e in zip(n, errors)
                        if not e > 0]
    left.set_xlabel("elements $N_e$")
    left.set_ylabel(r"max$_\xi$ $|K_{reg,h}(x_0,\xi) - K_{reg}(x_0,\xi)|$ (normalised)")
    left.set_title("FEM kernel error against the untruncated PDE kernel")
    left.grid(alpha=0.3, which="both")
    bottom, top = left.get_ylim()
    left.set_ylim(bottom / 1e4, top)  # room for the legend below the curves
    for elements, color in left_zeros:
        mark_at_floor(left, [elements], color)
    handles, labels = left.get_legend_handles_labels()
    if left_zeros:
        handles.append(floor_handle())
        labels.append("error exactly 0: on the axis floor")
    left.legend(handles, labels, fontsize=7, loc="lower left", ncol=2,
                title="hollow markers: at the rounding level, not fitted", title_fontsize=7)
    right.set_xlabel("elements $N_e$")
    right.set_ylabel(r"$|w_h - w_\infty|$ (fitted delta weight, normalised)")
    right.set_title(r"delta weight $w_h = tr(CK)/tr(DK)$ against $w_\infty$")
    right.grid(alpha=0.3, which="both")
    if right_zeros:
        right.set_ylim(floor_below(
            [p["delta_weight_error"] for s in series for p in s["samples"]]),
            right.get_ylim()[1])
    for elements, color in right_zeros:
        mark_at_floor(right, [elements], color)
    handles, labels = right.get_legend_handles_labels()
    if right_zeros:
        handles.append(floor_handle())
        labels.append("$w_h = w_\\infty$ exactly (in double precision):\n"
                      "drawn on the axis floor, 0 having no logarithm")
    right.legend(handles, labels, fontsize=8)
    save(fig, figures, "convergence_errors")


def relative_deviation(rows, measured, predicted):
    """measured / predicted - 1 of each row (NaN where nothing was measured)."""
    return [as_float(r[measured]) / float(r[predicted]) - 1 for r in rows]


def shade_without_tail(ax, c, rows, text_y):
    """The control weights with no tail on the beam to fit (rate and oscillation NaN): a grey
    band from half-way (in log c) before the first of them to the axis' end, labelled at
    height text_y (in axes coordinates)."""
    missing = [i for i, r in enumerate(rows) if math.isnan(as_float(r["analytic_decay_rate"]))]
    if not missing:
        return
    first = missing[0]
    left = math.sqrt(c[first - 1] * c[first]) if first > 0 else c[first]
    ax.axvspan(left, c[-1] * 3, color="0.88", linewidth=0, zorder=0)
    ax.text(math.sqrt(left * c[-1]), text_y, "no tail on the beam to fit:\nnot measured",
            transform=ax.get_xaxis_transform(), ha="center", va="center", fontsize=8,
            color="0.35")


def width_figure(data, figures):
    rows = read_rows(data / "kernel_width.csv")
    c = [float(r["control_weight"]) for r in rows]
    fig, axes = plt.subplots(2, 2, figsize=(12, 8.6), sharex=True, constrained_layout=True,
                             gridspec_kw={"height_ratios": [3, 2]})
    (rates, widths), (rate_errors, width_errors) = axes
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for key, label, color in (("decay_rate", r"decay rate $\alpha$", colors[0]),
                              ("wavenumber", r"oscillation $\beta$", colors[1])):
        rates.loglog(c, [float(r[f"predicted_{key}"]) for r in rows], color=color,
                     label=f"{label}, infinite beam")
        rates.loglog(c, [as_float(r[f"analytic_{key}"]) for r in rows], "o", color=color,
                     markerfacecolor="none", label=f"{label}, clamped beam (PDE)")
        rates.loglog(c, [as_float(r[f"fem_{key}"]) for r in rows], "x", color=color,
                     label=f"{label}, clamped beam (FEM)")
        rate_errors.plot(c, relative_deviation(rows, f"analytic_{key}", f"predicted_{key}"),
                         "o-", color=color, markerfacecolor="none", linewidth=0.8,
                         label=f"{label}, PDE")
        rate_errors.plot(c, relative_deviation(rows, f"fem_{key}", f"predicted_{key}"),
                         "x--", color=color, linewidth=0.8, label=f"{label}, FEM")
    shade_without_tail(rates, c, rows, 0.9)
    shade_without_tail(rate_errors, c, rows, 0.88)
    rates.set_ylabel("rate (1 / normalised length)")
    rates.set_title(r"tails of $K_p(1/2, 1/2+s) \sim s^{-3/2} e^{-\alpha s}\cos(\beta s+\phi)$")
    rates.grid(alpha=0.3, which="both")
    rates.legend(fontsize=8, loc="lower left")
    widths.loglog(c, [float(r["predicted_fwhm"]) for r in rows], color="black",
                  label=r"infinite beam, $W c^{1/8}$")
    widths.loglog(c, [float(r["analytic_fwhm"]) for r in rows], "o", markerfacecolor="none",
                  color=colors[2], label="clamped beam (PDE)")
    widths.loglog(c, [float(r["fem_fwhm"]) for r in rows], "x", color=colors[3],
                  label="clamped beam (FEM)")
    width_errors.plot(c, relative_deviation(rows, "analytic_fwhm", "predicted_fwhm"), "o-",
                      markerfacecolor="none", color=colors[2], linewidth=0.8,
                      label="clamped beam (PDE)")
    width_errors.plot(c, relative_deviation(rows, "fem_fwhm", "predicted_fwhm"), "x--",
                      color=colors[3], linewidth=0.8, label="clamped beam (FEM)")
    widths.axhline(1.0, color="grey", linewidth=0.8, linestyle=":")
    widths.text(c[0], 1.05, "beam length", fontsize=8, color="grey")
    widths.set_ylabel("full width at half maximum of $K_p$ (normalised length)")
    widths.set_title("width of the optimal position feedback")
    widths.grid(alpha=0.3, which="both")
    widths.legend(fontsize=8, loc="upper left")
    # Signed deviations up to 1 in size: symmetric log, linear within 10^-3 (0.1 %) of zero,
    # so that the agreement below 0.1 % reads as 0 and the misses of a few % stand apart.
    for ax in (rate_errors, width_errors):
        ax.set_xscale("log")
        ax.set_yscale("symlog", linthresh=1e-3, linscale=1.0)
        ax.set_ylim(-1, 1)
        ax.set_yticks([-1, -1e-1, -1e-2, -1e-3, 0, 1e-3, 1e-2, 1e-1, 1],
                      ["−100 %", "−10 %", "−1 %", "−0.1 %", "0", "0.1 %", "1 %", "10 %",
                       "100 %"])
        ax.axhline(0.0, color="black", linewidth=0.8)
        ax.grid(alpha=0.3, which="major")
        ax.set_ylabel("measured / predicted − 1")
        ax.set_xlim(c[0] / 3, c[-1] * 3)
    rate_errors.set_xlabel("control weight $c$ (cost $w^2 + w_t^2 + c\\,u^2$)")
    rate_errors.set_title("rate and oscillation: clamped beam against the infinite beam")
    rate_errors.legend(fontsize=8, ncol=2, loc="lower right")
    width_errors.set_xlabel("control weight $c$")
    width_errors.set_title("width: clamped beam against the infinite beam")
    width_errors.legend(fontsize=8, loc="lower left")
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
