"""The control study of the paper's Section 3.4 from Python (beamlqr/studies/lqr_study.hpp),
spec -> run -> result: its numbers against the same problem solved here with the lower-level
functions (make_beam_study, solve_care, static_gain_cost), the closed forms of its set-up, and
the summary.json the `beamlqr lqr` command line writes for the same spec. 10-element meshes."""
import json
import os
import pathlib
import subprocess
import tempfile
import unittest

import numpy as np

import beamlqr
import gil_check

EPS = np.finfo(float).eps
ELEMENTS = 10
EXCITED = 15  # x0: the first 15 modal displacements are 1e-5


def small_setup(**options):
    return beamlqr.BeamStudyOptions(parameters=beamlqr.BeamParameters(elements=ELEMENTS),
                                    **options)


def quadratic_form_bound(P, x):
    """Rounding bound of x^T P x evaluated in any order: 2 n eps |x|^T |P| |x| (Higham 2002,
    eq. 3.5, for the product and the dot product)."""
    return 2 * P.shape[0] * EPS * (np.abs(x) @ np.abs(P) @ np.abs(x))


def product_bound(A, B):
    """Entrywise rounding bound of a product A B formed by another library: n eps |A| |B|,
    n the inner dimension, once for each side."""
    return 2 * A.shape[1] * EPS * (np.abs(A) @ np.abs(B))


def run_cli(*arguments):
    """The summary.json of `beamlqr lqr ARGUMENTS --elements 10`, run in a temporary folder with
    this process's environment (the same BLAS threading, hence the same roundings)."""
    with tempfile.TemporaryDirectory() as work:
        out = pathlib.Path(work) / "out"
        subprocess.run([os.environ["BEAMLQR_CLI"], "lqr", *arguments, "--elements", str(ELEMENTS),
                        "--quiet", "--out", str(out)], check=True, stdout=subprocess.DEVNULL)
        return json.loads((out / "summary.json").read_text(encoding="utf-8"))


class PointLqrTest(unittest.TestCase):
    """Section 3.4.2 on 10 elements: point forces at L/3, L/2, 2L/3, the paper's modal cost."""

    @classmethod
    def setUpClass(cls):
        cls.spec = beamlqr.LqrStudySpec(setup=small_setup(layout="point"))
        cls.result = beamlqr.run_lqr_study(cls.spec)

    def test_the_set_up_is_the_papers_point_problem(self):
        study = self.result.study
        self.assertEqual(study.layout, beamlqr.PointForces([1 / 3, 1 / 2, 2 / 3]))
        self.assertEqual(study.cost, beamlqr.ModalWeightCost())
        np.testing.assert_array_equal(study.actuator_positions_m, [1 / 3, 1 / 2, 2 / 3])
        # The same code path as make_lqr_problem("point"): the same matrices, bit for bit.
        paper = beamlqr.make_lqr_problem("point", beamlqr.BeamParameters(elements=ELEMENTS))
        for name in ("A", "B", "Q", "R", "x0"):
            np.testing.assert_array_equal(getattr(study.problem, name), getattr(paper, name))
        # The study built on its own is the one the run used.
        rebuilt = beamlqr.make_beam_study(self.spec.setup)
        np.testing.assert_array_equal(rebuilt.problem.A, study.problem.A)
        np.testing.assert_array_equal(rebuilt.nodal_input, study.nodal_input)

    def test_J_and_the_riccati_solution_match_solve_care(self):
        p = self.result.study.problem
        care = beamlqr.solve_care(p.A, p.B, p.Q, p.R)  # the study's CareOptions are the defaults
        np.testing.assert_array_equal(care.P, self.result.lqr.P)
        np.testing.assert_array_equal(care.gain, self.result.lqr.gain)
        self.assertEqual(care.relative_residual, self.result.lqr.relative_residual)
        self.assertEqual(self.result.lqr.info, "success")
        J = p.x0 @ (care.P @ p.x0)
        self.assertLessEqual(abs(self.result.J_lqr - J), quadratic_form_bound(care.P, p.x0))
        self.assertEqual(self.result.J, self.result.J_lqr)  # the LQR controller
        # The residual evaluated again, outside the solver: at the floor of its own evaluation,
        # a few unit roundoffs (the refinement target is 4 eps).
        residual = beamlqr.care_relative_residual(p.A, p.B, p.Q, p.R, self.result.lqr.P)
        self.assertLess(residual, 4 * EPS)

    def test_the_lyapunov_cost_of_the_lqr_gain_is_J(self):
        p = self.result.study.problem
        # x0^T P x0 and the closed loop's Lyapunov cost are the same number in exact
        # arithmetic; each computed P is within the forward error estimate of the exact one.
        cost = beamlqr.static_gain_cost(p.A, p.B, p.Q, p.R, self.result.gain, p.x0)
        self.assertEqual(cost.J, self.result.performance.J)
        np.testing.assert_allclose(self.result.performance.J, self.result.J_lqr, rtol=0,
                                   atol=2 * self.result.lqr.forward_error_estimate
                                   * np.linalg.norm(self.result.lqr.P) * (p.x0 @ p.x0))
        self.assertTrue(self.result.performance.stabilizing)
        # The slowest pole, against NumPy's eigenvalues of A - B F: both within the Bauer-Fike
        # bound kappa(V) eps ||A - B F||_2 of the exact one.
        closed_loop = p.A - p.B @ self.result.gain
        kappa = self.result.closed.trajectory.eigenvector_condition
        bound = 2 * kappa * EPS * np.linalg.norm(closed_loop, 2)
        self.assertLessEqual(abs(self.result.performance.closed_loop_max_real
                                 - np.linalg.eigvals(closed_loop).real.max()), bound)
        self.assertLess(self.result.performance.closed_loop_max_real, 0.0)

    def test_nodal_gains_map_back_to_the_modal_gain(self):
        study = self.result.study
        Phi = study.modal.shapes
        m = Phi.shape[1]
        nodal = self.result.lqr_nodal
        # F_1 = F_m1 Phi^T M (Phi^-1 for mass-normalised shapes), so F_1 Phi = F_m1 Phi^T M Phi,
        # which is F_m1 to the shapes' M-orthogonality. Six products on either side (the
        # library's Phi^T M and F_m1 (Phi^T M), and here F_1 Phi, Phi^T M Phi and F_m1 times
        # it), each within n eps of the product of the absolute values.
        M = study.model.mass().toarray()
        PhiTMPhi = Phi.T @ M @ Phi
        n = Phi.shape[0]
        for block, modal in ((nodal.displacement, self.result.lqr.gain[:, :m]),
                             (nodal.velocity, self.result.lqr.gain[:, m:])):
            bound = 6 * n * EPS * (np.abs(modal) @ np.abs(Phi.T) @ np.abs(M) @ np.abs(Phi))
            self.assertTrue(np.all(np.abs(block @ Phi - modal @ PhiTMPhi) <= bound))

    def test_responses(self):
        study, closed = self.result.study, self.result.closed
        times = closed.trajectory.times
        np.testing.assert_array_equal(times, np.linspace(0.0, 2.0, 2001))
        self.assertEqual(closed.trajectory.info, "success")
        np.testing.assert_array_equal(closed.trajectory.states[:, 0], study.problem.x0)
        # Mass-normalised modes: E = 1/2 sum (q_i'^2 + omega_i^2 q_i^2); each of the 2m terms
        # is positive, so the sum is accurate to 2m eps relative.
        omega = study.modal.frequencies
        m = omega.size
        q, v = closed.trajectory.states[:m], closed.trajectory.states[m:]
        energy = 0.5 * ((v**2).sum(axis=0) + (omega[:, None]**2 * q**2).sum(axis=0))
        np.testing.assert_allclose(closed.energy, energy, rtol=4 * m * EPS, atol=0)
        np.testing.assert_allclose(closed.energy[0], 0.5 * 1e-10 * (omega[:EXCITED]**2).sum(),
                                   rtol=2 * m * EPS)
        # u = -F x at every sample.
        inputs = -self.result.gain @ closed.trajectory.states
        bound = product_bound(np.abs(self.result.gain), np.abs(closed.trajectory.states))
        self.assertTrue(np.all(np.abs(closed.inputs - inputs) <= bound))
        np.testing.assert_allclose(closed.peak_control_effort, np.abs(closed.inputs).max(),
                                   rtol=0, atol=0)
        # The settling time: after the last sample at or above 1 % of E(0), interpolated in
        # log E to the crossing (a few roundings of the logarithms and the interpolation).
        threshold = 0.01 * closed.energy[0]
        k = np.flatnonzero(closed.energy >= threshold)[-1]
        h0, h1 = closed.energy[k], closed.energy[k + 1]
        crossing = times[k] + np.log(h0 / threshold) / np.log(h0 / h1) * (times[k + 1] - times[k])
        np.testing.assert_allclose(closed.settling_time_s, crossing, rtol=16 * EPS)
        # The open loop is lightly damped (zeta = 5e-5): far from settled after 2 s.
        self.assertIsNone(self.result.open.settling_time_s)
        np.testing.assert_array_equal(self.result.open.inputs, 0.0)
        # The exact propagation agrees with GSL's rk8pd within the library's own bound.
        check = self.result.cross_check
        self.assertTrue(check["agrees"])
        self.assertLessEqual(check["max_abs_difference"], check["bound"])
        self.assertIsNone(self.result.saturated)

    def test_band_trade_off(self):
        widths = beamlqr.default_band_half_widths(ELEMENTS)
        self.assertEqual(widths, [0, 1, 2, 4, 8, 10])
        table = self.result.bands_table()
        np.testing.assert_array_equal(table["half_width"], widths)
        np.testing.assert_array_equal(table["cost_ratio"],
                                      [b.cost_ratio for b in self.result.bands])
        # A band as wide as the beam keeps every gain: the LQR's cost. J is stationary at the
        # optimal gain, so the rounding of the nodal round trip enters squared; what is left is
        # the Lyapunov against the Riccati evaluation, within the forward error estimate.
        full = self.result.bands[-1]
        self.assertEqual(full.kept_fraction, 1.0)
        np.testing.assert_allclose(full.cost_ratio, 1.0, rtol=0,
                                   atol=2 * self.result.lqr.forward_error_estimate)
        for band in self.result.bands:
            if band.performance.stabilizing:  # no static gain beats the LQR
                self.assertGreaterEqual(band.cost_ratio,
                                        1.0 - 2 * self.result.lqr.forward_error_estimate)
            else:
                self.assertEqual(band.cost_ratio, float("inf"))

    def test_point_gain_profiles(self):
        maps = self.result.gain_maps
        self.assertIsNone(maps.blocks)
        profiles = maps.profiles
        self.assertEqual(profiles.displacement.shape, (3, ELEMENTS - 1))  # w free at nodes 1..9
        np.testing.assert_array_equal(profiles.nodes, np.arange(1, ELEMENTS))
        # The w columns of F_1 (global DOF 2i at node i).
        free = self.result.study.model.free_dof_indices
        columns = [free.index(2 * node) for node in profiles.nodes]
        np.testing.assert_array_equal(profiles.displacement,
                                      self.result.lqr_nodal.displacement[:, columns])
        self.assertEqual([s.name for s in maps.locality], ["f_1z", "f_2z"])

    @unittest.skipUnless("BEAMLQR_CLI" in os.environ, "the beamlqr command line is not built")
    def test_the_command_line_reports_the_same_numbers(self):
        summary = run_cli("--layout", "point")
        r = self.result
        self.assertEqual(summary["J"], r.J)
        self.assertEqual(summary["J_lyapunov"], r.performance.J)
        self.assertEqual(summary["are"]["relative_residual"], r.lqr.relative_residual)
        self.assertEqual(summary["are"]["condition_estimate"], r.lqr.condition_estimate)
        self.assertEqual(summary["are"]["method"], r.lqr.method)
        self.assertEqual(summary["closed_loop_max_real"], r.performance.closed_loop_max_real)
        self.assertEqual(summary["settling_time_s"], r.closed.settling_time_s)
        self.assertEqual(summary["peak_control_effort"], r.closed.peak_control_effort)
        self.assertEqual(summary["actuators_x_m"], r.study.actuator_positions_m)


class CollocatedTest(unittest.TestCase):
    """Section 3.4.3: u_i = -g_i w_t(x_i), g_i inherited from the point LQR's velocity gains."""

    @classmethod
    def setUpClass(cls):
        cls.result = beamlqr.run_lqr_study(
            beamlqr.LqrStudySpec(setup=small_setup(layout="point"), controller="collocated"))

    def test_inherited_gains_and_their_cost(self):
        r = self.result
        study = r.study
        L = study.nodal_input
        F2 = r.lqr_nodal.velocity
        # g_i = F_2[i, :] l_i / ||l_i||^2: two dot products of 2 N_e - 2 terms.
        gains = np.array([F2[i] @ L[:, i] / (L[:, i] @ L[:, i]) for i in range(L.shape[1])])
        bound = 2 * L.shape[0] * EPS * np.array(
            [np.abs(F2[i]) @ np.abs(L[:, i]) / (L[:, i] @ L[:, i]) for i in range(L.shape[1])])
        self.assertTrue(np.all(np.abs(r.collocated.gains - gains) <= bound))
        # F = [0, diag(g) L_u^T Phi] on x = (q_m, q_m').
        Phi = study.modal.shapes
        m = Phi.shape[1]
        velocity_gain = np.diag(r.collocated.gains) @ L.T @ Phi
        np.testing.assert_array_equal(r.gain[:, :m], 0.0)
        self.assertTrue(np.all(np.abs(r.gain[:, m:] - velocity_gain)
                               <= product_bound(np.abs(np.diag(r.collocated.gains) @ L.T), Phi)))
        p = study.problem
        self.assertEqual(r.J, beamlqr.static_gain_cost(p.A, p.B, p.Q, p.R, r.gain, p.x0).J)
        self.assertGreater(r.J, r.J_lqr)  # a decentralized gain cannot beat the LQR
        self.assertEqual(r.bands, [])  # the trade-off is the LQR controller's

    def test_best_scale(self):
        r = self.result
        p = r.study.problem
        search = r.collocated.scale_search
        # 10^(-2 + k / 10) by two libraries' powers: a few ulp apart.
        np.testing.assert_allclose(search.scales, np.logspace(-2, 2, 41), rtol=8 * EPS)
        # The grid's costs are those of its scales (one of them 1 to rounding: the study's J).
        for k in (0, 20, 40):
            cost = beamlqr.static_gain_cost(p.A, p.B, p.Q, p.R, search.scales[k] * r.gain, p.x0)
            self.assertEqual(search.costs[k], cost.J)
        best = beamlqr.static_gain_cost(p.A, p.B, p.Q, p.R, search.best_scale * r.gain, p.x0)
        self.assertEqual(best.J, search.best_cost)
        self.assertLessEqual(search.best_cost, min(search.costs))
        # A minimum: 1 % either way costs more (the golden-section bracket is 1e-4 wide).
        for factor in (0.99, 1.01):
            scaled = factor * search.best_scale * r.gain
            self.assertGreater(beamlqr.static_gain_cost(p.A, p.B, p.Q, p.R, scaled, p.x0).J,
                               search.best_cost)

    @unittest.skipUnless("BEAMLQR_CLI" in os.environ, "the beamlqr command line is not built")
    def test_the_command_line_reports_the_same_numbers(self):
        summary = run_cli("--layout", "point", "--controller", "collocated")
        r = self.result
        self.assertEqual(summary["gains"], r.collocated.gains.tolist())
        self.assertEqual(summary["J"], r.J)
        self.assertEqual(summary["J_lqr"], r.J_lqr)
        self.assertEqual(summary["J_ratio_to_lqr"], r.J / r.J_lqr)
        self.assertEqual(summary["best_scale"]["scale"], r.collocated.scale_search.best_scale)
        self.assertEqual(summary["best_scale"]["J"], r.collocated.scale_search.best_cost)


class FieldCostTest(unittest.TestCase):
    """A control field with the consistent L2 cost (a, b, c) = (1, 0.01, 0.01)."""

    @classmethod
    def setUpClass(cls):
        cls.spec = beamlqr.LqrStudySpec(setup=small_setup(layout="field", cost="l2"))
        cls.result = beamlqr.run_lqr_study(cls.spec)

    def test_the_consistent_cost_in_mass_normalised_modes(self):
        study = self.result.study
        self.assertEqual(study.cost, beamlqr.FieldCostSpec(kind="l2", displacement_weight=1.0,
                                                           velocity_weight=0.01,
                                                           control_weight=0.01))
        Phi = study.modal.shapes
        m = Phi.shape[1]
        M = study.model.mass().toarray()
        p = study.problem
        # Q = blockdiag(a Phi^T M Phi, b Phi^T M Phi), ~ diag(I, 0.01 I); R = c M; L_u = M.
        PhiTMPhi = Phi.T @ M @ Phi
        bound = product_bound(np.abs(Phi.T), np.abs(M) @ np.abs(Phi))
        self.assertTrue(np.all(np.abs(p.Q[:m, :m] - PhiTMPhi) <= bound))
        self.assertTrue(np.all(np.abs(p.Q[m:, m:] - 0.01 * PhiTMPhi) <= 0.01 * bound))
        np.testing.assert_array_equal(p.Q[:m, m:], 0.0)
        np.testing.assert_allclose(p.R, 0.01 * M, rtol=EPS, atol=0)  # one rounded product
        np.testing.assert_array_equal(study.nodal_input, M)

    def test_J_matches_solve_care(self):
        p = self.result.study.problem
        care = beamlqr.solve_care(p.A, p.B, p.Q, p.R)
        self.assertEqual(care.relative_residual, self.result.lqr.relative_residual)
        self.assertLessEqual(abs(self.result.J - p.x0 @ (care.P @ p.x0)),
                             quadratic_form_bound(care.P, p.x0))

    def test_gain_blocks(self):
        blocks = self.result.gain_maps.blocks
        self.assertIsNone(self.result.gain_maps.profiles)
        named = blocks.named()
        self.assertEqual(list(named), ["f_1z", "f_2z", "f_1theta", "f_2theta", "tau_1z",
                                       "tau_2z", "tau_1theta", "tau_2theta"])
        np.testing.assert_array_equal(blocks.nodes, np.arange(1, ELEMENTS))
        # f_1z: the force rows (w DOFs) against the w columns of F_1.
        free = self.result.study.model.free_dof_indices
        w = [free.index(2 * node) for node in blocks.nodes]
        np.testing.assert_array_equal(named["f_1z"],
                                      self.result.lqr_nodal.displacement[np.ix_(w, w)])
        self.assertEqual([s.name for s in self.result.gain_maps.locality], list(named))

    def test_a_band_as_wide_as_the_beam_is_the_lqr(self):
        spec = beamlqr.LqrStudySpec(setup=self.spec.setup,
                                    controller=beamlqr.BandedLqrController(ELEMENTS))
        banded = beamlqr.run_lqr_study(spec)
        self.assertEqual(banded.J_lqr, self.result.J_lqr)
        # As the full band of the trade-off: J is stationary at the LQR gain.
        np.testing.assert_allclose(banded.J / banded.J_lqr, 1.0, rtol=0,
                                   atol=2 * banded.lqr.forward_error_estimate)
        # A narrower band is the trade-off's row of that width.
        spec.controller = beamlqr.BandedLqrController(2)
        (row,) = [b for b in self.result.bands if b.half_width == 2]
        self.assertEqual(beamlqr.run_lqr_study(spec).J / self.result.J_lqr, row.cost_ratio)

    @unittest.skipUnless("BEAMLQR_CLI" in os.environ, "the beamlqr command line is not built")
    def test_the_command_line_reports_the_same_numbers(self):
        summary = run_cli("--layout", "field", "--cost", "l2")
        self.assertEqual(summary["J"], self.result.J)
        self.assertEqual(summary["are"]["relative_residual"], self.result.lqr.relative_residual)
        self.assertEqual([b["J_ratio_to_lqr"] for b in summary["band_tradeoff"]],
                         [b.cost_ratio for b in self.result.bands])


class SpecTest(unittest.TestCase):
    def test_defaults_are_the_library_defaults(self):
        spec = beamlqr.LqrStudySpec()
        self.assertEqual(spec.setup.parameters.elements, 50)
        self.assertEqual(spec.setup.boundary_condition, "clamped-clamped")
        self.assertEqual(spec.setup.layout, beamlqr.NodalLoads())
        self.assertEqual(spec.setup.cost, beamlqr.ModalWeightCost())
        self.assertIsNone(spec.setup.damping)
        self.assertEqual(spec.controller, beamlqr.LqrController())
        self.assertEqual(spec.care.method, "schur")
        self.assertEqual((spec.response.horizon_s, spec.response.samples), (2.0, 2001))
        self.assertEqual(spec.saturation_limit, float("inf"))
        self.assertEqual((spec.deflection_window_s, spec.deflection_window_samples), (0.05, 1001))
        self.assertEqual((spec.cross_check_window_s, spec.cross_check_max_periods,
                          spec.cross_check_samples), (0.02, 400.0, 21))
        self.assertEqual(spec.band_half_widths, [])

    def test_bad_specs_raise_value_error_naming_the_field(self):
        setup = small_setup(layout="point")
        for fields, message in [({"saturation_limit": -1.0}, "saturation limit"),
                                ({"deflection_window_samples": 1}, "deflection window"),
                                ({"band_half_widths": [-1]}, "band half width"),
                                ({"controller": beamlqr.BandedLqrController(-1)}, "half width")]:
            with self.subTest(fields=fields), self.assertRaisesRegex(ValueError, message):
                beamlqr.run_lqr_study(beamlqr.LqrStudySpec(setup=setup, **fields))
        with self.assertRaisesRegex(ValueError, "point forces"):  # no int u^2 dx for them
            beamlqr.run_lqr_study(beamlqr.LqrStudySpec(setup=small_setup(layout="point",
                                                                         cost="l2")))
        with self.assertRaisesRegex(ValueError, "damping"):  # beside the parameters' ratio 5e-5
            beamlqr.make_beam_study(small_setup(damping=beamlqr.DampingModel.modal(1e-3)))
        with self.assertRaisesRegex(ValueError, "position"):
            beamlqr.make_beam_study(small_setup(layout=beamlqr.PointForces([1.5])))
        with self.assertRaisesRegex(ValueError, "^controller: .*'pid'"):
            beamlqr.LqrStudySpec(controller="pid")
        with self.assertRaisesRegex(TypeError, "^controller must be"):
            beamlqr.LqrStudySpec(controller=3)

    def test_the_run_releases_the_gil(self):
        spec = beamlqr.LqrStudySpec(setup=beamlqr.BeamStudyOptions(
            parameters=beamlqr.BeamParameters(elements=40)))
        # Released, this thread keeps running: no pause of half the call's time.
        pause = gil_check.longest_pause_fraction(lambda: beamlqr.run_lqr_study(spec))
        self.assertLess(pause, 0.5)


if __name__ == "__main__":
    unittest.main()
