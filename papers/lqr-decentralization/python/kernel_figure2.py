#!/usr/bin/python3
"""The report's Figure 2 (the paper's feedback kernel, eq. 30) regenerated from Python alone:
the kernel study runs in the `beamlqr` module and its profiles go straight to the plot
script's own figure code, with no command line and no CSV in between.

Usage: /usr/bin/python3 kernel_figure2.py FIGURES_DIR
  (with the module on PYTHONPATH, e.g. PYTHONPATH=build/dev/python, or installed)
Writes FIGURES_DIR/kernel_figure2.{png,svg}, the figure `beamlqr kernel` + plots/kernel.py
write to papers/lqr-decentralization/figures/.
"""
import pathlib
import sys

import beamlqr

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent.parent / "plots"))
from kernel import save_figure2  # noqa: E402  (the plot script's figure, unchanged)


def profile_columns(profiles):
    """The columns kernel.py reads from profiles_x0_<x0>.csv: xi, <kernel>_N<ntr>, green."""
    columns = {"xi": profiles.points, "green": profiles.green}
    for truncation in profiles.truncations:
        for measurement in truncation.kernels:
            columns[f"{measurement.kernel}_N{truncation.truncation_order}"] = measurement.profile
    return columns


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: kernel_figure2.py FIGURES_DIR")
    spec = beamlqr.KernelStudySpec()  # the paper's Figure 2: N_tr = 5 .. 160, x0 = 0.1, 0.25, 0.5
    result = beamlqr.run_kernel_study(spec)
    save_figure2(spec.diagonal_points, [profile_columns(p) for p in result.profiles],
                 spec.truncation_orders, pathlib.Path(sys.argv[1]))
    print(f"kernel_figure2: {sys.argv[1]}/kernel_figure2.png and .svg")


if __name__ == "__main__":
    main()
