"""The FEM controller against the PDE kernels from Python, the two studies of `beamlqr
convergence` (beamlqr/studies/kernel_convergence_study.hpp, kernel_width_study.hpp): the
fitted orders against the orders the derivation predicts (papers/lqr-decentralization/
derivations/fem-kernel.md) and against a fit done here, the exact delta weights, and the width
study's predictions against the infinite beam's closed forms."""
import math
import unittest

import numpy as np

import beamlqr

EPS = np.finfo(float).eps
MESHES = [8, 16, 32]


class KernelConvergenceTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.spec = beamlqr.KernelConvergenceSpec(elements=MESHES, positions=[1 / 3, 0.5],
                                                 costs=["l2", "energy"], truncation=100)
        cls.result = beamlqr.run_kernel_convergence_study(cls.spec)

    def series(self, cost, x0, kernel):
        (found,) = [s for s in self.result.series
                    if s.cost == cost and s.x0 == x0 and s.kernel == kernel]
        return found

    def test_series_order_and_samples(self):
        self.assertEqual([(s.cost, s.x0, s.kernel) for s in self.result.series],
                         [(cost, x0, kernel) for cost in ("l2", "energy") for x0 in (1 / 3, 0.5)
                          for kernel in ("position", "velocity")])
        for s in self.result.series:
            table = s.samples_table()
            np.testing.assert_array_equal(table["elements"], MESHES)
            np.testing.assert_array_equal(table["element_length"], 1.0 / np.array(MESHES))
            np.testing.assert_array_equal(table["max_error"], [e.max_error for e in s.samples])
            # The profiles: 401 uniform points, x0 inserted where it is not one (1/3).
            self.assertEqual(s.profile_points.size, 401 if s.x0 == 0.5 else 402)
            self.assertEqual(s.fem_profiles.shape, (s.profile_points.size, len(MESHES)))
            self.assertIn(s.x0, s.profile_points)
        np.testing.assert_array_equal(self.result.timings["elements"], MESHES)

    def test_off_the_nodes_the_kernels_converge_as_h3_and_h3_5(self):
        for cost in ("l2", "energy"):
            for kernel in ("position", "velocity"):
                s = self.series(cost, 1 / 3, kernel)
                with self.subTest(cost=cost, kernel=kernel):
                    # The Hermite interpolant misses the jump of the Green's function's third
                    # derivative at x0 by O(h^3) on one element: max error ~ h^3, L2 error ~
                    # h^3 sqrt(h). The ratios of successive errors tend to 2^p with O(h)
                    # corrections: at h <= 1/8 the fitted order is within 0.1 of p.
                    self.assertAlmostEqual(s.max_error_order, 3.0, delta=0.1)
                    self.assertAlmostEqual(s.l2_error_order, 3.5, delta=0.1)
                    table = s.samples_table()
                    self.assertTrue(np.all(table["in_fit"]))
                    self.assertTrue(np.all(np.abs(table["max_error_offset"]) < 1.0))
                    # The reported order is the least-squares slope of log error on log h,
                    # fitted here by NumPy: the same slope of three points to a few roundings.
                    h = table["element_length"]
                    for errors, order in ((table["max_error"], s.max_error_order),
                                          (table["l2_error"], s.l2_error_order)):
                        self.assertEqual(beamlqr.fitted_convergence_order(h, errors), order)
                        np.testing.assert_allclose(np.polyfit(np.log(h), np.log(errors), 1)[0],
                                                   order, rtol=64 * EPS)
                    # The analytic limit is converged far below the finest FEM error.
                    self.assertLessEqual(s.limit_change, 100 * EPS * s.reference_scale)
                    self.assertLess(s.limit_change, table["max_error"][-1] / 1e6)

    def test_at_a_node_the_greens_part_is_exact(self):
        for cost in ("l2", "energy"):
            for kernel in ("position", "velocity"):
                at_node = self.series(cost, 0.5, kernel).samples_table()["max_error"]
                off_node = self.series(cost, 1 / 3, kernel).samples_table()["max_error"]
                with self.subTest(cost=cost, kernel=kernel):
                    # What is left is the smooth remainder of weight O(gamma^-3) and rounding:
                    # three decades below the off-node error on every mesh.
                    self.assertTrue(np.all(at_node < off_node / 1e3))

    def test_delta_weights(self):
        # w_inf of the symbol: L2 position 0, velocity 1; energy position 1/2, velocity sqrt(2).
        exact = {("l2", "position"): 0.0, ("l2", "velocity"): 1.0,
                 ("energy", "position"): 0.5, ("energy", "velocity"): math.sqrt(2.0)}
        for s in self.result.series:
            with self.subTest(cost=s.cost, kernel=s.kernel, x0=s.x0):
                self.assertEqual(s.delta_weight, exact[(s.cost, s.kernel)])
                # w_h - w_inf = sum (f_n - w_inf) omega_n^2 / sum omega_n^2 = O(h^4); within
                # 0.15 of 4 at h <= 1/8 (the next term is relative O(h)).
                self.assertAlmostEqual(s.delta_weight_order, 4.0, delta=0.15)
                table = s.samples_table()
                np.testing.assert_array_equal(
                    table["delta_weight_error"],
                    np.abs(table["fitted_delta_weight"] - s.delta_weight))

    def test_spec(self):
        defaults = beamlqr.KernelConvergenceSpec()
        self.assertEqual(defaults.elements, [10, 20, 40, 80, 160, 320])
        self.assertEqual(defaults.positions, [0.5, 1 / 3])
        self.assertEqual(defaults.costs, ["l2", "energy"])
        self.assertEqual((defaults.truncation, defaults.quadrature_points,
                          defaults.profile_points), (400, 4, 401))
        defaults.validate()
        self.assertEqual(self.result.spec.elements, MESHES)
        for fields, message in [({"elements": [20, 10]}, "strictly increasing"),
                                ({"positions": [1.0]}, "position"),
                                ({"truncation": 0}, "truncation"),
                                ({"memory_limit_bytes": 1e6}, "limit")]:
            spec = beamlqr.KernelConvergenceSpec(**fields)
            with self.subTest(fields=fields), self.assertRaisesRegex(ValueError, message):
                spec.validate()
            with self.assertRaisesRegex(ValueError, message):
                beamlqr.run_kernel_convergence_study(spec)
        with self.assertRaisesRegex(ValueError, "^costs: .*'state'"):
            beamlqr.KernelConvergenceSpec(costs=["state"])


class KernelWidthTest(unittest.TestCase):
    """c = 1e-12: lambda = 31.6, a kernel 0.1 wide at the middle of the beam."""

    @classmethod
    def setUpClass(cls):
        cls.c = 1e-12
        cls.result = beamlqr.run_kernel_width_study(beamlqr.KernelWidthSpec(
            control_weights=[cls.c], fem_elements=160, grid_points=4001))

    def test_prediction_is_the_infinite_beams_closed_form(self):
        (sample,) = self.result.samples
        predicted = sample.predicted
        lam = self.c**(-1 / 8)
        np.testing.assert_allclose(predicted["lambda"], lam, rtol=4 * EPS)
        np.testing.assert_allclose(predicted["decay_rate"], lam * math.sin(math.pi / 8),
                                   rtol=8 * EPS)
        np.testing.assert_allclose(predicted["wavenumber"], lam * math.cos(math.pi / 8),
                                   rtol=8 * EPS)
        # K_p(0) = lambda^5 Gamma(1/8) Gamma(3/8) / (10 pi^(3/2)): a dozen roundings.
        peak = lam**5 * math.gamma(1 / 8) * math.gamma(3 / 8) / (10 * math.pi**1.5)
        np.testing.assert_allclose(predicted["peak"], peak, rtol=16 * EPS)
        # The FWHM: the kernel at half the width is half the peak, to the quadrature's
        # accuracy (1e-10 relative, infinite_beam_position_kernel).
        half = beamlqr.infinite_beam_position_kernel(predicted["fwhm"] / 2, self.c)
        np.testing.assert_allclose(half, predicted["peak"] / 2, rtol=1e-9)
        self.assertEqual(sample.truncation, math.ceil(4 * lam) + 40)
        self.assertEqual(beamlqr.KernelWidthSpec.truncation(self.c), sample.truncation)

    def test_the_clamped_beam_follows_the_prediction(self):
        (sample,) = self.result.samples
        predicted = sample.predicted
        # At x0 = 1/2 the kernels differ from the infinite beam's by the waves reflected at
        # the clamps, decayed by exp(-alpha) = 5.6e-6 on the way there and back; the FEM's
        # discretisation error at 160 elements is smaller still: 1e-4 covers both with room.
        for shape in (sample.analytic, sample.fem):
            np.testing.assert_allclose(shape.fwhm, predicted["fwhm"], rtol=1e-4)
            np.testing.assert_allclose(shape.peak, predicted["peak"], rtol=1e-4)
        (i,) = np.flatnonzero(self.result.points == 0.5)
        self.assertEqual(sample.analytic.peak, self.result.analytic_profiles[i, 0])
        self.assertEqual(sample.fem.peak, self.result.fem_profiles[i, 0])
        # The tail reaches the clamps before three extrema can be fitted.
        self.assertLess(sample.analytic.tail["extrema"], 3)
        self.assertTrue(math.isnan(sample.analytic.tail["decay_rate"]))

    def test_spec(self):
        defaults = beamlqr.KernelWidthSpec()
        self.assertEqual(defaults.control_weights, [1e-24, 1e-22, 1e-20, 1e-18, 1e-16, 1e-14,
                                                    1e-12, 1e-10, 1e-8, 1e-6, 1e-4, 1e-2, 1.0])
        self.assertEqual((defaults.x0, defaults.fem_elements, defaults.grid_points),
                         (0.5, 320, 10001))
        with self.assertRaisesRegex(ValueError, "x0"):
            beamlqr.KernelWidthSpec(x0=1.5).validate()
        with self.assertRaisesRegex(ValueError, "control weight"):
            beamlqr.run_kernel_width_study(beamlqr.KernelWidthSpec(control_weights=[0.0]))


if __name__ == "__main__":
    unittest.main()
