"""solve_care, lqr, the Lyapunov solver and static_gain_cost from Python: closed forms,
residuals and the round trip of every result field (beamlqr/control/care.hpp, lyapunov.hpp)."""
import math
import unittest

import numpy as np

import beamlqr

EPS = np.finfo(float).eps
# The C++ tests' closed-form tolerance: a few dozen roundings of O(1) entries.
CLOSED_FORM_TOLERANCE = 64 * EPS


def double_integrator():
    """x'' = u with Q = I, R = 1: K = [1, sqrt 3], P = [[sqrt 3, 1], [1, sqrt 3]]."""
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    return A, B, np.eye(2), np.eye(1)


class SolveCareTest(unittest.TestCase):
    def test_double_integrator_closed_form(self):
        result = beamlqr.solve_care(*double_integrator())
        s3 = math.sqrt(3.0)
        np.testing.assert_allclose(result.P, [[s3, 1.0], [1.0, s3]], rtol=0,
                                   atol=CLOSED_FORM_TOLERANCE * s3)
        np.testing.assert_allclose(result.gain, [[1.0, s3]], rtol=0,
                                   atol=CLOSED_FORM_TOLERANCE * s3)
        # A - B K has the characteristic polynomial s^2 + sqrt(3) s + 1.
        np.testing.assert_allclose(np.sort_complex(result.closed_loop_poles),
                                   np.sort_complex(np.roots([1.0, s3, 1.0])), rtol=0,
                                   atol=CLOSED_FORM_TOLERANCE)
        self.assertEqual(result.info, "success")
        self.assertEqual(result.info_detail, "")
        self.assertEqual(result.method, "schur")
        self.assertEqual(result.estimate_status, "estimated")
        self.assertLessEqual(result.relative_residual, CLOSED_FORM_TOLERANCE)
        self.assertGreater(result.stability_margin, 0.0)
        self.assertTrue(math.isfinite(result.condition_estimate))
        self.assertTrue(math.isfinite(result.forward_error_estimate))
        self.assertEqual(result.fallback_reason, "")
        self.assertIn("schur", result.report())
        self.assertIn("CareResult", repr(result))

    def test_result_arrays_are_float64_read_only_views(self):
        result = beamlqr.solve_care(*double_integrator())
        for name in ("P", "gain"):
            array = getattr(result, name)
            self.assertEqual(array.dtype, np.float64, name)
            self.assertFalse(array.flags.writeable, name)
        self.assertEqual(result.closed_loop_poles.dtype, np.complex128)
        self.assertEqual(result.P.shape, (2, 2))
        self.assertEqual(result.gain.shape, (1, 2))

    def test_every_method_solves_the_double_integrator(self):
        for method in ("schur", "sign-function", "doubling"):
            with self.subTest(method=method):
                result = beamlqr.solve_care(*double_integrator(), method=method)
                self.assertEqual(result.method, method)
                self.assertEqual(result.info, "success")
                self.assertLessEqual(result.relative_residual, CLOSED_FORM_TOLERANCE)
                if method != "schur":
                    self.assertGreater(result.iterations, 0)

    def test_options_reach_the_solver(self):
        unestimated = beamlqr.solve_care(*double_integrator(), estimate_condition=False)
        self.assertEqual(unestimated.estimate_status, "not-requested")
        self.assertTrue(math.isnan(unestimated.condition_estimate))
        limited = beamlqr.solve_care(*double_integrator(), method="sign-function",
                                     max_iterations=1)
        self.assertEqual(limited.info, "no-convergence")
        unrefined = beamlqr.solve_care(*double_integrator(), max_refinement_steps=0)
        self.assertEqual(unrefined.refinement_steps, 0)
        unbalanced = beamlqr.solve_care(*double_integrator(), balance=False)
        self.assertEqual(unbalanced.info, "success")
        # A forward-error bound below the estimate turns the proven solution into an issue.
        strict = beamlqr.solve_care(*double_integrator(), max_forward_error=1e-300)
        self.assertEqual(strict.info, "numerical-issue")
        self.assertIn("max_forward_error", strict.info_detail)
        options = beamlqr.CareOptions(fallback_to_schur=True, max_forward_error=0.5)
        self.assertTrue(options.fallback_to_schur)
        self.assertEqual(options.max_forward_error, 0.5)
        self.assertFalse(beamlqr.CareOptions().fallback_to_schur)

    def test_fallback_to_schur_is_explicit(self):
        # An undamped oscillator that no input reaches: the doubling iteration breaks down and
        # says it cannot tell; with the fallback, balanced Schur names the missing solution.
        A = np.array([[0.0, 1.0], [-1.0, 0.0]])
        B, Q, R = np.zeros((2, 1)), np.eye(2), np.eye(1)
        with self.assertRaisesRegex(beamlqr.NumericalError, "cannot tell"):
            beamlqr.solve_care(A, B, Q, R, method="doubling")
        with self.assertRaisesRegex(beamlqr.NumericalError, "no stabilizing solution"):
            beamlqr.solve_care(A, B, Q, R, method="doubling", fallback_to_schur=True)

    def test_cross_term_is_the_shifted_problem(self):
        # x'Qx + 2x'Nu + u'Ru equals the problem with A - B R^-1 N', Q - N R^-1 N' and the
        # gain shifted by R^-1 N' (both solved to round-off: the tolerance is a few eps
        # times the condition of this well-conditioned problem).
        A, B, Q, R = double_integrator()
        N = np.array([[0.1], [0.2]])
        with_n = beamlqr.solve_care(A, B, Q, R, N)
        shifted = beamlqr.solve_care(A - B @ N.T, B, Q - N @ N.T, R)
        tolerance = 16 * EPS * with_n.condition_estimate
        np.testing.assert_allclose(with_n.P, shifted.P, rtol=tolerance, atol=0)
        np.testing.assert_allclose(with_n.gain, shifted.gain + N.T, rtol=tolerance,
                                   atol=tolerance)

    def test_care_relative_residual_is_the_result_s_measure(self):
        A, B, Q, R = double_integrator()
        result = beamlqr.solve_care(A, B, Q, R)
        self.assertEqual(beamlqr.care_relative_residual(A, B, Q, R, result.P),
                         result.relative_residual)
        # A wrong P has an O(1) residual.
        self.assertGreater(beamlqr.care_relative_residual(A, B, Q, R, np.eye(2)), 0.1)


class ScalingTest(unittest.TestCase):
    """The CARE is homogeneous: scaled data give the scaled solution, or a named refusal."""

    def test_every_scaling_of_the_data_gives_the_scaled_solution(self):
        A, B, Q, R = double_integrator()
        base = beamlqr.solve_care(A, B, Q, R)
        # All four by 2^k leaves P unchanged; Q and R by 2^k scale it by 2^k. Multiples of
        # 64 are the solver's scaling quantum: the scaled equation is then bit-identical.
        for k in range(-960, 961, 64):
            c = math.ldexp(1.0, k)
            same = beamlqr.solve_care(c * A, c * B, c * Q, c * R)
            self.assertEqual(same.info, "success")
            np.testing.assert_array_equal(same.P, base.P)
            weighted = beamlqr.solve_care(A, B, c * Q, c * R)
            self.assertEqual(weighted.info, "success")
            np.testing.assert_array_equal(weighted.P, c * base.P)

    def test_tiny_weights_are_solved_not_taken_for_a_zero_residual(self):
        A = np.array([[0.0, 1.0], [-2.0, -0.1]])
        B = np.array([[0.0], [1.0]])
        result = beamlqr.solve_care(A, B, 1e-150 * np.eye(2), np.array([[1e150]]))
        self.assertEqual(result.info, "success")
        # The control term is 1e-300 relative: P is 1e-150 times the Lyapunov solution.
        expected = 1e-150 * beamlqr.solve_lyapunov(A, np.eye(2))
        self.assertLessEqual(np.max(np.abs(result.P - expected)) / np.max(np.abs(expected)),
                             1e3 * np.finfo(float).eps)
        # At 1e-170 and 1e170 the gain (~1e-340) is below the double range: refused, by name.
        with self.assertRaises(beamlqr.NumericalError) as caught:
            beamlqr.solve_care(A, B, 1e-170 * np.eye(2), np.array([[1e170]]))
        self.assertIn("underflows the double range", str(caught.exception))

    def test_a_precision_limit_is_named_not_taken_for_unstabilizability(self):
        A = np.array([[0.0, 1.0], [-2.0, -0.1]])
        B = np.array([[0.0], [1.0]])
        with self.assertRaises(beamlqr.NumericalError) as caught:
            beamlqr.solve_care(A, B, 1e50 * np.eye(2), np.eye(1))
        self.assertIn("working precision", str(caught.exception))


class LqrTest(unittest.TestCase):
    def test_python_control_order_and_conventions(self):
        A, B, Q, R = double_integrator()
        K, S, E = beamlqr.lqr(A, B, Q, R)
        result = beamlqr.solve_care(A, B, Q, R)
        np.testing.assert_array_equal(K, result.gain)
        np.testing.assert_array_equal(S, result.P)
        np.testing.assert_array_equal(E, result.closed_loop_poles)
        # u = -K x: A - B K is the closed loop whose eigenvalues E are.
        np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(A - B @ K)),
                                   np.sort_complex(E), rtol=0, atol=CLOSED_FORM_TOLERANCE)
        self.assertTrue(K.flags.writeable)  # owned by the caller, as python-control's

    def test_cross_term(self):
        A, B, Q, R = double_integrator()
        N = np.array([[0.1], [0.2]])
        K, S, _ = beamlqr.lqr(A, B, Q, R, N)
        np.testing.assert_array_equal(K, beamlqr.solve_care(A, B, Q, R, N).gain)


class LyapunovTest(unittest.TestCase):
    def test_scalar_closed_form(self):
        # A^T X + X A + Q = 0 with A = -2, Q = 3 is -4 X + 3 = 0: X = 3/4.
        X = beamlqr.solve_lyapunov(np.array([[-2.0]]), np.array([[3.0]]))
        self.assertAlmostEqual(X[0, 0], 0.75, delta=4 * EPS)

    def test_residual_and_scipy_convention(self):
        import scipy.linalg
        rng = np.random.default_rng(18)
        n = 6
        A = rng.standard_normal((n, n)) - 4 * n * np.eye(n)  # Hurwitz by diagonal dominance
        Q = rng.standard_normal((n, n))
        Q = Q @ Q.T
        X = beamlqr.solve_lyapunov(A, Q)
        self.assertLessEqual(beamlqr.lyapunov_relative_residual(A, Q, X), 4 * n * EPS)
        np.testing.assert_array_equal(X, X.T)
        # SciPy solves a X + X a^H = q: the same X with a = A^T, q = -Q. A diagonally
        # dominant A is well conditioned: both agree to a small multiple of n eps.
        reference = scipy.linalg.solve_continuous_lyapunov(A.T, -Q)
        np.testing.assert_allclose(X, reference, rtol=0, atol=64 * n * EPS * np.abs(X).max())

    def test_solver_keeps_the_schur_form_for_many_right_hand_sides(self):
        rng = np.random.default_rng(3)
        n = 5
        A = rng.standard_normal((n, n)) - 3 * n * np.eye(n)  # Hurwitz by diagonal dominance
        solver = beamlqr.LyapunovSolver(A)
        self.assertEqual(solver.size, n)
        U, T = solver.schur_vectors, solver.schur_form
        # A = U T U^T to the backward error of dgees, a few n eps ||A||.
        np.testing.assert_allclose(U @ T @ U.T, A, rtol=0, atol=16 * n * EPS * np.abs(A).max())
        np.testing.assert_allclose(np.sort_complex(solver.eigenvalues()),
                                   np.sort_complex(np.linalg.eigvals(A)), rtol=0,
                                   atol=16 * n * EPS * np.abs(A).max())
        for _ in range(2):
            Q = rng.standard_normal((n, n))
            Q = Q + Q.T
            X = solver.solve(Q)
            self.assertLessEqual(beamlqr.lyapunov_relative_residual(A, Q, X), 4 * n * EPS)
            Y = solver.solve_adjoint(Q)
            self.assertLessEqual(beamlqr.lyapunov_relative_residual(A.T, Q, Y), 4 * n * EPS)
        self.assertGreater(solver.inverse_operator_norm_estimate(), 0.0)
        with self.assertRaisesRegex(ValueError, "Q must have 5 rows"):
            solver.solve(np.eye(4))

    def test_static_gain_cost_of_the_lqr_gain_is_p(self):
        A, B, Q, R = double_integrator()
        K, S, _ = beamlqr.lqr(A, B, Q, R)
        x0 = np.array([1.0, 0.0])
        cost = beamlqr.static_gain_cost(A, B, Q, R, K, x0)
        self.assertTrue(cost.stabilizing)
        np.testing.assert_allclose(cost.X, S, rtol=0, atol=CLOSED_FORM_TOLERANCE * 2)
        self.assertAlmostEqual(cost.J, x0 @ S @ x0, delta=CLOSED_FORM_TOLERANCE * 2)
        unstable = beamlqr.static_gain_cost(A, B, Q, R, np.zeros((1, 2)), x0)
        self.assertFalse(unstable.stabilizing)
        self.assertEqual(unstable.J, math.inf)


if __name__ == "__main__":
    unittest.main()
