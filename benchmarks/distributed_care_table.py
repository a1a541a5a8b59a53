"""The distributed Riccati benchmark in one summary: bench_distributed_care's records of the
1- and 2-process runs side by side, with the difference of their P (the .npy files of
--matrices); the report's distributed_care_table renders it.

    distributed_care_table.py DATA_DIR MATRICES_DIR

Reads DATA_DIR/distributed_care_np{1,2}.json, writes DATA_DIR/distributed_care_summary.json.
"""
import json
import pathlib
import sys

import numpy


def main(data_dir: str, matrices_dir: str) -> None:
    data = pathlib.Path(data_dir)
    matrices = pathlib.Path(matrices_dir)
    runs = {}
    header = {}
    for processes in (1, 2):
        record = json.loads((data / f"distributed_care_np{processes}.json").read_text())
        header[processes] = record
        for run in record["runs"]:
            runs.setdefault(run["elements"], {})[processes] = run
    rows = []
    for elements in sorted(runs):
        one, two = runs[elements].get(1), runs[elements].get(2)
        if one is None or two is None:
            continue
        p1 = numpy.load(matrices / f"P_{elements}_np1.npy")
        p2 = numpy.load(matrices / f"P_{elements}_np2.npy")
        difference = float(numpy.linalg.norm(p2 - p1) / numpy.linalg.norm(p1))
        rows.append({"elements": elements, "states": one["states"], "np1": one, "np2": two,
                     "difference_np2_np1": difference})
    summary = {"gemm_gflops_per_core": header[1].get("gemm_gflops_per_core"),
               "block": header[1]["block"], "rows": rows}
    (data / "distributed_care_summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    for row in rows:
        print(f"{row['elements']} elements: {row['np1']['distributed_seconds']:.3g} s on 1 "
              f"process, {row['np2']['distributed_seconds']:.3g} s on 2, "
              f"||P2 - P1|| / ||P1|| = {row['difference_np2_np1']:.2g}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: distributed_care_table.py DATA_DIR MATRICES_DIR")
    main(sys.argv[1], sys.argv[2])
