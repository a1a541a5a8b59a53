"""The locality sweep from Python (beamlqr/studies/locality_study.hpp), spec -> run -> rows: each
row against the same case solved here with make_beam_study and solve_care, the band trade-off
against the LQR study's, and the decentralized law u = -c w_t against its closed form on a
control field. Two cases (the paper's point forces, the L2 cost on a control field) on 10 and
20 elements."""
import unittest

import numpy as np

import beamlqr

EPS = np.finfo(float).eps
ZETA = 5e-5  # Table 1's modal damping ratio
MESHES = [10, 20]
HALF_WIDTHS = [0, 1, 100]


def case_named(name):
    (found,) = [c for c in beamlqr.default_locality_cases() if c.name == name]
    return found


def on_mesh(setup, elements):
    setup.parameters.elements = elements
    return setup


def bauer_fike_bound(closed_loop):
    """Both computed eigenvalue sets lie within kappa(V) eps ||A||_2 of the exact ones."""
    _, vectors = np.linalg.eig(closed_loop)
    return 2 * np.linalg.cond(vectors) * EPS * np.linalg.norm(closed_loop, 2)


class LocalityStudyTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.spec = beamlqr.LocalityStudySpec(
            cases=[case_named("paper/point"), case_named("l2/field")], elements=MESHES,
            half_widths=HALF_WIDTHS, response=beamlqr.ResponseOptions(horizon_s=2.0, samples=401))
        cls.rows = beamlqr.run_locality_study(cls.spec)

    def setups(self):
        """(row, its case's set-up on the row's mesh, the BeamStudy, solve_care's result)."""
        for row in self.rows:
            setup = on_mesh(case_named(row.case_name).setup, row.elements)
            study = beamlqr.make_beam_study(setup)
            p = study.problem
            yield row, setup, study, beamlqr.solve_care(p.A, p.B, p.Q, p.R)

    def test_default_cases(self):
        cases = beamlqr.default_locality_cases()
        self.assertEqual([c.name for c in cases], ["paper/nodal", "paper/point", "l2/nodal",
                                                   "l2/field", "energy/nodal", "energy/field"])
        for case in cases:
            with self.subTest(case=case.name):
                cost, layout = case.name.split("/")
                self.assertEqual((case.setup.cost.name, case.setup.layout.name), (cost, layout))

    def test_rows_in_order(self):
        self.assertEqual([(r.case_name, r.elements) for r in self.rows],
                         [("paper/point", 10), ("paper/point", 20), ("l2/field", 10),
                          ("l2/field", 20)])
        for row in self.rows:
            self.assertEqual(row.node_spacing_m, 1.0 / row.elements)  # L = 1 m
            self.assertEqual([b.half_width for b in row.bands], HALF_WIDTHS)

    def test_J_and_residual_match_solve_care(self):
        for row, _, study, care in self.setups():
            with self.subTest(case=row.case_name, elements=row.elements):
                x0 = study.problem.x0
                self.assertEqual(row.care_relative_residual, care.relative_residual)
                # x^T (P x) in Eigen's order and NumPy's: 2 n eps |x|^T |P| |x| apart at most.
                bound = 2 * x0.size * EPS * (np.abs(x0) @ np.abs(care.P) @ np.abs(x0))
                self.assertLessEqual(abs(row.J_lqr - x0 @ (care.P @ x0)), bound)
                # The slowest pole of the LQR against NumPy's eigenvalues.
                closed_loop = study.problem.A - study.problem.B @ care.gain
                self.assertLessEqual(abs(row.lqr_speed.slowest_decay_rate
                                         + np.linalg.eigvals(closed_loop).real.max()),
                                     bauer_fike_bound(closed_loop))

    def test_bands_are_the_lqr_studys_trade_off(self):
        for row, setup, _, care in self.setups():
            with self.subTest(case=row.case_name, elements=row.elements):
                lqr = beamlqr.run_lqr_study(beamlqr.LqrStudySpec(
                    setup=setup, band_half_widths=HALF_WIDTHS))
                # The same trade-off of the same Riccati solution.
                np.testing.assert_array_equal(row.bands_table()["cost_ratio"],
                                              lqr.bands_table()["cost_ratio"])
                # Wider than the beam: every gain kept, the LQR's cost (J is stationary at the
                # optimal gain; the Lyapunov and Riccati values agree to the forward error).
                full = row.bands[-1]
                self.assertEqual(full.kept_fraction, 1.0)
                self.assertLessEqual(abs(full.cost_ratio - 1.0),
                                     2 * care.forward_error_estimate)
                self.assertGreater(row.bands[0].cost_ratio, 1.0)

    def test_decentralized_damping(self):
        for row, _, study, _ in self.setups():
            with self.subTest(case=row.case_name, elements=row.elements):
                p = study.problem
                Phi = study.modal.shapes
                m = Phi.shape[1]
                c = row.decentralized.best_damping
                rate_gain = beamlqr.decentralized_rate_gain(study)
                F = np.hstack([np.zeros((rate_gain.shape[0], m)), c * (rate_gain @ Phi)])
                J = beamlqr.static_gain_cost(p.A, p.B, p.Q, p.R, F, p.x0).J
                # The best c: 1 % either way costs more (the search brackets c to 1e-3).
                for factor in (0.99, 1.01):
                    scaled = beamlqr.static_gain_cost(p.A, p.B, p.Q, p.R, factor * F, p.x0).J
                    self.assertGreater(scaled, J)
                self.assertGreater(row.decentralized.cost_ratio, 1.0)  # the LQR is optimal
                self.assertEqual(row.decentralized.closed_loop_max_real,
                                 -row.decentralized.speed.slowest_decay_rate)
                if row.case_name != "l2/field":
                    continue
                # On a control field u = -c w_t is u = -c q' in the Hermite basis (rate gain
                # I): F above is the study's up to a scalar factor within 2 eps of 1, along
                # which J is stationary at the best c.
                np.testing.assert_array_equal(rate_gain, np.eye(rate_gain.shape[0]))
                np.testing.assert_allclose(J / row.J_lqr, row.decentralized.cost_ratio,
                                           rtol=4 * EPS)
                # Every mode gets the damping c on top of 2 zeta omega_i: underdamped, the
                # slowest decay is c / 2 + zeta omega_1 (a few roundings in the poles of
                # the decoupled 2 x 2 blocks).
                omega1 = study.modal.frequencies[0]
                self.assertLess(c / 2, omega1)
                np.testing.assert_allclose(row.decentralized.speed.slowest_decay_rate,
                                           c / 2 + ZETA * omega1, rtol=64 * EPS)

    def test_gain_locality(self):
        for row, _, study, care in self.setups():
            with self.subTest(case=row.case_name, elements=row.elements):
                h = row.node_spacing_m
                for summary, name in ((row.displacement, "f_1z"), (row.velocity, "f_2z")):
                    self.assertEqual(summary.name, name)
                    np.testing.assert_allclose(summary.bandwidth_99_m,
                                               summary.bandwidth_99_nodes * h, rtol=EPS)
                    if summary.decay is not None:
                        np.testing.assert_allclose(summary.decay_rate_per_m,
                                                   summary.decay["rate"] / h, rtol=EPS)
                    profile = summary.distance_profile
                    np.testing.assert_array_equal(profile["distance"],
                                                  np.arange(profile["distance"].size))
                    self.assertTrue(np.all(profile["max_abs"] >= profile["mean_abs"]))
                if row.case_name == "paper/point":  # three inputs: not a square gain
                    self.assertTrue(np.isnan(row.displacement_asymmetry))
                    continue
                # ||F_1 - F_1^T||_F / ||F_1||_F of F_1 = F_m1 Phi^T M, formed here: two
                # products, each within n eps |F_m1| |Phi^T| |M| of the library's.
                Phi = study.modal.shapes
                m = Phi.shape[1]
                M = study.model.mass().toarray()
                F1 = care.gain[:, :m] @ Phi.T @ M
                n = Phi.shape[0]
                error = np.linalg.norm(4 * n * EPS * (np.abs(care.gain[:, :m]) @ np.abs(Phi.T)
                                                      @ np.abs(M)))
                asymmetry = np.linalg.norm(F1 - F1.T) / np.linalg.norm(F1)
                self.assertLessEqual(abs(row.displacement_asymmetry - asymmetry),
                                     2 * error / np.linalg.norm(F1) * (1 + asymmetry))

    def test_bad_specs(self):
        point = [case_named("paper/point")]
        for fields, message in [({"cases": []}, "no cases"), ({"elements": []}, "no meshes"),
                                ({"elements": [1]}, "2 elements"),
                                ({"half_widths": [-1]}, "half width"),
                                ({"damping_min_scale": 0.0}, "damping range")]:
            with self.subTest(fields=fields), self.assertRaisesRegex(ValueError, message):
                beamlqr.run_locality_study(beamlqr.LocalityStudySpec(
                    **dict({"cases": point, "elements": [4]}, **fields)))


if __name__ == "__main__":
    unittest.main()
