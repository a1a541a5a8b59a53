"""The analytic beam from Python: roots, modes, kernels and the Green's function, element-wise
over NumPy arrays (beamlqr/analytic/)."""
import math
import unittest

import numpy as np

import beamlqr

EPS = np.finfo(float).eps
# k_1 of cos k cosh k = 1 to 16 digits (Blevins, Formulas for Natural Frequency, Table 8-1).
K1 = 4.730040744862704


class SpectrumTest(unittest.TestCase):
    def test_first_root_and_the_characteristic_equation(self):
        self.assertAlmostEqual(beamlqr.clamped_clamped_root(1), K1, delta=4 * EPS * K1)
        roots = beamlqr.clamped_clamped_roots(8)
        self.assertEqual(roots.shape, (8,))
        self.assertEqual(roots.dtype, np.float64)
        self.assertTrue(np.all(np.diff(roots) > 0))
        # 1 - cos k cosh k = 0 evaluated near the root: the rounding of k alone moves it
        # by |d/dk (cos k cosh k)| eps k ~ cosh k eps k.
        for k in roots[:4]:
            self.assertLessEqual(abs(1 - math.cos(k) * math.cosh(k)),
                                 8 * math.cosh(k) * k * EPS)
        # The asymptote (n + 1/2) pi, to within sech((n + 1/2) pi).
        n = np.arange(1, 9)
        np.testing.assert_allclose(roots, (n + 0.5) * math.pi, rtol=0, atol=2 * math.exp(-4.5))

    def test_sigma_is_element_wise(self):
        k = np.array([[5.0, 10.0], [20.0, 40.0]])
        sigma = beamlqr.clamped_clamped_sigma(k)
        self.assertEqual(sigma.shape, k.shape)
        expected = (np.cosh(k) - np.cos(k)) / (np.sinh(k) - np.sin(k))
        np.testing.assert_allclose(sigma, expected, rtol=16 * EPS)
        self.assertIsInstance(beamlqr.clamped_clamped_sigma(5.0), float)
        with self.assertRaisesRegex(ValueError, "clamped_clamped_sigma"):
            beamlqr.clamped_clamped_sigma(0.5)


class ModeTest(unittest.TestCase):
    def test_boundary_conditions_and_shape(self):
        mode = beamlqr.ClampedClampedMode(3)
        self.assertEqual(mode.index, 3)
        self.assertEqual(mode.normalization, "mass")
        self.assertEqual(mode.norm_squared, 1.0)
        x = np.linspace(0.0, 1.0, 11)
        h, h1, h2, h3 = mode.derivatives(x)
        for array in (h, h1, h2, h3):
            self.assertEqual(array.shape, x.shape)
        np.testing.assert_array_equal(h, mode.value(x))
        # Clamped ends: h = h' = 0, to the rounding of terms of size k^j (j-th derivative).
        k = mode.wavenumber
        for value, scale in ((h[0], 1), (h[-1], 1), (h1[0], k), (h1[-1], k)):
            self.assertLessEqual(abs(value), 16 * scale * EPS)

    def test_unit_norm_by_quadrature(self):
        # Gauss-Legendre with 40 points integrates h_2^2 (entire, k_2 = 7.85) to round-off.
        nodes, weights = np.polynomial.legendre.leggauss(40)
        x = (nodes + 1) / 2
        for normalization, expected in (("mass", 1.0), ("paper", None)):
            mode = beamlqr.ClampedClampedMode(2, normalization)
            norm = 0.5 * np.sum(weights * mode.value(x) ** 2)
            self.assertAlmostEqual(norm, expected or mode.norm_squared, delta=64 * EPS)

    def test_bad_arguments(self):
        with self.assertRaises(ValueError):
            beamlqr.ClampedClampedMode(0)
        with self.assertRaisesRegex(ValueError, "normalization"):
            beamlqr.ClampedClampedMode(1, "max")
        # One ModeNormalization for both beams: the analytic modes have no nodal maximum.
        with self.assertRaisesRegex(ValueError, "unit-max normalization applies to the finite"):
            beamlqr.ClampedClampedMode(1, "unit-max")
        with self.assertRaises(ValueError):
            beamlqr.ClampedClampedMode(1).value(np.array([0.5, 1.5]))


class GreenFunctionAndKernelTest(unittest.TestCase):
    def test_green_function_closed_form_and_broadcasting(self):
        self.assertAlmostEqual(beamlqr.clamped_clamped_green_function(0.5, 0.5), 1 / 192,
                               delta=4 * EPS / 192)
        x = np.linspace(0, 1, 7)
        G = beamlqr.clamped_clamped_green_function(x[:, None], x[None, :])
        self.assertEqual(G.shape, (7, 7))
        np.testing.assert_array_equal(G, G.T)
        np.testing.assert_array_equal(G[0], 0.0)

    def test_green_kernel_converges_to_the_green_function(self):
        # sum_{n <= N} h_n h_n / k_n^4 misses at most sum_{n > N} M^2 / k_n^4 <
        # M^2 / (3 pi^4 N^3) (k_n > n pi), with M = max |h_n| < 2 (checked on the first modes).
        fine = np.linspace(0, 1, 2001)
        self.assertLess(max(np.abs(beamlqr.ClampedClampedMode(n).value(fine)).max()
                            for n in range(1, 60)), 2.0)
        x = np.linspace(0, 1, 21)
        G = beamlqr.clamped_clamped_green_function(x[:, None], x[None, :])
        for ntr in (10, 40):
            K = beamlqr.feedback_kernel("green", x, x, ntr)
            self.assertEqual(K.shape, (21, 21))
            self.assertLessEqual(np.abs(K - G).max(), 4 / (3 * math.pi**4 * ntr**3))

    def test_kernel_composes_table_weights_and_product(self):
        x, xi = np.array([0.25]), np.linspace(0, 1, 9)
        weights = beamlqr.feedback_kernel_weights("paper", 20)
        self.assertEqual(weights.weights.shape, (20,))
        self.assertEqual(weights.delta_weight, 1.0)
        K = beamlqr.modal_kernel_matrix(beamlqr.clamped_clamped_mode_table(x, 20),
                                        beamlqr.clamped_clamped_mode_table(xi, 20),
                                        weights.weights)
        np.testing.assert_array_equal(beamlqr.feedback_kernel("paper", x, xi, 20), K)
        np.testing.assert_array_equal(beamlqr.feedback_kernel("paper", 0.25, xi, 20), K)

    def test_infinite_beam_kernel_peak(self):
        # K_p(0) = lambda^5 Gamma(1/8) Gamma(3/8) / (10 pi^(3/2)), lambda = c^(-1/8).
        c = 1e-8
        lam = c ** (-1 / 8)
        peak = lam**5 * math.gamma(1 / 8) * math.gamma(3 / 8) / (10 * math.pi**1.5)
        values = beamlqr.infinite_beam_position_kernel(np.array([0.0, 1.0 / lam]), c)
        # kappa(0) ~ 0.3 is a closed form or a quadrature with absolute error below 1e-14.
        self.assertAlmostEqual(values[0] / peak, 1.0, delta=1e-13)
        self.assertLess(values[1], values[0])


if __name__ == "__main__":
    unittest.main()
