"""The studies from Python, spec -> run -> result: the paper's LQR problems and the feedback
kernel study of Figure 2 (beamlqr/studies/)."""
import unittest

import numpy as np

import beamlqr

EPS = np.finfo(float).eps


class LqrProblemTest(unittest.TestCase):
    def test_paper_problems(self):
        point = beamlqr.make_lqr_problem("point")
        self.assertEqual(point.A.shape, (196, 196))  # 98 free DOFs, all modes, x = (q, q')
        self.assertEqual(point.B.shape, (196, 3))  # forces at L/3, L/2, 2L/3
        np.testing.assert_array_equal(point.R, 0.1 * np.eye(3))
        np.testing.assert_array_equal(point.x0[:15], 1e-5)
        np.testing.assert_array_equal(point.x0[15:], 0.0)
        small = beamlqr.make_lqr_problem("distributed", beamlqr.BeamParameters(elements=5))
        self.assertEqual(small.A.shape, (16, 16))
        self.assertEqual(small.B.shape, (16, 8))  # a force and a torque at each free node
        with self.assertRaisesRegex(ValueError, "scenario|sideways"):
            beamlqr.make_lqr_problem("sideways")


class KernelStudyTest(unittest.TestCase):
    def test_spec_round_trip_and_validation(self):
        spec = beamlqr.KernelStudySpec()
        self.assertEqual(spec.truncation_orders, [5, 10, 20, 40, 80, 160])
        self.assertEqual(spec.diagonal_points, [0.1, 0.25, 0.5])
        self.assertEqual(spec.cost, "state")
        spec.cost = "energy"
        self.assertEqual(spec.cost, "energy")
        with self.assertRaisesRegex(ValueError, "cost"):
            spec.cost = "l2"
        bad = beamlqr.KernelStudySpec(diagonal_points=[0.5, 0.5])
        with self.assertRaisesRegex(ValueError, "x0|diagonal"):
            bad.validate()
        with self.assertRaises(ValueError):
            beamlqr.run_kernel_study(bad)

    def test_result_matches_the_analytic_functions(self):
        spec = beamlqr.KernelStudySpec(truncation_orders=[5, 20], diagonal_points=[0.3],
                                       grid_points=101)
        result = beamlqr.run_kernel_study(spec)
        self.assertEqual(result.spec.truncation_orders, [5, 20])
        self.assertAlmostEqual(result.grid_spacing, 0.01, delta=EPS)
        (profiles,) = result.profiles
        self.assertEqual(profiles.x0, 0.3)
        self.assertEqual(profiles.points[profiles.diagonal_index], 0.3)
        np.testing.assert_array_equal(
            profiles.green, beamlqr.clamped_clamped_green_function(0.3, profiles.points))
        self.assertEqual([t.truncation_order for t in profiles.truncations], [5, 20])
        truncation = profiles.truncations[1]
        self.assertEqual([k.kernel for k in truncation.kernels],
                         ["paper", "velocity", "position"])
        paper = truncation.of("paper")
        self.assertIs(type(paper), beamlqr.KernelMeasurement)
        expected = beamlqr.feedback_kernel("paper", 0.3, profiles.points, 20)[0]
        # The same sum of 20 products h_n(x0) w_n h_n(xi) of O(1) terms, possibly grouped
        # differently: 20 roundings of the largest term at most.
        np.testing.assert_allclose(paper.profile, expected, rtol=0,
                                   atol=20 * EPS * np.abs(expected).max())
        self.assertEqual(paper.metrics.peak, paper.profile[profiles.diagonal_index])
        self.assertEqual(paper.delta_weight, 1.0)


if __name__ == "__main__":
    unittest.main()
