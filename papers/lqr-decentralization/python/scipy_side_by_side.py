#!/usr/bin/python3
"""beamlqr.solve_care and scipy.linalg.solve_continuous_are side by side from Python, on the
paper's LQR problems of the finite element beam (all modes, modal coordinates).

Usage: /usr/bin/python3 scipy_side_by_side.py OUT_DIR [--elements 10,20,50,100,200]
                                               [--min-time S]
Writes OUT_DIR/scipy_side_by_side.csv and OUT_DIR/scipy_side_by_side.md (the table of the
README's Python section and benchmarks/python/README.md) and prints the table.

Each solver is timed on the same NumPy arrays, repeated until --min-time seconds (default
0.5, at least once), as process CPU time per solve with every BLAS call on one thread
(OPENBLAS_NUM_THREADS=1, set before NumPy loads), so that the time is that of one core. The
relative residual of both is CareResult's (beamlqr.care_relative_residual), for SciPy's P
symmetrized. A SciPy failure is a result ("failed"), as in benchmarks/scipy_care.py.
"""
import argparse
import csv
import os
import pathlib
import platform
import sys
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
import numpy as np  # noqa: E402
import scipy  # noqa: E402
import scipy.linalg  # noqa: E402

import beamlqr  # noqa: E402


def timed(solve, min_time):
    """(CPU seconds per call, last value) of solve(), repeated for at least min_time."""
    runs, cpu, value = 0, 0.0, None
    while runs == 0 or cpu < min_time:
        start = time.process_time()
        value = solve()
        cpu += time.process_time() - start
        runs += 1
    return cpu / runs, value


def measure(scenario, elements, min_time):
    # The table's "distributed" rows are the paper's nodal loads (Section 3.4.1).
    layout = "nodal" if scenario == "distributed" else scenario
    p = beamlqr.make_lqr_problem(layout, beamlqr.BeamParameters(elements=elements))
    ours_seconds, ours = timed(lambda: beamlqr.solve_care(p.A, p.B, p.Q, p.R), min_time)
    row = {"scenario": scenario, "elements": elements, "states": p.A.shape[0],
           "beamlqr_seconds": ours_seconds, "beamlqr_residual": ours.relative_residual,
           "beamlqr_info": ours.info}
    try:
        scipy_seconds, P = timed(lambda: scipy.linalg.solve_continuous_are(p.A, p.B, p.Q, p.R),
                                 min_time)
        row.update(scipy_seconds=scipy_seconds, scipy_error="",
                   scipy_residual=beamlqr.care_relative_residual(p.A, p.B, p.Q, p.R,
                                                                 (P + P.T) / 2))
    except (np.linalg.LinAlgError, ValueError) as error:
        row.update(scipy_seconds=float("nan"), scipy_residual=float("nan"),
                   scipy_error=str(error).splitlines()[0])
    return row


def markdown(rows):
    lines = ["| scenario | elements | states | beamlqr time | beamlqr residual | SciPy time | "
             "SciPy residual | SciPy ÷ beamlqr |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        failed = bool(r["scipy_error"])
        lines.append(
            f"| {r['scenario']} | {r['elements']} | {r['states']} | "
            f"{r['beamlqr_seconds'] * 1e3:.3g} ms | {r['beamlqr_residual']:.1e} | "
            + ("failed | – | – |" if failed else
               f"{r['scipy_seconds'] * 1e3:.3g} ms | {r['scipy_residual']:.1e} | "
               f"{r['scipy_seconds'] / r['beamlqr_seconds']:.3g}× |"))
    return "\n".join(lines)


def main(argv):
    parser = argparse.ArgumentParser(prog="scipy_side_by_side.py")
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--elements", default="10,20,50,100,200",
                        type=lambda text: [int(e) for e in text.split(",")])
    parser.add_argument("--min-time", type=float, default=0.5)
    arguments = parser.parse_args(argv[1:])
    rows = []
    for scenario in ("distributed", "point"):
        for elements in arguments.elements:
            rows.append(measure(scenario, elements, arguments.min_time))
            print(f"scipy_side_by_side: {scenario} {elements} elements done", flush=True)
    arguments.out.mkdir(parents=True, exist_ok=True)
    with open(arguments.out / "scipy_side_by_side.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    context = (f"beamlqr {beamlqr.__version__}, SciPy {scipy.__version__}, NumPy "
               f"{np.__version__}, Python {platform.python_version()}; {os.cpu_count()} CPUs, "
               f"load average {', '.join(f'{v:.2f}' for v in os.getloadavg())} at the end; "
               f"CPU time per solve, OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']} "
               f"({time.strftime('%Y-%m-%dT%H:%M:%S%z')}).")
    failures = [f"- SciPy, {r['scenario']} {r['elements']}: {r['scipy_error']}"
                for r in rows if r["scipy_error"]]
    text = "\n".join([markdown(rows), "", context] + ([""] + failures if failures else []))
    (arguments.out / "scipy_side_by_side.md").write_text(text + "\n", encoding="utf-8")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
