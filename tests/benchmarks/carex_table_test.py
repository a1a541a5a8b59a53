"""The verdicts of benchmarks/carex_table.py on hand-made rows: each target's rule fires on
the case made to break it and on no other."""
import pathlib
import sys
import unittest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "benchmarks"))
import carex_table  # noqa: E402


def row(case, stabilizable=True, **solvers):
    """A table row: every solver solved the case accurately and quickly unless overridden."""
    result = {"case": case, "states": 10, "stabilizable": stabilizable}
    for solver in carex_table.SOLVERS:
        values = {"verdict": 0.0, "relative_residual": 1e-16, "forward_error": 1e-15,
                  "error_estimate": 1e-13, "closed_loop_max_real": -1.0, "time_us": 100.0}
        values.update(solvers.get(solver, {}))
        result.update({f"{solver}_{field}": value for field, value in values.items()})
    return result


class SummaryTest(unittest.TestCase):
    def test_a_clean_collection_meets_every_target(self):
        summary = carex_table.summary([row("a"), row("b")])
        self.assertEqual(summary["false_refusals"], [])
        self.assertEqual(summary["false_successes"], [])
        self.assertEqual(summary["short_of_best_peer"], [])
        self.assertEqual(summary["estimate_below_error"], [])
        self.assertEqual(summary["time_ratio_sb02md"]["median"], 1.0)

    def test_a_refusal_is_false_only_when_a_peer_solved_it(self):
        refused = {"verdict": 3.0}
        summary = carex_table.summary([
            row("peer solved", solve_care=refused),
            row("nobody", solve_care=refused, sb02md=refused, sb02rd=refused, scipy=refused),
            row("no solution", stabilizable=False, solve_care=refused)])
        self.assertEqual(summary["false_refusals"], ["peer solved"])
        self.assertEqual(summary["refused_by_every_solver"], ["nobody"])

    def test_false_successes(self):
        summary = carex_table.summary([
            row("no solution", stabilizable=False),
            row("unstable", solve_care={"closed_loop_max_real": 0.0}),
            row("understated", solve_care={"forward_error": 1e-10, "error_estimate": 1e-12}),
            row("not proved", stabilizable=False, solve_care={"verdict": 1.0})])
        self.assertEqual(summary["false_successes"], ["no solution", "unstable", "understated"])
        self.assertEqual([e["case"] for e in summary["estimate_below_error"]], ["understated"])

    def test_forward_error_against_the_best_accurate_peer(self):
        summary = carex_table.summary([
            row("ten times", solve_care={"forward_error": 9e-15, "error_estimate": 1e-10}),
            row("worse", solve_care={"forward_error": 2e-14, "error_estimate": 1e-10}),
            row("peers inaccurate", solve_care={"forward_error": 1e-6, "error_estimate": 1e-3},
                sb02md={"forward_error": 1e-7}, sb02rd={"forward_error": 1e-7},
                scipy={"forward_error": 1e-7})])
        self.assertEqual([e["case"] for e in summary["short_of_best_peer"]], ["worse"])

    def test_time_ratios_count_cases_with_nine_states_or_more(self):
        small = row("small", solve_care={"time_us": 1000.0})
        small["states"] = 8
        slow = row("slow", solve_care={"time_us": 200.0})
        ratio = carex_table.summary([small, slow, row("even")])["time_ratio_sb02md"]
        self.assertEqual(ratio["cases"], 2)
        self.assertEqual(ratio["max"], 2.0)
        self.assertEqual([r["case"] for r in ratio["above_1.5"]], ["slow"])


if __name__ == "__main__":
    unittest.main()
