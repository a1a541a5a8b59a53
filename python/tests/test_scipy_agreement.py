"""beamlqr.solve_care beside scipy.linalg.solve_continuous_are: agreement where SciPy is
accurate (small, well-conditioned problems), and the 50-element beam of the paper, where
beamlqr's residual is at round-off and SciPy's is only reported."""
import unittest

import numpy as np
import scipy.linalg

import beamlqr

EPS = np.finfo(float).eps
# The refinement stops at 4 eps or at a step that gains less than 4-fold: 4 x 4 eps at most.
ROUND_OFF_RESIDUAL = 4 * 4 * EPS
# A condition estimate is a lower bound (power method, within 15 % on the beam models): the
# first-order bound |dP|/|P| <= cond * residual is taken with a factor 10 of safety.
ESTIMATE_SAFETY = 10.0


def random_problem(rng, n, m):
    """A well-conditioned random CARE: the eigenvalues of A within distance 1 of -2 (circular
    law), so far from the imaginary axis; B of order one; Q >= I and R >= I."""
    A = rng.standard_normal((n, n)) / n**0.5 - 2 * np.eye(n)
    B = rng.standard_normal((n, m))
    F = rng.standard_normal((n, n)) / n**0.5
    Q = F @ F.T + np.eye(n)
    G = rng.standard_normal((m, m)) / m**0.5
    R = G @ G.T + np.eye(m)
    return A, B, Q, R


class WellConditionedAgreementTest(unittest.TestCase):
    def test_random_problems_agree_to_the_accuracy_of_both(self):
        rng = np.random.default_rng(2026)
        for n, m in [(2, 1), (4, 2), (8, 3), (16, 4), (30, 5)]:
            with self.subTest(n=n, m=m):
                A, B, Q, R = random_problem(rng, n, m)
                ours = beamlqr.solve_care(A, B, Q, R)
                theirs = scipy.linalg.solve_continuous_are(A, B, Q, R)
                theirs_residual = beamlqr.care_relative_residual(A, B, Q, R,
                                                                 (theirs + theirs.T) / 2)
                self.assertEqual(ours.info, "success")
                self.assertLessEqual(ours.relative_residual, ROUND_OFF_RESIDUAL)
                # Each solution's forward error is at most cond x its backward error (first
                # order); their difference at most the sum, with the estimate's safety factor.
                # SciPy's P is not exactly symmetric: its asymmetry is a further error of it.
                asymmetry = np.linalg.norm(theirs - theirs.T) / np.linalg.norm(theirs)
                tolerance = (ESTIMATE_SAFETY * ours.condition_estimate *
                             (ours.relative_residual + theirs_residual + EPS) + asymmetry)
                difference = np.linalg.norm(ours.P - theirs) / np.linalg.norm(ours.P)
                self.assertLessEqual(difference, tolerance)
                # Not vacuous: with condition numbers of 10 to 100, a few thousand eps.
                self.assertLess(tolerance, 1e5 * EPS)

    def test_cross_term_agrees_with_scipy_s(self):
        rng = np.random.default_rng(7)
        A, B, Q, R = random_problem(rng, 6, 2)
        N = 0.1 * rng.standard_normal((6, 2))
        ours = beamlqr.solve_care(A, B, Q, R, N)
        theirs = scipy.linalg.solve_continuous_are(A, B, Q, R, s=N)
        tolerance = ESTIMATE_SAFETY * ours.condition_estimate * 64 * EPS
        difference = np.linalg.norm(ours.P - theirs) / np.linalg.norm(ours.P)
        self.assertLessEqual(difference, tolerance)


class StiffBeamTest(unittest.TestCase):
    def test_fifty_element_beam(self):
        for scenario in ("point", "nodal"):
            with self.subTest(scenario=scenario):
                problem = beamlqr.make_lqr_problem(scenario)
                ours = beamlqr.solve_care(problem.A, problem.B, problem.Q, problem.R)
                self.assertEqual(ours.info, "success")
                self.assertLessEqual(ours.relative_residual, ROUND_OFF_RESIDUAL)
                self.assertTrue(np.all(ours.closed_loop_poles.real < 0))
                try:
                    theirs = scipy.linalg.solve_continuous_are(problem.A, problem.B, problem.Q,
                                                               problem.R)
                    residual = beamlqr.care_relative_residual(
                        problem.A, problem.B, problem.Q, problem.R, (theirs + theirs.T) / 2)
                    report = f"{residual:.2e}"
                except (np.linalg.LinAlgError, ValueError) as error:
                    report = f"failed ({error})"
                # Reported, not asserted: SciPy's residual on this stiff problem.
                print(f"\n50 elements, {scenario}: beamlqr relative residual "
                      f"{ours.relative_residual:.2e}, SciPy {report}")


if __name__ == "__main__":
    unittest.main()
