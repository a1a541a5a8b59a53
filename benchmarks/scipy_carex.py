"""SciPy's solve_continuous_are on the CAREX v2.0 matrices that bench_carex exports.

Usage: /usr/bin/python3 benchmarks/scipy_carex.py PROBLEMS_DIR OUT_JSON [--min-time S]

PROBLEMS_DIR is `bench_carex --export-problems=PROBLEMS_DIR`: cases.txt (index, name,
states, has_stabilizing_solution) and <index>_{A,B,Q,R}.npy, with <index>_X.npy where the
benchmark has a reference solution. Each case is solved for at least --min-time seconds
(default 0.05, and at least once); OUT_JSON gets Google-Benchmark-shaped entries
BM_SciPyCare/<name> with bench_carex's counters (verdict 0 returned with a stable closed
loop, 1 returned but not stabilizing, 3 refused; relative_residual, forward_error,
closed_loop_max_real; -1 where not available), times in microseconds.
"""
import argparse
import json
import pathlib
import sys
import time

import numpy as np
import scipy
import scipy.linalg

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from scipy_care import relative_residual, run  # noqa: E402  (same folder)


def read_cases(problems):
    cases = []
    for line in (problems / "cases.txt").read_text(encoding="utf-8").splitlines():
        index, name, states, stabilizable = line.split("\t")
        cases.append((int(index), name, int(states), stabilizable == "1"))
    return cases


def solve(problems, index, min_time):
    A, B, Q, R = (np.load(problems / f"{index}_{name}.npy") for name in "ABQR")
    reference_path = problems / f"{index}_X.npy"
    reference = np.load(reference_path) if reference_path.exists() else None
    counters = {"states": A.shape[0], "verdict": 3.0, "relative_residual": -1.0,
                "forward_error": -1.0, "error_estimate": -1.0, "closed_loop_max_real": -1.0}
    try:
        runs, wall, cpu, X = run(A, B, Q, R, min_time)
    except (np.linalg.LinAlgError, ValueError) as error:
        return counters | {"iterations": 0, "real_time": float("nan"),
                           "cpu_time": float("nan"), "error": str(error)}
    X = (X + X.T) / 2
    G = B @ np.linalg.solve(R, B.T)
    max_real = float(np.linalg.eigvals(A - G @ X).real.max())
    counters.update(verdict=0.0 if max_real < 0 else 1.0, closed_loop_max_real=max_real,
                    relative_residual=relative_residual(A, B, Q, R, X))
    if reference is not None:
        counters["forward_error"] = float(np.linalg.norm(X - reference) /
                                          np.linalg.norm(reference))
    return counters | {"iterations": runs, "real_time": wall * 1e6, "cpu_time": cpu * 1e6}


def main(argv):
    parser = argparse.ArgumentParser(prog="scipy_carex.py")
    parser.add_argument("problems", type=pathlib.Path)
    parser.add_argument("out", type=pathlib.Path)
    parser.add_argument("--min-time", type=float, default=0.05)
    arguments = parser.parse_args(argv[1:])
    if not (arguments.problems / "cases.txt").exists():
        sys.stderr.write(f"scipy_carex.py: no cases.txt in {arguments.problems}\n")
        return 2
    entries = []
    for index, name, _, _ in read_cases(arguments.problems):
        entry = {"name": f"BM_SciPyCare/{name}", "run_type": "iteration", "time_unit": "us"}
        entry.update(solve(arguments.problems, index, arguments.min_time))
        entries.append(entry)
    report = {"context": {"scipy": scipy.__version__, "numpy": np.__version__,
                          "date": time.strftime("%Y-%m-%dT%H:%M:%S%z")},
              "benchmarks": entries}
    temporary = arguments.out.with_name(arguments.out.name + ".tmp")
    temporary.write_text(json.dumps(report, indent=1), encoding="utf-8")
    temporary.replace(arguments.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
