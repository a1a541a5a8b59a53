"""The FEM validation study from Python (beamlqr/studies/fem_validation_study.hpp), spec -> run ->
result: the analytic frequencies against the roots of cos k cosh k = 1 (clamped-clamped) and
k_n = n pi (pinned-pinned), the frequency errors against the modal model computed here, the
Rayleigh-Ritz upper bound, and the fitted orders against the Hermite elements' 4."""
import math
import unittest

import numpy as np

import beamlqr

EPS = np.finfo(float).eps
# omega_n = k_n^2 sqrt(EI / rho A) / L^2: k_n within 2 ulp, squared (4), and about six more
# rounded operations in EI, rho A, the root and the divisions.
FREQUENCY_RTOL = 12 * EPS
# Hermite cubics converge like h^4 in the frequencies (Strang & Fix 1973, ch. 6); in the fitted
# range k_n h / L <= 1 the next term of the error expansion, relative O((k_n h / L)^2), bends
# the fitted slope by a few hundredths at most.
ORDER_TOLERANCE = 0.1
MESHES = [10, 20, 40]
MODES = 3


def small_spec(boundary_condition="clamped-clamped"):
    return beamlqr.FemValidationSpec(parameters=beamlqr.BeamParameters(elements=10),
                                     boundary_condition=boundary_condition,
                                     convergence_elements=MESHES, convergence_modes=MODES)


def analytic_frequency(parameters, k):
    return k * k * math.sqrt(parameters.bending_stiffness / parameters.mass_per_length) \
        / parameters.length**2


class ClampedClampedTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.result = beamlqr.run_fem_validation_study(small_spec())

    def test_frequencies(self):
        r = self.result
        parameters = r.spec.parameters
        self.assertEqual(r.omega_fem.size, 18)  # 22 DOFs less the 4 the clamps hold
        k = beamlqr.clamped_clamped_roots(18)
        np.testing.assert_allclose(r.omega_analytic, analytic_frequency(parameters, k),
                                   rtol=FREQUENCY_RTOL, atol=0)
        # The FEM frequencies are the modal model's, computed here from the same beam.
        modal = beamlqr.compute_modal_model(beamlqr.BeamModel(parameters))
        np.testing.assert_array_equal(r.omega_fem, modal.frequencies)
        np.testing.assert_array_equal(r.relative_error, r.omega_fem / r.omega_analytic - 1)
        np.testing.assert_array_equal(
            r.rounding_bound, beamlqr.frequency_rounding_bound(beamlqr.BeamModel(parameters),
                                                               modal))
        # Conforming Galerkin with the consistent mass: omega_h,n >= omega_n (Courant-
        # Fischer), to the rounding level of the computed frequency.
        self.assertTrue(np.all(r.relative_error > -r.rounding_bound))

    def test_convergence_rows_and_orders(self):
        r = self.result
        table = r.convergence_table()
        np.testing.assert_array_equal(table["elements"], np.repeat(MESHES, MODES))
        np.testing.assert_array_equal(table["mode"], np.tile(np.arange(1, MODES + 1), 3))
        np.testing.assert_array_equal(table["element_length_m"], 1.0 / table["elements"])
        np.testing.assert_array_equal(table["omega_analytic"],
                                      r.omega_analytic[table["mode"] - 1])
        np.testing.assert_array_equal(table["relative_error"],
                                      np.abs(table["omega_fem"] / table["omega_analytic"] - 1))
        # In the fit: the asymptotic range k_n h / L <= 1, and an error ten times the rounding.
        k = beamlqr.clamped_clamped_roots(MODES)[table["mode"] - 1]
        np.testing.assert_array_equal(
            table["in_fit"], (k / table["elements"] <= 1.0)
            & (table["relative_error"] >= 10 * table["rounding_bound"]))
        self.assertEqual(table["in_fit"].tolist().count(False), 1)  # k_3 = 11.0 > 10
        for mode in range(1, MODES + 1):
            rows = (table["mode"] == mode) & table["in_fit"]
            with self.subTest(mode=mode):
                order = beamlqr.fitted_convergence_order(table["element_length_m"][rows],
                                                         table["relative_error"][rows])
                self.assertEqual(r.convergence_order[mode - 1], order)
                self.assertAlmostEqual(order, 4.0, delta=ORDER_TOLERANCE)
        # The main mesh is the first convergence mesh: the same frequencies.
        np.testing.assert_array_equal(table["omega_fem"][:MODES], r.omega_fem[:MODES])

    def test_shapes(self):
        r = self.result
        self.assertTrue(r.has_analytic_shapes())
        self.assertEqual(r.mac.size, 10)
        self.assertTrue(np.all((r.mac >= 0) & (r.mac <= 1 + 4 * EPS)))
        samples = 8 * 10 + 1
        # x_i = i L / 80, and NumPy's i / 80: an ulp of L = 1 apart at most.
        np.testing.assert_allclose(r.overlay_positions_m, np.linspace(0, 1, samples),
                                   rtol=0, atol=EPS)
        self.assertEqual(r.overlay_fem.shape, (samples, 4))
        self.assertEqual(r.overlay_analytic.shape, (samples, 4))
        # The analytic shapes are h_n(x / L) / sqrt(rho A L), signed like the FEM's.
        rho_a_l = r.spec.parameters.mass_per_length * r.spec.parameters.length
        for n in range(1, 5):
            with self.subTest(mode=n):
                h = beamlqr.ClampedClampedMode(n).value(r.overlay_positions_m)
                column = r.overlay_analytic[:, n - 1]
                sign = np.sign(column @ h)
                scale = np.abs(column).max()
                # Both evaluations of the same closed form: a few k_n eps of its scale.
                np.testing.assert_allclose(column, sign * h / math.sqrt(rho_a_l), rtol=0,
                                           atol=16 * n * EPS * scale)
                self.assertGreater(r.overlay_fem[:, n - 1] @ column, 0.0)
                self.assertEqual(r.overlay_fem[0, n - 1], 0.0)  # clamped ends
                self.assertEqual(r.overlay_fem[-1, n - 1], 0.0)
        # Refining the mesh brings the shapes of modes 3-10 closer to the analytic ones.
        finer = small_spec()
        finer.parameters.elements = 20
        finer.convergence_elements = [20]
        refined = beamlqr.run_fem_validation_study(finer)
        self.assertTrue(np.all(1 - refined.mac[2:] < 1 - r.mac[2:]))


class PinnedPinnedTest(unittest.TestCase):
    def test_frequencies_are_n_pi_squared(self):
        r = beamlqr.run_fem_validation_study(small_spec("pinned-pinned"))
        self.assertEqual(r.spec.boundary_condition, "pinned-pinned")
        n = np.arange(1, r.omega_fem.size + 1)
        np.testing.assert_allclose(r.omega_analytic,
                                   analytic_frequency(r.spec.parameters, n * math.pi),
                                   rtol=FREQUENCY_RTOL, atol=0)
        self.assertTrue(np.all(r.relative_error > -r.rounding_bound))
        np.testing.assert_allclose(r.convergence_order, 4.0, atol=ORDER_TOLERANCE)
        self.assertFalse(r.has_analytic_shapes())
        self.assertEqual(r.mac.size, 0)
        self.assertEqual(r.overlay_analytic.shape[1], 0)


class SpecTest(unittest.TestCase):
    def test_defaults_are_the_papers_beam(self):
        spec = beamlqr.FemValidationSpec()
        self.assertEqual(spec.parameters.elements, 50)
        self.assertEqual(spec.boundary_condition, "clamped-clamped")
        self.assertEqual(spec.modes, -1)
        self.assertEqual(spec.convergence_elements, [5, 10, 20, 40, 80, 160])
        self.assertEqual(spec.convergence_modes, 5)
        spec.validate()

    def test_bad_specs_name_the_field(self):
        for fields, message in [({"convergence_elements": []}, "convergence_elements"),
                                ({"modes": 0}, "modes"),
                                ({"convergence_modes": 0}, "convergence_modes"),
                                ({"parameters": beamlqr.BeamParameters(length=-1.0)}, "length")]:
            spec = beamlqr.FemValidationSpec(**fields)
            with self.subTest(fields=fields), self.assertRaisesRegex(ValueError, message):
                spec.validate()
            with self.assertRaisesRegex(ValueError, message):
                beamlqr.run_fem_validation_study(spec)
        with self.assertRaisesRegex(ValueError, "^boundary_condition: .*'free-free'"):
            beamlqr.FemValidationSpec(boundary_condition="free-free")
        spec = beamlqr.FemValidationSpec()
        with self.assertRaisesRegex(ValueError, "^boundary_condition: "):
            spec.boundary_condition = "free-free"


if __name__ == "__main__":
    unittest.main()
