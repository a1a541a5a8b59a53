"""Riccati solver benchmark: time and relative residual vs element count.

Usage: /usr/bin/python3 care_benchmark.py DATA_DIR FIGURES_DIR [NAME]

Reads DATA_DIR/care_benchmark.json, the Google Benchmark JSON written by
`bench_care --benchmark_out=DATA_DIR/care_benchmark.json --benchmark_out_format=json`, and
DATA_DIR/scipy_care.json (benchmarks/scipy_care.py) when present - scripts/bench-care makes
both in one run - and writes NAME_time.{png,svg} (CPU time vs elements, log-log, every
method) and NAME_residual.{png,svg} (relative CARE residual vs elements) into FIGURES_DIR;
NAME defaults to care_benchmark.
"""
import json
import pathlib
import sys

import matplotlib.pyplot as plt
from matplotlib.ticker import NullLocator

from plot_common import save

SCENARIOS = {0: "distributed actuators (Sec. 3.4.1)", 1: "point forces (Sec. 3.4.2)"}
LABELS = {
    "CareSchur": "solve_care, Schur (default)",
    "CareSchurNoCondition": "solve_care, Schur, no condition estimate",
    "CareSchurUnrefinedNoCondition": "solve_care, Schur, P0 alone (no refinement, no estimate)",
    "CareSignFunction": "solve_care, sign function",
    "CareSignFunctionNoCondition": "solve_care, sign function, no condition estimate",
    "CareDoubling": "solve_care, doubling (SDA)",
    "SlicotSB02OD": "SLICOT SB02OD",
    "SciPyCare": "SciPy solve_continuous_are",
    "SlicotSB02MD": "SLICOT SB02MD (SCAL='G')",
    "SlicotMB03XD": "SLICOT MB03XD+MB03ZD (symplectic URV), unrefined",
    "HamiltonianSchurForm": "Schur form of the Hamiltonian alone (dgees)",
    "DenseProduct": "one (2n)x(2n) product (floor)",
}
STYLES = {
    "CareSchur": ("tab:blue", "o", "-"),
    "CareSchurNoCondition": ("tab:blue", "o", ":"),
    "CareSchurUnrefinedNoCondition": ("tab:cyan", "o", "-."),
    "CareSignFunction": ("tab:orange", "s", "-"),
    "CareSignFunctionNoCondition": ("tab:orange", "s", ":"),
    "CareDoubling": ("tab:green", "D", "-"),
    "SlicotSB02OD": ("tab:red", "^", "-"),
    "SciPyCare": ("tab:brown", "P", "-"),
    "SlicotSB02MD": ("tab:purple", "v", "-"),
    "SlicotMB03XD": ("tab:olive", "<", "-"),
    "HamiltonianSchurForm": ("black", "+", "--"),
    "DenseProduct": ("tab:gray", "x", "--"),
}
UNIT_SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def load(*paths):
    """{(method, scenario): [(elements, seconds, residual, failed), ...]} from benchmark
    JSON files (those that exist)."""
    series = {}
    for path in paths:
        if path.exists():
            with open(path, encoding="utf-8") as stream:
                add_entries(series, json.load(stream)["benchmarks"])
    for points in series.values():
        points.sort()
    return series


def add_entries(series, entries):
    for entry in entries:
        if entry.get("run_type", "iteration") != "iteration" or "elements" not in entry:
            continue
        method = entry["name"].split("/")[0]
        scenario = int(entry["name"].split("scenario:")[1].split("/")[0])
        # Process CPU time: robust to other load on a shared machine, unlike wall time;
        # every method runs its dense kernels in the same single-threaded OpenBLAS.
        seconds = entry["cpu_time"] * UNIT_SECONDS[entry["time_unit"]]
        # SLICOT and SciPy rows carry INFO; a failed solve (INFO != 0) has no residual.
        failed = entry.get("info", 0) != 0
        residual = float("nan") if failed else entry.get("relative_residual", float("nan"))
        series.setdefault((method, scenario), []).append(
            (int(entry["elements"]), seconds, residual, failed))


def plot(series, figures, quantity, name):
    scenarios = sorted({scenario for _, scenario in series})
    figure, axes = plt.subplots(1, len(scenarios), figsize=(6.2 * len(scenarios), 6.2),
                                squeeze=False)
    for axis, scenario in zip(axes[0], scenarios):
        for method in LABELS:
            points = series.get((method, scenario))
            if not points:
                continue
            if quantity == "residual" and method in ("DenseProduct", "HamiltonianSchurForm"):
                continue
            if (quantity == "residual" and method.endswith("NoCondition")
                    and "Unrefined" not in method):
                continue  # same solution as the method with the estimate
            color, marker, line = STYLES[method]
            solved = [p for p in points if not p[3]]
            x = [p[0] for p in solved]
            y = [p[1] if quantity == "time" else p[2] for p in solved]
            axis.plot(x, y, color=color, marker=marker, linestyle=line, label=LABELS[method])
            failures = [p for p in points if p[3]]
            if quantity == "residual" and failures:
                axis.plot([p[0] for p in failures], [1.0] * len(failures), color=color,
                          marker="X", linestyle="none", markersize=10,
                          label=LABELS[method] + ": failed (INFO ≠ 0), drawn at 1")
            timed_failures = [p for p in failures if p[1] == p[1]]  # not NaN
            if quantity == "time" and timed_failures:
                axis.plot([p[0] for p in timed_failures], [p[1] for p in timed_failures],
                          color=color, marker="X", linestyle="none", markersize=10,
                          label=LABELS[method] + ": failed (INFO ≠ 0) after this time")
        axis.set_xscale("log")
        axis.set_yscale("log")
        # Ticks at the element counts measured (a log axis labels only the decades).
        counts = sorted({p[0] for (_, sc), points in series.items() if sc == scenario
                         for p in points})
        axis.set_xticks(counts, [str(c) for c in counts])
        axis.xaxis.set_minor_locator(NullLocator())
        axis.set_xlabel("finite elements $N_e$ (states $4N_e - 4$)")
        if quantity == "time":
            axis.set_ylabel("CPU time per solve (s, one core)")
        else:
            axis.set_ylabel(r"relative residual $\|\mathcal{R}(P)\| / "
                            r"(\|Q\| + 2\|A^TP\| + \|PGP\|)$ (Frobenius)")
            axis.axhline(1e-14, color="black", linewidth=0.8, linestyle="--",
                         label="target $10^{-14}$")
        axis.set_title(SCENARIOS.get(scenario, f"scenario {scenario}"))
        axis.grid(True, which="both", alpha=0.3)
    # One legend for both panels, below them: inside, it would hide the curves.
    labels = {}
    for axis in axes[0]:
        for handle, label in zip(*axis.get_legend_handles_labels()):
            labels.setdefault(label, handle)
    figure.legend(labels.values(), labels.keys(), loc="lower center", ncol=3, fontsize=8,
                  frameon=False)
    # About 0.028 of the figure's height per legend row of 3 at 8 pt; "tight" keeps the
    # legend's widest labels inside the image.
    figure.tight_layout(rect=(0, 0.02 + 0.028 * ((len(labels) + 2) // 3), 1, 1))
    save(figure, figures, f"{name}_{quantity}", bbox_inches="tight")


def main(argv):
    if len(argv) not in (3, 4):
        sys.stderr.write("usage: care_benchmark.py DATA_DIR FIGURES_DIR [NAME]\n")
        return 2
    data, figures = pathlib.Path(argv[1]), pathlib.Path(argv[2])
    name = argv[3] if len(argv) == 4 else "care_benchmark"
    series = load(data / "care_benchmark.json", data / "scipy_care.json")
    figures.mkdir(parents=True, exist_ok=True)
    plot(series, figures, "time", name)
    plot(series, figures, "residual", name)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
