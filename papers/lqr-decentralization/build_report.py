#!/usr/bin/python3
"""Builds the report README.md from report.md.in and the studies' outputs.

Usage: /usr/bin/python3 build_report.py DATA_DIR REPORT_TEMPLATE OUTPUT_MD

Every number in a table comes from a study's summary.json or CSV under DATA_DIR (written by
scripts/run-studies); a placeholder {{name}} in the template is replaced by the table that
generator `name` makes. An unknown placeholder or a missing input stops the build, and the
output is written to a temporary name and renamed into place.
"""
import csv
import json
import math
import os
import pathlib
import re
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "plots"))
from damping_label import damping_label  # noqa: E402

DATA = None


def summary(study):
    with open(DATA / study / "summary.json") as handle:
        return json.load(handle)


def rows(study, name):
    with open(DATA / study / name, newline="") as handle:
        return list(csv.DictReader(handle))


def fmt(value, digits=4):
    """Compact scientific/decimal text for a table cell."""
    if isinstance(value, str):
        value = float(value)
    if value == 0:
        return "0"
    magnitude = abs(value)
    if 1e-3 <= magnitude < 1e5:
        return f"{value:.{digits}g}"
    mantissa, exponent = f"{value:.{digits - 1}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def table(header, body):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cells) + " |" for cells in body]
    return "\n".join(lines)


# ---------------------------------------------------------------- kernel (paper Section 2)
def kernel_table(study="kernel", x0=0.5):
    entries = [k for k in summary(study)["kernels"] if abs(k["x0"] - x0) < 1e-12]
    body = []
    for k in entries:
        paper = k["metrics"]["paper"]
        body.append([str(k["ntr"]), fmt(k["peak_paper"], 6), fmt(k["peak_velocity"], 6),
                     fmt(abs(k["peak_paper"] - k["peak_velocity"]) / k["peak_velocity"], 2),
                     fmt(k["fwhm"]), fmt(k["fwhm"] * k["ntr"], 3),
                     fmt(k["mass_fraction_005"], 3), fmt(k["side_lobe_ratio"], 3),
                     fmt(k["far_ratio_005"], 3), fmt(paper["regular_max"], 3),
                     fmt(k["peak_position"], 3), fmt(k["position_green_distance"], 2)])
    return table(["N_tr", "peak, paper", "peak K_v", "paper vs K_v", "FWHM", "FWHM·N_tr",
                  "mass within 0.05", "1st side lobe / peak", "far tail / peak",
                  "max K_reg", "K_p(x₀, x₀)", "max ∣K_p − G/2∣"], body)


def kernel_table_x0(x0_text):
    return kernel_table("kernel", float(x0_text))


def kernel_energy_table():
    entries = [k for k in summary("kernel-energy")["kernels"] if abs(k["x0"] - 0.5) < 1e-12]
    body = []
    for k in entries:
        m = k["metrics"]
        body.append([str(k["ntr"]), fmt(k["peak_paper"], 6), fmt(k["peak_velocity"], 6),
                     fmt(k["peak_velocity"] / k["peak_paper"], 5), fmt(k["peak_position"], 5),
                     fmt(m["velocity"]["delta_weight"], 5), fmt(m["position"]["delta_weight"], 5)])
    return table(["N_tr", "peak, paper", "peak K_v", "K_v / paper", "K_p(x₀, x₀)",
                  "δ weight of K_v", "δ weight of K_p"], body)


# ---------------------------------------------------------------- fem (paper Sections 3.1-3.2)
def fem_frequency_table():
    freq = rows("fem", "frequencies.csv")
    picks = [r for r in freq if int(r["mode"]) in (1, 2, 3, 4, 5, 10, 20, 50, len(freq))]
    return table(["mode", "ω FEM (rad/s)", "ω analytic (rad/s)", "relative error"],
                 [[r["mode"], fmt(r["omega_fem"], 9), fmt(r["omega_analytic"], 9),
                   fmt(r["relative_error"], 3)] for r in picks])


def fem_validation_table():
    s = summary("fem")
    orders = s["convergence_order"]
    mac = s["mac"]
    return table(["quantity", "value"], [
        ["elements", str(s["elements"])],
        ["fitted convergence order, modes 1–5",
         ", ".join(fmt(o, 5) for o in orders[:5])],
        ["meshes in the convergence study", ", ".join(str(e) for e in s["convergence_elements"])],
        ["lowest MAC, first 10 modes", "1 − " + fmt(1 - min(mac[:10]), 2)],
    ])


# ---------------------------------------------------------------- control studies (Sec. 3.4)
LQR_RUNS = (("distributed", "LQR, distributed (3.4.1)"),
            ("distributed-unit-max", "LQR, distributed, unit-max modes"),
            ("point", "LQR, point forces (3.4.2)"),
            ("collocated", "collocated velocity feedback (3.4.3)"))


def lqr_performance_table():
    body = []
    for run, label in LQR_RUNS:
        s = summary(f"lqr/{run}")
        are = s.get("are", {})
        settling = s.get("settling_time_s")
        body.append([label, fmt(s["J"], 4), "–" if settling is None else fmt(settling, 3),
                     fmt(s["closed_loop_max_real"], 4), fmt(s["slowest_mode_damping"], 2),
                     fmt(s["peak_control_effort"], 3),
                     fmt(are["relative_residual"], 2) if are else "–"])
    open_loop = summary("lqr/distributed")["open_loop"]
    body.append(["open loop", "–", "not within the horizon" if open_loop["settling_time_s"] is None
                 else fmt(open_loop["settling_time_s"], 3),
                 fmt(open_loop["closed_loop_max_real"], 3), "5e-5", "0", "–"])
    return table(["controller", "J", "1% energy settling (s)", "max Re λ (1/s)",
                  "slowest-mode damping", "peak effort (N, N·m)", "CARE residual"], body)


def collocated_table():
    s = summary("lqr/collocated")
    best = s.get("best_scale")
    best_scale = best["scale"] if isinstance(best, dict) else best
    best_ratio = s.get("best_J_ratio_to_lqr", best.get("J_ratio_to_lqr") if isinstance(best, dict) else None)
    rows_ = [["inherited gains g_i (N·s/m)", ", ".join(fmt(g, 4) for g in s["gains"])],
             ["J_collocated / J_LQR", fmt(s["J_ratio_to_lqr"], 4)]]
    if best_scale is not None:
        rows_.append(["best single scale s of g", fmt(best_scale, 4)])
    if best_ratio is not None:
        rows_.append(["J(s·g) / J_LQR at the best s", fmt(best_ratio, 4)])
    return table(["quantity", "value"], rows_)


def saturation_table():
    """The point-force LQR with and without actuator saturation (GSL rk8pd)."""
    run = summary("lqr/point-saturated")
    saturated = run["saturation"]
    return table(["actuators", "peak force (N)", "1% energy settling (s)"],
                 [["linear", fmt(run["peak_control_effort"], 3), fmt(run["settling_time_s"], 3)],
                  [f"saturated at ±{fmt(saturated['limit'], 3)} N",
                   fmt(saturated["peak_control_effort"], 3),
                   fmt(saturated["settling_time_s"], 3)
                   if saturated["settling_time_s"] is not None else "not reached"]])


def band_tradeoff_table():
    # Labelled with the weights that produced them: the paper's modal Q = diag(I, q I), R = r I.
    runs = [("distributed", "nodal loads, paper's q = r = 0.01"),
            ("distributed-unit-max", "same, unit-max modes"),
            ("point", "point forces, paper's q = r = 0.1")]
    columns = {}
    widths = []
    for run, label in runs:
        for entry in summary(f"lqr/{run}")["band_tradeoff"]:
            k = entry["half_width"]
            if k not in widths:
                widths.append(k)
            ratio = entry["J_ratio_to_lqr"]
            columns[(label, k)] = (fmt(ratio, 4) if entry["stabilizing"] and ratio is not None
                                   else f"unstable (max Re λ = {fmt(entry['closed_loop_max_real'], 3)})")
    return table(["band half-width k (nodes)"] + [label for _, label in runs],
                 [[str(k)] + [columns.get((label, k), "–") for _, label in runs]
                  for k in sorted(widths)])


def band_split_table(run="distributed"):
    """Max Re of the closed-loop poles when both nodal gain blocks, only the displacement
    gains F_1 or only the velocity gains F_2 are truncated to half-width k."""
    rows_ = [[str(e["half_width"]), fmt(e["closed_loop_max_real"], 3),
              fmt(e["displacement_banded_max_real"], 3), fmt(e["velocity_banded_max_real"], 3)]
             for e in sorted(summary(f"lqr/{run}")["band_tradeoff"], key=lambda e: e["half_width"])]
    return table(["k (nodes)", "max Re λ, both banded (1/s)", "only F₁ banded",
                  "only F₂ banded"], rows_)


# ---------------------------------------------------------------- locality for every cost
CASE_LABELS = {"paper/nodal": "paper's weights, nodal loads",
               "paper/point": "paper's weights, 3 point forces",
               "l2/nodal": "consistent L2, nodal loads", "l2/field": "consistent L2, control field",
               "energy/nodal": "consistent energy, nodal loads",
               "energy/field": "consistent energy, control field"}


def band_cell(entry, key="J_ratio_to_lqr", pole="closed_loop_max_real"):
    ratio = entry[key]
    if ratio is None or not math.isfinite(float(ratio)):
        return f"unstable ({fmt(float(entry[pole]), 2)})" if pole else "unstable"
    return fmt(float(ratio), 4)


def locality_table():
    """Per cost, layout and mesh: how symmetric and how wide the LQR gain is, where banding
    stops destabilizing, and what the fully decentralized law u = -c w_t costs."""
    gains = rows("locality", "locality_gains.csv")
    bands = rows("locality", "locality_bands.csv")
    widths = sorted({int(float(b["half_width_nodes"])) for b in bands})
    shown = [k for k in widths if k in (0, 1, 2, 4, 8)]
    body = []
    for g in gains:
        mine = {int(float(b["half_width_nodes"])): b for b in bands
                if b["case"] == g["case"] and b["elements"] == g["elements"]}
        unstable = [k for k in widths if mine[k]["stabilizing"] != "1"]
        asym = float(g["f_1_asymmetry"])
        body.append([CASE_LABELS.get(g["case"], g["case"]), str(int(float(g["elements"]))),
                     fmt(asym, 2) if math.isfinite(asym) else "–",
                     fmt(float(g["f_1z_bandwidth_99_m"]), 3), fmt(float(g["f_2z_bandwidth_99_m"]), 3),
                     ", ".join(str(k) for k in unstable) if unstable else "none"]
                    + [("unstable" if mine[k]["stabilizing"] != "1"
                        else fmt(float(mine[k]["J_ratio_to_lqr"]), 4)) for k in shown]
                    + [fmt(float(g["decentralized_J_ratio"]), 4)])
    return table(["cost, actuators", "N_e", "‖F₁−F₁ᵀ‖/‖F₁‖", "99 % width of f_1z (m)",
                  "99 % width of f_2z (m)", "unstable bands k"]
                 + [f"J/J_LQR, k = {k}" for k in shown] + ["u = −c w_t: J/J_LQR"], body)


def locality_speed_table():
    """Per cost, layout and mesh: the slowest decay rate, 1 % settling time and peak effort of
    the LQR and of u = -c w_t (exact responses from the paper's x0 over 10 s)."""
    body = []
    for g in rows("locality", "locality_gains.csv"):
        def cell(prefix):
            settling = float(g[f"{prefix}_settling_time_s"])
            return [fmt(float(g[f"{prefix}_decay_rate"]), 4),
                    fmt(settling, 3) if math.isfinite(settling) else "> 10",
                    fmt(float(g[f"{prefix}_peak_control_effort"]), 3)]
        body.append([CASE_LABELS.get(g["case"], g["case"]), str(int(float(g["elements"])))]
                    + cell("lqr") + cell("decentralized"))
    return table(["cost, actuators", "N_e", "LQR: slowest decay (s⁻¹)", "LQR: 1 % settling (s)",
                  "LQR: peak |u_i|", "u = −c w_t: slowest decay (s⁻¹)",
                  "u = −c w_t: 1 % settling (s)", "u = −c w_t: peak |u_i|"], body)


def law_speed_table(argument="none"):
    """The LQR beside the best u = -d w_t at a few Lambda of the sweep, paper's x0, FEM mesh."""
    wanted = [1.0, 10 ** 0.5, 10.0, 10 ** 1.5, 100.0]
    body = []
    for p in rows("law", "law_points.csv"):
        lam = float(p["lambda"])
        if (p["damping"] != argument or p["initial_states"] != "equal-amplitude"
                or not any(abs(lam / w - 1) < 1e-9 for w in wanted)):
            continue
        body.append([LAW_COSTS[p["cost"]], fmt(lam, 3), fmt(float(p["fem_damping_excess"]), 2),
                     f"{fmt(float(p['optimal_decay_rate']), 3)} / {fmt(float(p['damping_decay_rate']), 3)}",
                     f"{fmt(float(p['optimal_settling_time_s']), 3)} / {fmt(float(p['damping_settling_time_s']), 3)}",
                     f"{fmt(float(p['optimal_peak_effort']), 3)} / {fmt(float(p['damping_peak_effort']), 3)}"])
    return table(["cost", "Λ", "u = −d w_t: J/J* − 1", "slowest decay LQR / −d w_t (s⁻¹)",
                  "1 % energy settling LQR / −d w_t (s)", "peak RMS effort LQR / −d w_t (m/s²)"],
                 body)


def locality_damping_table():
    """The k = 0 band and u = -c w_t of the consistent costs with Table 1's modal ratio and with
    no damping (`locality --damping none`), on every mesh."""
    damped = rows("locality", "locality_bands.csv")
    undamped = rows("locality-undamped", "locality_bands.csv")
    damped_gains = rows("locality", "locality_gains.csv")
    undamped_gains = rows("locality-undamped", "locality_gains.csv")

    def band0(table, case, elements):
        for b in table:
            if b["case"] == case and b["elements"] == elements and float(b["half_width_nodes"]) == 0:
                return band_cell(b)
        return "–"

    def decentralized(table, case, elements):
        for g in table:
            if g["case"] == case and g["elements"] == elements:
                return fmt(float(g["decentralized_J_ratio"]), 5)
        return "–"

    body = []
    for g in damped_gains:
        case, elements = g["case"], g["elements"]
        if case.startswith("paper"):
            continue
        body.append([CASE_LABELS.get(case, case), str(int(float(elements))),
                     band0(damped, case, elements), band0(undamped, case, elements),
                     decentralized(damped_gains, case, elements),
                     decentralized(undamped_gains, case, elements)])
    return table(["cost, actuators", "N_e", "k = 0 band, ζ = 5·10⁻⁵", "k = 0 band, no damping",
                  "u = −c w_t, ζ = 5·10⁻⁵", "u = −c w_t, no damping"], body)


def section_decentralized_excess():
    """The range of J/J_LQR - 1 of u = -c w_t over the consistent costs and every mesh, in %."""
    excess = [100 * (float(g["decentralized_J_ratio"]) - 1)
              for g in rows("locality", "locality_gains.csv") if not g["case"].startswith("paper")]
    return f"{fmt(min(excess), 2)}–{fmt(max(excess), 2)} %"


def locality_split_table(elements_text="50"):
    """J/J_LQR with only the displacement gains F_1 or only the velocity gains F_2 banded."""
    bands = [b for b in rows("locality", "locality_bands.csv")
             if int(float(b["elements"])) == int(elements_text)]
    body = []
    for b in bands:
        k = int(float(b["half_width_nodes"]))
        if k not in (0, 1, 2, 4):
            continue
        cell = {}
        for key, pole in (("J_ratio_to_lqr", "closed_loop_max_real"),
                          ("displacement_banded_J_ratio", "displacement_banded_max_real"),
                          ("velocity_banded_J_ratio", "velocity_banded_max_real")):
            value = float(b[key])
            cell[key] = (fmt(value, 4) if math.isfinite(value)
                         else f"unstable ({fmt(float(b[pole]), 2)})")
        body.append([CASE_LABELS.get(b["case"], b["case"]), str(k), cell["J_ratio_to_lqr"],
                     cell["displacement_banded_J_ratio"], cell["velocity_banded_J_ratio"]])
    return table(["cost, actuators", "k (nodes)", "both banded", "only F₁ banded",
                  "only F₂ banded"], body)


# ---------------------------------------------------------------- the locality law
LAW_COSTS = {"l2": "L²", "energy": "energy"}
LAW_STATES = {"equal-amplitude": "paper's x₀", "equal-energy": "trace(P X₀)"}


def law_number(text, digits=3):
    value = float(text) if text not in (None, "") else math.nan
    return fmt(value, digits) if math.isfinite(value) else "–"


def law_window(row, source):
    """'Λ < upper' or 'lower < Λ < upper' from a thresholds row; '–' bounds not crossed."""
    lower, upper = row[f"{source}_lower"], row[f"{source}_upper"]
    lo = float(lower) if lower not in ("", "nan") else math.nan
    hi = float(upper) if upper not in ("", "nan") else math.nan
    if math.isnan(hi) and math.isnan(lo):
        return "whole sweep" if source else "–"
    text = f"{fmt(lo, 3)} < Λ" if math.isfinite(lo) else "Λ"
    return text + (f" < {fmt(hi, 4)}" if math.isfinite(hi) else " (to 100)")


def law_threshold_table(threshold_text="0.01"):
    """Per cost, damping model and initial states: the window of Lambda where u = -d w_t (and
    u = -(k w + d w_t)) stays within the threshold of J*, FEM, analytic and infinite beam."""
    threshold = float(threshold_text)
    found = [r for r in rows("law", "law_thresholds.csv")
             if abs(float(r["threshold"]) - threshold) < 1e-12]
    points = rows("law", "law_points.csv")
    body = []
    keys = list(dict.fromkeys((r["cost"], r["damping"], r["initial_states"]) for r in found))
    for cost, damping, states in keys:
        mine = {r["law"]: r for r in found if (r["cost"], r["damping"], r["initial_states"])
                == (cost, damping, states)}
        excess = [float(p["fem_damping_excess"]) for p in points
                  if (p["cost"], p["damping"], p["initial_states"]) == (cost, damping, states)]
        never = all(e > threshold for e in excess)
        cell = (lambda law, source: "never" if never and law == "damping"
                else law_window(mine[law], source))
        body.append([LAW_COSTS[cost], damping_label(damping), LAW_STATES[states],
                     cell("damping", "fem"), cell("damping", "analytic"),
                     cell("damping", "infinite"), cell("stiffness-damping", "fem")])
    return table(["cost", "damping", "J over", f"u = −d w_t within {fmt(100 * threshold, 2)} %: FEM",
                  "analytic modes", "infinite beam", "u = −(k w + d w_t): FEM"], body)


def law_matched_table():
    """Every cost x damping model at the control weight whose LQR decays at the target rate."""
    body = []
    for m in rows("law", "law_matched.csv"):
        if m["reachable"] != "1":
            body.append([LAW_COSTS[m["cost"]], damping_label(m["damping"]), "unreachable",
                         f"best {fmt(float(m['best_decay_rate']), 4)} s⁻¹"] + ["–"] * 7)
            continue
        body.append([LAW_COSTS[m["cost"]], damping_label(m["damping"]), fmt(float(m["lambda"]), 4),
                     fmt(float(m["control_weight"]), 3),
                     fmt(float(m["damping_excess"]), 2), fmt(float(m["equal_energy_damping_excess"]), 2),
                     fmt(float(m["stiffness_damping_excess"]), 2),
                     f"{fmt(float(m['optimal_decay_rate']), 4)} / {fmt(float(m['damping_decay_rate']), 4)}",
                     f"{fmt(float(m['optimal_settling_time_s']), 3)} / {fmt(float(m['damping_settling_time_s']), 3)}",
                     f"{fmt(float(m['optimal_peak_effort']), 3)} / {fmt(float(m['damping_peak_effort']), 3)}",
                     fmt(float(m["damping_d"]), 4)])
    return table(["cost", "damping", "Λ", "c", "u = −d w_t: J/J* − 1 (x₀)", "(trace P X₀)",
                  "u = −(k w + d w_t): J/J* − 1 (x₀)", "slowest decay LQR / −d w_t (s⁻¹)",
                  "1 % settling LQR / −d w_t (s)", "peak RMS effort LQR / −d w_t (m/s²)",
                  "best d (s⁻¹)"], body)


def law_coupled_table():
    """The coupled checks: bands of physical half-width and node-local nodal loads."""
    found = rows("law", "law_coupled.csv")
    body = []
    keys = list(dict.fromkeys((r["cost"], r["damping"], r["lambda"]) for r in found))
    for cost, damping, lam in keys:
        mine = [r for r in found if (r["cost"], r["damping"], r["lambda"]) == (cost, damping, lam)]
        first = mine[0]
        agreement = abs(float(first["J_lqr"]) / float(first["J_decoupled"]) - 1)
        bands = []
        for b in mine:
            if float(b["band_half_width_nodes"]) >= float(b["elements"]):
                bands.append("whole beam (s ≥ L)")
                continue
            ratio = float(b["band_J_ratio"])
            trace = float(b["band_J_ratio_equal_energy"])
            value = (f"{fmt(ratio - 1, 2)} / {fmt(trace - 1, 2)}"
                     if b["band_stabilizing"] == "1" and math.isfinite(ratio) else "unstable")
            bands.append(f"{value} ({fmt(float(b['band_half_width_m']), 3)} m)")
        body.append([LAW_COSTS[cost], damping_label(damping), fmt(float(lam), 3),
                     str(int(float(first["elements"]))), fmt(agreement, 2),
                     f"{fmt(float(first['node_local_J_ratio']) - 1, 3)} / "
                     f"{fmt(float(first['node_local_J_ratio_equal_energy']) - 1, 3)}"] + bands)
    widths = [fmt(float(b["band_widths"]), 2) for b in found[:3]]
    return table(["cost", "damping", "Λ", "N_e", "|J*_CARE / J*_closed form − 1|",
                  "node-local f = −d diag(M) q̇: J/J* − 1 (x₀ / trace P X₀)"]
                 + [f"band s = {w} × 3.27 L/Λ: J/J* − 1 (x₀ / trace P X₀)" for w in widths], body)


def section_law_star(argument="l2/none/equal-amplitude/damping/0.01/fem_upper"):
    """One threshold crossing as text, e.g. Λ* of u = -d w_t for the L2 cost without damping."""
    cost, damping, states, law, threshold, column = argument.split("/")
    for r in rows("law", "law_thresholds.csv"):
        if ((r["cost"], r["damping"], r["initial_states"], r["law"]) == (cost, damping, states, law)
                and abs(float(r["threshold"]) - float(threshold)) < 1e-12):
            return law_number(r[column], 3)
    raise KeyError(argument)


def section_law_matched(argument="l2/none/damping_excess"):
    """One matched-performance number as text."""
    cost, damping, column = argument.split("/")
    for m in rows("law", "law_matched.csv"):
        if (m["cost"], m["damping"]) == (cost, damping):
            return law_number(m[column], 2)
    raise KeyError(argument)


# ---------------------------------------------------------------- FEM kernels against the PDE
def x0_text(x0):
    return "1/3" if abs(x0 - 1 / 3) < 1e-12 else f"{x0:g}"


def order_text(value):
    return "–" if value is None else f"{value:.2f}"


def convergence_table():
    """Per cost, kernel and x0: the largest error of the FEM kernel's regular part against
    the untruncated PDE kernel on every mesh (* = below the rounding level, not fitted), the
    fitted orders in h, and where the error sits."""
    study = summary("convergence")["convergence"]
    meshes = study["elements"]
    body = []
    for s in study["series"]:
        cells = [fmt(p["max_error"], 2) + ("" if p["in_fit"] else "*") for p in s["samples"]]
        offsets = [abs(p["max_error_offset_h"]) for p in s["samples"] if p["in_fit"]]
        body.append([s["cost"], s["kernel"], x0_text(s["x0"]), fmt(s["reference_scale"], 3)]
                    + cells
                    + [order_text(s["max_error_order"]), order_text(s["l2_error_order"]),
                       fmt(max(offsets), 2) if offsets else "–"])
    return table(["cost", "kernel", "x₀", "peak of K_reg"]
                 + [f"N_e = {n}" for n in meshes]
                 + ["order (max)", "order (L²)", "largest error at (ξ*−x₀)/h within"], body)


def delta_weight_table():
    """The fitted delta weight w_h = tr(CK)/tr(DK) against the symbol's w_inf."""
    study = summary("convergence")["convergence"]
    body = []
    for s in study["series"]:
        if s["x0"] != 0.5:
            continue
        p = s["samples"]
        body.append([s["cost"], s["kernel"], fmt(s["delta_weight"], 6), fmt(p[0]["fitted_delta_weight"], 10),
                     fmt(p[-1]["fitted_delta_weight"], 14), fmt(p[-1]["delta_weight_error"], 2),
                     order_text(s["delta_weight_order"])])
    return table(["cost", "kernel", "w_∞ (symbol)", f"w_h, N_e = {study['elements'][0]}",
                  f"w_h, N_e = {study['elements'][-1]}", "error of w_h", "order"], body)


def width_table():
    """The position kernel of the L2 cost with control weight c at x0 = 1/2: the infinite
    beam's prediction against the clamped beam (PDE and FEM)."""
    body = []
    for r in rows("convergence", "kernel_width.csv"):
        def cell(key, digits=4):
            value = float(r[key])
            return fmt(value, digits) if math.isfinite(value) else "–"
        body.append([fmt(r["control_weight"], 2), cell("lambda", 4),
                     cell("predicted_fwhm"), cell("analytic_fwhm"), cell("fem_fwhm"),
                     cell("predicted_decay_rate"), cell("analytic_decay_rate"),
                     cell("fem_decay_rate"), cell("predicted_wavenumber"),
                     cell("analytic_wavenumber"), cell("fem_wavenumber")])
    return table(["c", "λL = c^(−1/8)", "FWHM: infinite beam", "PDE", "FEM", "α: λ sin(π/8)",
                  "PDE", "FEM", "β: λ cos(π/8)", "PDE", "FEM"], body)


def section_convergence_seconds():
    """CPU seconds of the convergence and width runs, and the part the structural LQR takes."""
    full = summary("convergence")
    conv, width = full["convergence"], full["width"]
    lqr = sum(t["lqr_seconds"] for t in conv["timings"])
    kernels = sum(t["kernel_seconds"] for t in conv["timings"])
    total = lqr + kernels + conv["analytic_seconds"] + width["analytic_seconds"] + width["fem_seconds"]
    return (f"{total:.0f} s of CPU time ({lqr:.1f} s in the structural LQRs of the refinement, "
            f"{width['fem_seconds']:.1f} s in the {len(width['samples'])} FEM LQRs of the width "
            f"sweep on {width['fem_elements']} elements, {conv['analytic_seconds'] + width['analytic_seconds']:.1f} s in the "
            f"analytic kernels, {kernels:.1f} s in evaluating the FEM kernels)")


# ---------------------------------------------------------------- Riccati benchmark (Section 5)
def load_benchmark(*paths):
    """{(method, scenario, elements): benchmark entry} from Google-Benchmark-shaped JSON files
    (bench_care's and scipy_care.py's; a missing file is skipped), and the first context."""
    entries, context = {}, None
    for path in paths:
        if not path.exists():
            continue
        with open(path) as handle:
            runs = json.load(handle)
        context = context or runs["context"]
        for run in runs["benchmarks"]:
            if run.get("run_type") != "iteration":
                continue
            parts = run["name"].split("/")
            fields = dict(part.split(":") for part in parts[1:] if ":" in part)
            entries[(parts[0], int(fields.get("scenario", 0)), int(fields["elements"]))] = run
    if context is None:
        raise OSError(f"none of {', '.join(str(p) for p in paths)} exists")
    return context, entries


def reference_columns(reference, run):
    """Time, residual and time ratio of a reference solver (SLICOT or SciPy) against ours."""
    if reference is None:
        return ["–", "–", "–"]
    ok = reference.get("info", 0) == 0 and reference.get("relative_residual", 1) < 1
    return [fmt(reference["cpu_time"], 3) + " " + reference["time_unit"] if ok else "failed",
            fmt(reference["relative_residual"], 2) if ok else "–",
            fmt(reference["cpu_time"] / run["cpu_time"], 3) + "×" if ok else "–"]


def care_benchmark_table(argument=""):
    """solve_care methods against SB02OD, SciPy and the (2n)^2 product, from
    DIR/care_benchmark.json and DIR/scipy_care.json. Argument "DIR[,METHOD]": DIR relative
    to this file (default the quick sweep of scripts/reproduce), METHOD one solve_care
    method (default all)."""
    directory_text, _, only = argument.partition(",")
    directory = (pathlib.Path(__file__).parent / directory_text if directory_text
                 else DATA / "care_benchmark")
    context, entries = load_benchmark(directory / "care_benchmark.json",
                                      directory / "scipy_care.json")
    ours = sorted({m for (m, _, _) in entries if m.startswith("Care") and "NoCondition" not in m
                   and (not only or m == "Care" + only)})
    body = []
    for scenario, label in ((0, "distributed"), (1, "point")):
        for elements in sorted({e for (_, sc, e) in entries if sc == scenario}):
            slicot = entries.get(("SlicotSB02OD", scenario, elements))
            scipy = entries.get(("SciPyCare", scenario, elements))
            floor = entries.get(("DenseProduct", scenario, elements))
            schur_form = entries.get(("HamiltonianSchurForm", scenario, elements))
            for method in ours:
                run = entries.get((method, scenario, elements))
                if run is None:
                    continue
                row = [label, str(elements), str(int(run["states"])), method[4:],
                       fmt(run["cpu_time"], 3) + " " + run["time_unit"],
                       fmt(run["relative_residual"], 2)]
                row += reference_columns(slicot, run) + reference_columns(scipy, run)
                row.append(fmt(run["cpu_time"] / floor["cpu_time"], 3) + "×" if floor else "–")
                row.append(fmt(run["cpu_time"] / schur_form["cpu_time"], 3) + "×"
                           if schur_form else "–")
                body.append(row)
    note = (f"\n\nMachine: {context.get('num_cpus')} CPUs at {context.get('mhz_per_cpu')} MHz, "
            f"load average {', '.join(fmt(x, 2) for x in context.get('load_avg', []))} at the "
            f"start; CPU time per solve, every BLAS call on one thread "
            f"({context.get('date', '')}).")
    return table(["scenario", "elements", "states", "method", "time", "relative residual",
                  "SB02OD time", "SB02OD residual", "SB02OD ÷ ours",
                  "SciPy time", "SciPy residual", "SciPy ÷ ours", "ours ÷ (2n)² GEMM",
                  "ours ÷ Schur form of H"],
                 body) + note


def schur_time_budget_table(argument="benchmarks/full-sweep"):
    """Where the Schur method's time goes, in units of one (2n)x(2n) product of the same run:
    the Hamiltonian's Schur form alone, P0 alone (no refinement, no condition estimate), the
    solve without and with the condition estimate; and the residual before and after the
    refinement step. Argument: the benchmark folder, relative to this file."""
    directory = pathlib.Path(__file__).parent / argument
    _, entries = load_benchmark(directory / "care_benchmark.json")
    columns = ("HamiltonianSchurForm", "CareSchurUnrefinedNoCondition", "CareSchurNoCondition",
               "CareSchur")
    body = []
    for scenario, label in ((0, "distributed"), (1, "point")):
        for elements in sorted({e for (_, sc, e) in entries if sc == scenario}):
            floor = entries.get(("DenseProduct", scenario, elements))
            runs = [entries.get((name, scenario, elements)) for name in columns]
            if floor is None or None in runs:
                continue
            body.append([label, str(elements), str(int(runs[-1]["states"])),
                         fmt(floor["cpu_time"], 3) + " " + floor["time_unit"]]
                        + [fmt(run["cpu_time"] / floor["cpu_time"], 3) + "×" for run in runs]
                        + [fmt(runs[1]["relative_residual"], 2),
                           fmt(runs[-1]["relative_residual"], 2)])
    if not body:
        raise ValueError(f"no complete Schur time budget in {directory}")
    return table(["scenario", "elements", "states", "(2n)² GEMM", "Schur form of H",
                  "P0 alone", "solve, no estimate", "solve (default)", "residual of P0",
                  "residual refined"], body)


# ---------------------------------------------------------------- CAREX v2.0 (Section 5.1)
CAREX_SOLVERS = (("solve_care", "ours"), ("sb02md", "SB02MD"), ("sb02rd", "SB02RD"),
                 ("scipy", "SciPy"))
CAREX_VERDICTS = {0: "", 1: " (not stabilizing)", 2: " (no convergence)", 3: "refused"}


def carex_cell(row, solver):
    """A solver's forward error on one case (its residual where no reference exists), or
    its refusal."""
    verdict = int(float(row[f"{solver}_verdict"]))
    if verdict == 3:
        return "refused"
    error = float(row[f"{solver}_forward_error"])
    residual = float(row[f"{solver}_relative_residual"])
    text = fmt(error, 2) if error >= 0 else "res " + fmt(residual, 2)
    return text + CAREX_VERDICTS[verdict]


def carex_table(argument="benchmarks/carex"):
    """Every CAREX case: the forward error of each solver (against the exact or binary128
    solution; the relative residual where there is neither), solve_care's own estimate, and
    the time of solve_care and SB02MD. Argument: the folder of scripts/bench-carex's output,
    relative to this file."""
    directory = pathlib.Path(__file__).parent / argument
    with open(directory / "carex_table.csv", newline="") as handle:
        table_rows = list(csv.DictReader(handle))
    body = []
    for row in table_rows:
        estimate = float(row["solve_care_error_estimate"])
        body.append([row["case"], row["states"]] + [carex_cell(row, s) for s, _ in CAREX_SOLVERS]
                    + [fmt(estimate, 2) if estimate >= 0 else "–",
                       fmt(float(row["solve_care_time_us"]), 3),
                       fmt(float(row["sb02md_time_us"]), 3)])
    return table(["case", "n"] + [f"{label} error" for _, label in CAREX_SOLVERS]
                 + ["our estimate", "our time (µs)", "SB02MD time (µs)"], body)


def carex_summary_table(argument="benchmarks/carex"):
    """solve_care against the targets on the whole collection (carex_summary.json)."""
    directory = pathlib.Path(__file__).parent / argument
    with open(directory / "carex_summary.json") as handle:
        result = json.load(handle)
    def cases(entries):
        names = [e if isinstance(e, str) else e["case"] for e in entries]
        return f"{len(names)}" + (f" ({', '.join(names)})" if names else "")
    ratio = result["time_ratio_sb02md"]
    body = [["false refusals (solve_care refuses, a peer solves it)", "0",
             cases(result["false_refusals"])],
            ["refused by every solver (SB02MD, SB02RD, SciPy and ours)", "–",
             cases(result["refused_by_every_solver"])],
            ["false successes (Success: no stabilizing solution exists, the closed loop is "
             "not stable, or the error exceeds the estimate)", "0",
             cases(result["false_successes"])],
            ["forward error above 10× the best accurate peer", "0",
             cases(result["short_of_best_peer"])],
            ["error estimate below the true forward error", "0",
             cases(result["estimate_below_error"])],
            [f"time ÷ SB02MD, median over the {ratio['cases']} cases with n ≥ 9", "≤ 1.5",
             fmt(ratio["median"], 3) + f" (max {fmt(ratio['max'], 3)}; without the condition "
             f"estimate {fmt(ratio['median_nocond'], 3)})"],
            ["cases above 1.5× SB02MD", "0", cases(ratio["above_1.5"])]]
    return table(["on the collection's " + str(result["cases"]) + " cases", "target",
                  "measured"], body)


def distributed_care_table(argument="benchmarks/distributed"):
    """solve_care_distributed on 1 and 2 processes beside solve_care, per element count
    (distributed_care_summary.json of scripts/bench-distributed). Argument: its folder,
    relative to this file."""
    directory = pathlib.Path(__file__).parent / argument
    with open(directory / "distributed_care_summary.json") as handle:
        result = json.load(handle)
    body = []
    for row in result["rows"]:
        one, two = row["np1"], row["np2"]
        body.append([
            str(row["elements"]), str(row["states"]), fmt(one["schur_seconds"], 3),
            fmt(one["sign_seconds"], 3), fmt(one["distributed_seconds"], 3),
            fmt(two["distributed_seconds"], 3),
            f"{one['distributed_iterations']} / {one['lyapunov_iterations']}",
            f"{fmt(one['seconds_per_sign_step'], 3)} / {fmt(two['seconds_per_sign_step'], 3)}",
            f"{fmt(one['distributed_residual'], 2)} / {fmt(two['distributed_residual'], 2)}",
            fmt(one["unrefined_residual"], 2), fmt(row["difference_np2_np1"], 2),
            f"{fmt(two['difference_to_schur'], 2)} ({fmt(one['schur_forward_error_estimate'], 2)})",
            f"{fmt(one['peak_resident_mib'][0], 3)} / "
            + " + ".join(fmt(x, 3) for x in two["peak_resident_mib"])])
    return table(["elements", "n", "solve_care Schur (s)", "solve_care sign (s)",
                  "distributed, 1 process (s)", "distributed, 2 processes (s)",
                  "sign / Lyapunov steps", "s per sign step (1 / 2 processes)",
                  "residual (1 / 2 processes)", "residual before Newton",
                  "‖P₂ − P₁‖/‖P₁‖", "‖P₂ − P_Schur‖/‖P_Schur‖ (Schur's error estimate)",
                  "peak RSS, MiB (1 process / each of 2)"], body)


def care_threads_table(argument="benchmarks/threads"):
    """solve_care's methods on one thread and on every core (bench_care_threads, Google
    Benchmark JSON files in the folder, relative to this file): wall time, residual and the
    forward error estimate per element count, method and thread count."""
    directory = pathlib.Path(__file__).parent / argument
    rows = {}
    for path in sorted(directory.glob("*.json")):
        for run in json.loads(path.read_text())["benchmarks"]:
            method = run["name"].split("/")[0]
            key = (int(run["elements"]), int(run["states"]))
            rows.setdefault(key, {})[(method, int(run["threads"]))] = run
    methods = ["Schur", "SignFunction", "Doubling"]
    body = []
    for (elements, states), runs in sorted(rows.items()):
        cells = [str(elements), str(states)]
        for method in methods:
            for threads in (1, 2):
                run = runs.get((method, threads))
                cells.append("–" if run is None else fmt(run["real_time"], 3))
        schur = runs.get(("Schur", 2)) or runs.get(("Schur", 1))
        cells += [fmt(schur["relative_residual"], 2), fmt(schur["forward_error"], 2)]
        body.append(cells)
    return table(["elements", "n", "Schur, 1 thread (s)", "Schur, 2 (s)", "sign, 1 (s)",
                  "sign, 2 (s)", "doubling, 1 (s)", "doubling, 2 (s)",
                  "residual (Schur)", "error estimate (Schur)"], body)


def section_care_threads_headline(argument="benchmarks/threads"):
    """The largest Schur row of bench_care_threads as one sentence."""
    directory = pathlib.Path(__file__).parent / argument
    runs = [run for path in sorted(directory.glob("*.json"))
            for run in json.loads(path.read_text())["benchmarks"]
            if run["name"].startswith("Schur/")]
    run = max(runs, key=lambda r: (r["elements"], r["threads"]))
    return (f"the Schur method solves {int(run['elements'])} elements ({int(run['states'])} "
            f"states) in {fmt(run['real_time'], 3)} s on {int(run['threads'])} cores, relative "
            f"residual {fmt(run['relative_residual'], 2)}, forward error estimate "
            f"{fmt(run['forward_error'], 2)} (the problem's condition times the residual)")


# The cost model of the distributed solver (report Section 5.2): its assumptions, stated
# there, as numbers. Network: latency and inverse bandwidth of a current cluster link.
MODEL_LATENCY_S = 2e-6
MODEL_SECONDS_PER_DOUBLE = 8 / 10e9
MODEL_BLOCK = 64
MODEL_MATRICES = 20  # n x n matrices alive at the refinement's peak (5 copies of (2n)^2)


def distributed_model(n, processes, rate):
    """Seconds and MiB per process of solve_care_distributed at n states on `processes`
    (a square grid), each core at `rate` flop/s for the LU-based inverse: k = 2 log2(n) - 3
    sign steps (the fit of the measured 12-18) and k + 1 Lyapunov steps; per inverse of
    order N the ScaLAPACK Users' Guide's LU model, (3 + log2(P)/4) N^2/sqrt(P) doubles and
    (6 + log2 P) N/nb messages per process, taken 3-fold for pdgetrf + pdgetri; a pdgemm of
    order n moves 2 n^2/sqrt(P) doubles in 2 (n/nb) log2(sqrt P) messages."""
    steps = 2 * math.log2(n) - 3
    log_p, root_p = math.log2(processes), math.sqrt(processes)

    def inverse_comm(order):
        volume = (3 + log_p / 4) * order ** 2 / root_p
        messages = (6 + log_p) * order / MODEL_BLOCK
        return 3 * (volume * MODEL_SECONDS_PER_DOUBLE + messages * MODEL_LATENCY_S)

    gemm_comm = (2 * n ** 2 / root_p * MODEL_SECONDS_PER_DOUBLE
                 + 2 * n / MODEL_BLOCK * math.log2(max(root_p, 2)) * MODEL_LATENCY_S)
    # Flops: 2 N^3 per inverse (N = 2n), 6 n^3 per Lyapunov step (an inverse, two products),
    # ~20 n^3 for pdgels, the residuals and the Newton update.
    flops = 16 * n ** 3 * steps + 6 * n ** 3 * (steps + 1) + 20 * n ** 3
    compute = flops / (processes * rate)
    comm = steps * inverse_comm(2 * n) + (steps + 1) * (inverse_comm(n) + 2 * gemm_comm)
    memory = MODEL_MATRICES * n ** 2 * 8 / processes / 2 ** 20
    return compute, comm, memory


def distributed_care_model_table(argument="benchmarks/distributed"):
    """The cost model's prediction at 1k, 4k and 16k states on 16-256 processes, with the
    LU-inverse rate per core measured by scripts/bench-distributed (its largest size on
    one process: 2 (2n)^3 flops per sign step over the time per step)."""
    directory = pathlib.Path(__file__).parent / argument
    with open(directory / "distributed_care_summary.json") as handle:
        result = json.load(handle)
    largest = max(result["rows"], key=lambda row: row["states"])
    n = largest["states"]
    rate = 2 * (2 * n) ** 3 / largest["np1"]["seconds_per_sign_step"]
    body = []
    for states in (1000, 4000, 16000):
        for processes in (16, 64, 256):
            compute, comm, memory = distributed_model(states, processes, rate)
            body.append([str(states), str(processes), fmt(compute, 3), fmt(comm, 3),
                         fmt(compute + comm, 3), fmt(comm / (compute + comm), 2),
                         fmt(memory, 3)])
    return (f"Rate of the LU-based inverse per core: {fmt(rate / 1e9, 3)} Gflop/s (measured at "
            f"{n} states, one process; one dgemm of order 1000 runs at "
            f"{fmt(result['gemm_gflops_per_core'], 3)} Gflop/s on the same core).\n\n"
            + table(["states n", "processes P", "compute (s)", "communication (s)",
                     "total (s)", "communication share", "memory per process (MiB)"], body))


GENERATORS = {name: fn for name, fn in globals().items()
              if callable(fn) and (name.endswith("_table") or name.endswith("_table_x0")
                                   or name.startswith("section_"))}


def expand(match):
    name, _, argument = match.group(1).strip().partition(":")
    if name not in GENERATORS:
        raise SystemExit(f"build_report: unknown placeholder '{{{{{match.group(1)}}}}}'")
    try:
        return GENERATORS[name](argument) if argument else GENERATORS[name]()
    except (OSError, KeyError, ValueError) as error:
        raise SystemExit(f"build_report: '{name}' failed: {error}")


def main():
    global DATA
    if len(sys.argv) != 4:
        raise SystemExit("usage: build_report.py DATA_DIR REPORT_TEMPLATE OUTPUT_MD")
    DATA = pathlib.Path(sys.argv[1])
    template = pathlib.Path(sys.argv[2]).read_text()
    report = re.sub(r"\{\{([^}]+)\}\}", expand, template)
    output = pathlib.Path(sys.argv[3])
    temporary = output.with_name(f".{output.name}.{os.getpid()}.tmp")
    temporary.write_text(report)
    os.replace(temporary, output)


if __name__ == "__main__":
    main()
