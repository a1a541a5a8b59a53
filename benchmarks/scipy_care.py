"""SciPy's solve_continuous_are on the matrices bench_care exports, timed like bench_care.

Usage: /usr/bin/python3 benchmarks/scipy_care.py PROBLEMS_DIR OUT_JSON [--min-time S]
                                                  [--elements 5,10,20,50]

PROBLEMS_DIR holds <scenario>_<elements>_{A,B,Q,R}.npy from
`bench_care --export-problems=PROBLEMS_DIR`. Each problem (all of them, or those with the
listed element counts) is solved repeatedly for at least --min-time seconds (default 0.5,
and at least once); OUT_JSON gets Google-Benchmark-shaped
entries named SciPyCare/elements:E/scenario:S with the mean real and process CPU time per
solve, states, elements and the relative residual of CareResult (beamlqr/control/care.hpp),
so that plots/care_benchmark.py and the report read them beside bench_care's rows.
scipy.linalg.solve_continuous_are (SciPy 1.10) solves the extended pencil by QZ with
balancing (Arnold & Laub 1984), as SLICOT SB02OD does. Runs under Debian's /usr/bin/python3
(python3-scipy); scripts/bench-care sets OPENBLAS_NUM_THREADS=1 for both binaries.
"""
import argparse
import json
import pathlib
import re
import sys
import time

import numpy as np
import scipy
import scipy.linalg


def relative_residual(A, B, Q, R, P):
    """||A^T P + P A - P G P + Q||_F / (||Q||_F + 2||A^T P||_F + ||P G P||_F), G = B R^-1 B^T,
    with G formed through the Cholesky factor of R as in care_relative_residual."""
    L = np.linalg.cholesky(R)
    Bt = scipy.linalg.solve_triangular(L, B.T, lower=True)
    AtP = A.T @ P
    BtP = Bt @ P
    PGP = BtP.T @ BtP
    residual = AtP + AtP.T - PGP + Q
    scale = np.linalg.norm(Q) + 2 * np.linalg.norm(AtP) + np.linalg.norm(PGP)
    return float(np.linalg.norm(residual) / (scale if scale > 0 else 1.0))


def run(A, B, Q, R, min_time):
    runs, wall, cpu, P = 0, 0.0, 0.0, None
    while runs == 0 or wall < min_time:
        wall0, cpu0 = time.perf_counter(), time.process_time()
        P = scipy.linalg.solve_continuous_are(A, B, Q, R)
        wall += time.perf_counter() - wall0
        cpu += time.process_time() - cpu0
        runs += 1
    return runs, wall / runs, cpu / runs, P


def main(argv):
    parser = argparse.ArgumentParser(prog="scipy_care.py")
    parser.add_argument("problems", type=pathlib.Path)
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--min-time", type=float, default=0.5)
    parser.add_argument("--elements", type=lambda text: {int(e) for e in text.split(",")})
    arguments = parser.parse_args(argv[1:])
    problems, out, min_time = arguments.problems, arguments.out, arguments.min_time
    pattern = re.compile(r"(\d+)_(\d+)_A\.npy$")
    keys = sorted((int(m.group(1)), int(m.group(2)))
                  for m in (pattern.match(p.name) for p in problems.glob("*_A.npy")) if m)
    if arguments.elements:
        keys = [key for key in keys if key[1] in arguments.elements]
    if not keys:
        sys.stderr.write(f"scipy_care.py: no <scenario>_<elements>_A.npy to run in {problems}\n")
        return 2
    entries = []
    for scenario, elements in keys:
        stem = problems / f"{scenario}_{elements}_"
        A, B, Q, R = (np.load(f"{stem}{name}.npy") for name in "ABQR")
        entry = {"name": f"SciPyCare/elements:{elements}/scenario:{scenario}",
                 "run_type": "iteration", "time_unit": "ms",
                 "states": A.shape[0], "elements": elements}
        try:
            runs, wall, cpu, P = run(A, B, Q, R, min_time)
            entry.update(iterations=runs, real_time=wall * 1e3, cpu_time=cpu * 1e3,
                         relative_residual=relative_residual(A, B, Q, R, (P + P.T) / 2),
                         info=0)
        except (np.linalg.LinAlgError, ValueError) as error:
            # A failed solve is a result, as SLICOT's INFO != 0 is in bench_care.
            entry.update(iterations=0, real_time=float("nan"), cpu_time=float("nan"),
                         relative_residual=float("nan"), info=1, error=str(error))
        entries.append(entry)
        print(f"scipy_care: {entry['name']}: {entry['real_time']:.1f} ms, relative residual "
              f"{entry['relative_residual']:.2e}", flush=True)
    report = {"context": {"scipy": scipy.__version__, "numpy": np.__version__,
                          "date": time.strftime("%Y-%m-%dT%H:%M:%S%z")},
              "benchmarks": entries}
    temporary = out.with_name(out.name + ".tmp")
    temporary.write_text(json.dumps(report, indent=1), encoding="utf-8")
    temporary.replace(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
