"""One row per CAREX v2.0 case, every solver side by side, and the targets checked.

Usage: /usr/bin/python3 benchmarks/carex_table.py PROBLEMS_DIR BENCH_JSON SCIPY_JSON OUT_DIR

Reads bench_carex's JSON (solve_care, SB02MD, SB02RD), scipy_carex.py's JSON and the case list
of the export (cases.txt), and writes OUT_DIR/carex_table.csv (per case and solver: verdict,
relative residual, forward error, error estimate, time in microseconds) and
OUT_DIR/carex_summary.json (solve_care's targets: false refusals, false successes, forward
error against the best peer, estimates below the true error, time against SB02MD for n >= 9),
both written to a temporary name and renamed into place.
"""
import csv
import json
import math
import pathlib
import statistics
import sys

SOLVERS = {"solve_care": "BM_SolveCare", "solve_care_nocond": "BM_SolveCareNoCondition",
           "sb02md": "BM_SlicotSB02MD", "sb02rd": "BM_SlicotSB02RD", "scipy": "BM_SciPyCare"}
PEERS = ("sb02md", "sb02rd", "scipy")
FIELDS = ("verdict", "relative_residual", "forward_error", "error_estimate",
          "closed_loop_max_real", "time_us")
# A peer is accurate on a case when its forward error is below sqrt(eps): the 10x rule of
# the targets is checked on those cases only.
ACCURATE = math.sqrt(2.0**-52)


def load(path):
    return {entry["name"]: entry for entry in json.loads(path.read_text("utf-8"))["benchmarks"]
            if entry.get("run_type", "iteration") == "iteration"}


def microseconds(entry):
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[entry.get("time_unit", "us")]
    return entry["real_time"] * scale


def rows(problems, entries):
    table = []
    for line in (problems / "cases.txt").read_text("utf-8").splitlines():
        index, name, states, stabilizable = line.split("\t")
        row = {"case": name, "states": int(states), "stabilizable": stabilizable == "1"}
        for solver, prefix in SOLVERS.items():
            entry = entries.get(f"{prefix}/{name}")
            if entry is None:
                raise SystemExit(f"carex_table.py: no {prefix}/{name} in the benchmark output")
            for field in FIELDS[:-1]:
                row[f"{solver}_{field}"] = entry[field]
            row[f"{solver}_time_us"] = microseconds(entry)
        table.append(row)
    return table


def known(value):
    return value is not None and value >= 0 and math.isfinite(value)


def peer_solved(row):
    """Whether a peer returned a solution with a stable closed loop on this case."""
    return any(row[f"{p}_verdict"] == 0 and row[f"{p}_closed_loop_max_real"] < 0
               for p in PEERS)


def summary(table):
    """solve_care against the targets. A refusal (NumericalError, no convergence) of a case
    with a stabilizing solution is false when a peer solved it; a Success is false when the
    case has no stabilizing solution, the closed loop is not stable, or the forward error
    exceeds solve_care's own estimate."""
    false_refusals, unsolved, false_successes, short_of_peer, understated, ratios = ([], [], [],
                                                                                     [], [], [])
    for row in table:
        verdict, error = row["solve_care_verdict"], row["solve_care_forward_error"]
        estimate = row["solve_care_error_estimate"]
        if row["stabilizable"] and verdict >= 2:
            (false_refusals if peer_solved(row) else unsolved).append(row["case"])
        if verdict == 0 and (not row["stabilizable"] or row["solve_care_closed_loop_max_real"] >= 0
                             or (known(error) and known(estimate) and error > estimate)):
            false_successes.append(row["case"])
        peers = [row[f"{p}_forward_error"] for p in PEERS
                 if row[f"{p}_verdict"] == 0 and known(row[f"{p}_forward_error"])]
        best = min(peers) if peers else None
        if best is not None and best <= ACCURATE and verdict <= 1 and known(error):
            if error > 10 * max(best, 2.0**-53):
                short_of_peer.append({"case": row["case"], "forward_error": error,
                                      "best_peer": best})
        if verdict <= 1 and known(error) and known(estimate) and error > estimate:
            understated.append({"case": row["case"], "forward_error": error,
                                "estimate": estimate})
        if row["states"] >= 9 and row["sb02md_verdict"] == 0:
            ratios.append({"case": row["case"],
                           "ratio": row["solve_care_time_us"] / row["sb02md_time_us"],
                           "ratio_nocond": row["solve_care_nocond_time_us"] /
                           row["sb02md_time_us"]})
    return {"cases": len(table), "false_refusals": false_refusals,
            "refused_by_every_solver": unsolved,
            "false_successes": false_successes, "short_of_best_peer": short_of_peer,
            "estimate_below_error": understated,
            "time_ratio_sb02md": {
                "cases": len(ratios),
                "median": statistics.median(r["ratio"] for r in ratios) if ratios else None,
                "max": max((r["ratio"] for r in ratios), default=None),
                "median_nocond": statistics.median(r["ratio_nocond"] for r in ratios)
                if ratios else None,
                "above_1.5": [r for r in ratios if r["ratio"] > 1.5]}}


def write_atomically(path, text):
    temporary = path.with_name(path.name + ".tmp")
    temporary.write_text(text, encoding="utf-8")
    temporary.replace(path)


def main(argv):
    if len(argv) != 5:
        sys.stderr.write("usage: carex_table.py PROBLEMS_DIR BENCH_JSON SCIPY_JSON OUT_DIR\n")
        return 2
    problems, bench, scipy_json, out = (pathlib.Path(a) for a in argv[1:])
    entries = load(bench) | load(scipy_json)
    table = rows(problems, entries)
    columns = ["case", "states"] + [f"{s}_{f}" for s in SOLVERS for f in FIELDS]
    lines = [",".join(columns)]
    for row in table:
        lines.append(",".join(str(row[c]) if not isinstance(row[c], float) else repr(row[c])
                              for c in columns))
    write_atomically(out / "carex_table.csv", "\n".join(lines) + "\n")
    write_atomically(out / "carex_summary.json", json.dumps(summary(table), indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
