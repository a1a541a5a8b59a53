"""beamlqr.kalman_filter and beamlqr.lqe beside scipy.linalg.solve_continuous_are on the
transposed data: agreement on well-conditioned filters, the cross-intensity, python-control's
(L, P, E) order, the 50-element beam with point sensors, the LQG assembly in closed form, and
the errors (beamlqr/control/kalman_filter.hpp, lqg.hpp)."""
import math
import unittest

import numpy as np
import scipy.linalg

import beamlqr

EPS = np.finfo(float).eps
# The refinement stops at 4 eps or at a step that gains less than 4-fold: 4 x 4 eps at most.
ROUND_OFF_RESIDUAL = 4 * 4 * EPS
# A condition estimate is a lower bound (power method): the first-order bound
# |dP|/|P| <= cond * residual is taken with a factor 10 of safety (as test_scipy_agreement).
ESTIMATE_SAFETY = 10.0


def random_filter(rng, n, q, p):
    """A well-conditioned random filter: the eigenvalues of A within distance 1 of -2, G and C
    of order one, W >= I and V >= I."""
    A = rng.standard_normal((n, n)) / n**0.5 - 2 * np.eye(n)
    G = rng.standard_normal((n, q))
    C = rng.standard_normal((p, n))
    F = rng.standard_normal((q, q)) / q**0.5
    W = F @ F.T + np.eye(q)
    H = rng.standard_normal((p, p)) / p**0.5
    V = H @ H.T + np.eye(p)
    return A, G, C, W, V


def scipy_filter(A, G, C, W, V, N=None):
    """SciPy's P of the filter equation: the regulator of the transposed data."""
    Q = G @ W @ G.T
    Q = (Q + Q.T) / 2
    return scipy.linalg.solve_continuous_are(A.T, C.T, Q, V, s=None if N is None else G @ N)


class ScipyAgreementTest(unittest.TestCase):
    def test_random_filters_agree_to_the_accuracy_of_both(self):
        rng = np.random.default_rng(2027)
        for n, q, p in [(2, 1, 1), (4, 2, 2), (8, 3, 2), (16, 4, 5), (30, 6, 4)]:
            with self.subTest(n=n, q=q, p=p):
                A, G, C, W, V = random_filter(rng, n, q, p)
                ours = beamlqr.kalman_filter(A, G, C, W, V)
                theirs = scipy_filter(A, G, C, W, V)
                Q = G @ W @ G.T
                theirs_residual = beamlqr.care_relative_residual(A.T, C.T, (Q + Q.T) / 2, V,
                                                                 (theirs + theirs.T) / 2)
                self.assertEqual(ours.dual.info, "success")
                self.assertLessEqual(ours.dual.relative_residual, ROUND_OFF_RESIDUAL)
                asymmetry = np.linalg.norm(theirs - theirs.T) / np.linalg.norm(theirs)
                tolerance = (ESTIMATE_SAFETY * ours.dual.condition_estimate *
                             (ours.dual.relative_residual + theirs_residual + EPS) + asymmetry)
                difference = np.linalg.norm(ours.P - theirs) / np.linalg.norm(ours.P)
                self.assertLessEqual(difference, tolerance)
                # Not vacuous: with condition numbers of 3 to 2e3 (the noise G W G^T has rank
                # q < n), at most some 1e5 eps.
                self.assertLess(tolerance, 1e6 * EPS)
                # The gain is P C^T V^-1, and E the eigenvalues of A - L C.
                gain = np.linalg.solve(V, C @ ours.P).T
                np.testing.assert_allclose(ours.L, gain, rtol=0,
                                           atol=tolerance * np.abs(gain).max())
                poles = np.linalg.eigvals(A - ours.L @ C)
                self.assertTrue(np.all(ours.E.real < 0))
                np.testing.assert_allclose(np.sort_complex(ours.E), np.sort_complex(poles),
                                           rtol=0, atol=1e3 * EPS * np.abs(poles).max())

    def test_cross_intensity_agrees_with_scipy_s(self):
        rng = np.random.default_rng(8)
        A, G, C, W, V = random_filter(rng, 6, 3, 2)
        N = 0.1 * rng.standard_normal((3, 2))
        ours = beamlqr.kalman_filter(A, G, C, W, V, N)
        theirs = scipy_filter(A, G, C, W, V, N)
        tolerance = ESTIMATE_SAFETY * ours.dual.condition_estimate * 64 * EPS
        difference = np.linalg.norm(ours.P - theirs) / np.linalg.norm(ours.P)
        self.assertLessEqual(difference, tolerance)
        gain = np.linalg.solve(V, C @ ours.P + (G @ N).T).T
        np.testing.assert_allclose(ours.L, gain, rtol=0, atol=tolerance * np.abs(gain).max())


class LqeTest(unittest.TestCase):
    def test_python_control_order_and_the_double_integrator(self):
        # Force noise w on a double integrator, position sensor with noise v: L = [sqrt2 r, r^2],
        # r = (w / v)^(1/4), poles r (-1 +- i) / sqrt2 (tests/control/kalman_filter_test.cpp).
        A = np.array([[0.0, 1.0], [0.0, 0.0]])
        G = np.array([[0.0], [1.0]])
        C = np.array([[1.0, 0.0]])
        w, v = 16.0, 0.25
        L, P, E = beamlqr.lqe(A, G, C, [[w]], [[v]])
        r = (w / v) ** 0.25
        tolerance = 64 * EPS  # the C++ tests' closed-form tolerance, relative
        np.testing.assert_allclose(L[:, 0], [math.sqrt(2) * r, r * r], rtol=tolerance, atol=0)
        np.testing.assert_allclose(np.sort_complex(E),
                                   r / math.sqrt(2) * np.array([-1 - 1j, -1 + 1j]), rtol=0,
                                   atol=tolerance * r)
        result = beamlqr.kalman_filter(A, G, C, [[w]], [[v]])
        np.testing.assert_array_equal(L, result.L)
        np.testing.assert_array_equal(P, result.P)
        np.testing.assert_array_equal(E, result.E)
        self.assertEqual(L.shape, (2, 1))
        self.assertIn("kalman filter", result.report())
        self.assertIn("KalmanResult", repr(result))
        self.assertFalse(result.L.flags.writeable)

    def test_filter_is_solve_care_on_the_dual_bit_for_bit(self):
        problem = beamlqr.make_lqr_problem("point", beamlqr.BeamParameters(elements=10))
        n = problem.A.shape[0]
        regulator = beamlqr.solve_care(problem.A, problem.B, problem.Q, problem.R)
        filt = beamlqr.kalman_filter(problem.A.T, np.eye(n), problem.B.T, problem.Q, problem.R)
        np.testing.assert_array_equal(filt.P, regulator.P)
        np.testing.assert_array_equal(filt.L, regulator.gain.T)
        self.assertEqual(filt.dual.relative_residual, regulator.relative_residual)

    def test_options_reach_the_solver(self):
        A, G, C, W, V = random_filter(np.random.default_rng(3), 4, 2, 2)
        result = beamlqr.kalman_filter(A, G, C, W, V,
                                       options=beamlqr.CareOptions(method="sign-function",
                                                                   estimate_condition=False))
        self.assertEqual(result.dual.method, "sign-function")
        self.assertEqual(result.dual.estimate_status, "not-requested")


class BeamFilterTest(unittest.TestCase):
    def test_fifty_element_beam_with_collocated_point_sensors(self):
        # Force noise at the paper's three actuator points and a displacement and a velocity
        # sensor at each: for mass-normalised modes the point force's modal input is the
        # lower half of B, and the sensors read its transpose (loads.hpp).
        problem = beamlqr.make_lqr_problem("point")
        n = problem.A.shape[0]
        m = n // 2
        rows = problem.B[m:].T
        zero = np.zeros_like(rows)
        C = np.block([[rows, zero], [zero, rows]])
        # The intensities of tests/control/kalman_filter_test.cpp: 1e-6 N^2 s of force noise,
        # 1e-12 m^2 s and 1e-8 (m/s)^2 s of sensor noise (a W / V 1e6 times higher makes the
        # filter's condition ~ 1e16).
        V = np.diag([1e-12] * 3 + [1e-8] * 3)
        W = 1e-6 * np.eye(3)
        ours = beamlqr.kalman_filter(problem.A, problem.B, C, W, V)
        self.assertEqual(ours.dual.info, "success")
        self.assertLessEqual(ours.dual.relative_residual, ROUND_OFF_RESIDUAL)
        self.assertGreater(ours.dual.stability_margin, 0.0)
        self.assertTrue(np.all(ours.E.real < 0))
        Q = problem.B @ W @ problem.B.T
        try:
            theirs = scipy_filter(problem.A, problem.B, C, W, V)
            residual = beamlqr.care_relative_residual(problem.A.T, C.T, (Q + Q.T) / 2, V,
                                                      (theirs + theirs.T) / 2)
            report = f"{residual:.2e}"
        except (np.linalg.LinAlgError, ValueError) as error:
            report = f"failed ({error})"
        # Reported, not asserted: SciPy's residual on this stiff problem.
        print(f"\n50-element filter: beamlqr relative residual "
              f"{ours.dual.relative_residual:.2e}, SciPy {report}")


class LqgTest(unittest.TestCase):
    def test_double_integrator_in_closed_form(self):
        # Q = I, R = 1: K = [1, sqrt3], P_c = [[sqrt3, 1], [1, sqrt3]]; force noise w, position
        # noise v: P_f from p12 = sqrt(w v), p11 = sqrt(2 v p12), p22 = p11 p12 / v. The cost
        # tr(P_c G W G^T) + tr(P_f K^T R K) = sqrt3 w + p11 + 2 sqrt3 p12 + 3 p22.
        A = np.array([[0.0, 1.0], [0.0, 0.0]])
        B = np.array([[0.0], [1.0]])
        C = np.array([[1.0, 0.0]])
        w, v = 1.0, 0.25
        result = beamlqr.lqg(A, B, B, C, np.eye(2), np.eye(1), [[w]], [[v]])
        s3 = math.sqrt(3.0)
        p12 = math.sqrt(w * v)
        p11 = math.sqrt(2 * v * p12)
        p22 = p11 * p12 / v
        J = s3 * w + p11 + 2 * s3 * p12 + 3 * p22
        K, L = result.regulator.gain, result.filter.L
        np.testing.assert_array_equal(result.controller_A, A - B @ K - L @ C)
        np.testing.assert_array_equal(result.controller_B, L)
        np.testing.assert_array_equal(result.controller_C, -K)
        # Each form within its own estimates (the C++ test's tolerances) and 64 eps of rounding.
        self.assertLessEqual(abs(result.cost_from_riccati - J),
                             (result.regulator.forward_error_estimate +
                              result.filter.dual.forward_error_estimate + 64 * EPS) * J)
        self.assertLessEqual(abs(result.cost - J), (result.cost_error_estimate + 64 * EPS) * J)
        # The poles of a 4 x 4 loop with distinct, well-separated eigenvalues: the union to a
        # few hundred eps of ||Acl||.
        union = np.concatenate([result.regulator.closed_loop_poles, result.filter.E])
        np.testing.assert_allclose(np.sort_complex(result.closed_loop_poles),
                                   np.sort_complex(union), rtol=0,
                                   atol=256 * EPS * np.linalg.norm(result.closed_loop))
        self.assertLessEqual(result.separation_defect,
                             256 * EPS * np.linalg.norm(result.closed_loop))

    def test_undetectable_plant_raises(self):
        with self.assertRaises(beamlqr.NumericalError):
            beamlqr.lqg(np.diag([1.0, -1.0]), np.eye(2), np.eye(2), [[0.0, 1.0]], np.eye(2),
                        np.eye(2), np.eye(2), [[1.0]])


class ErrorTest(unittest.TestCase):
    def setUp(self):
        self.A = np.array([[0.0, 1.0], [-1.0, -0.1]])
        self.G = np.array([[0.0], [1.0]])
        self.C = np.array([[1.0, 0.0]])

    def test_bad_input_names_the_filter_argument(self):
        with self.assertRaisesRegex(ValueError, "V"):
            beamlqr.kalman_filter(self.A, self.G, self.C, [[1.0]], np.eye(2))
        with self.assertRaisesRegex(ValueError, "W"):
            beamlqr.kalman_filter(self.A, self.G, self.C, np.eye(2), [[1.0]])
        with self.assertRaisesRegex(ValueError, "V .*not positive definite"):
            beamlqr.kalman_filter(self.A, self.G, self.C, [[1.0]], [[0.0]])
        with self.assertRaisesRegex(ValueError, "W is not symmetric"):
            beamlqr.kalman_filter(self.A, np.eye(2), self.C, [[1.0, 0.5], [0.0, 1.0]], [[1.0]])
        with self.assertRaisesRegex(ValueError, "N"):
            beamlqr.kalman_filter(self.A, self.G, self.C, [[1.0]], [[1.0]], np.ones((2, 1)))
        with self.assertRaisesRegex(ValueError, "C"):
            beamlqr.lqe(self.A, self.G, np.ones((1, 3)), [[1.0]], [[1.0]])
        with self.assertRaises(TypeError):
            beamlqr.lqe(self.A, None, self.C, [[1.0]], [[1.0]])

    def test_undetectable_pair_has_no_filter(self):
        A = np.diag([1.0, -1.0])
        with self.assertRaises(beamlqr.NumericalError):
            beamlqr.lqe(A, np.eye(2), np.array([[0.0, 1.0]]), np.eye(2), [[1.0]])


if __name__ == "__main__":
    unittest.main()
