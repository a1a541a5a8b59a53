"""The finite element beam from Python: parameters, sparse M and K, the modal model against
the analytic spectrum (beamlqr/fem/)."""
import math
import unittest

import numpy as np
import scipy.sparse

import beamlqr

EPS = np.finfo(float).eps


class BeamParametersTest(unittest.TestCase):
    def test_defaults_are_table_1(self):
        p = beamlqr.BeamParameters()
        self.assertEqual((p.length, p.width, p.thickness, p.density, p.youngs_modulus,
                          p.damping_ratio, p.elements), (1.0, 0.1, 0.001, 10.0, 1e8, 5e-5, 50))
        self.assertEqual(p.area, 0.1 * 0.001)
        self.assertEqual(p.element_length, 1.0 / 50)
        self.assertIn("elements=50", repr(p))

    def test_fields_are_typed_and_validated(self):
        p = beamlqr.BeamParameters(elements=10)
        self.assertEqual(p.elements, 10)
        with self.assertRaises(TypeError):
            p.elements = 2.5
        p.thickness = -1.0
        with self.assertRaisesRegex(ValueError, "thickness"):
            p.validate()
        with self.assertRaisesRegex(ValueError, "thickness"):
            beamlqr.BeamModel(p)


class BeamModelTest(unittest.TestCase):
    def test_sparse_symmetric_matrices_on_the_free_dofs(self):
        model = beamlqr.BeamModel(beamlqr.BeamParameters(elements=50))
        self.assertEqual(model.boundary_condition, "clamped-clamped")
        self.assertEqual(model.free_dofs, 98)  # 2 (N_e + 1) DOFs less 4 clamped
        self.assertEqual(model.free_dof_indices[0], 2)
        self.assertEqual(model.free_index(0), -1)
        self.assertEqual(model.node_position(50), 1.0)
        for matrix in (model.mass(), model.stiffness()):
            self.assertTrue(scipy.sparse.issparse(matrix))
            self.assertEqual(matrix.shape, (98, 98))
            self.assertEqual(abs(matrix - matrix.T).max(), 0.0)
        # The parameters are a copy: changing them cannot leave M and K out of date.
        model.parameters.elements = 3
        self.assertEqual(model.parameters.elements, 50)
        cantilever = beamlqr.BeamModel(beamlqr.BeamParameters(elements=4), "clamped-free")
        self.assertEqual(cantilever.free_dofs, 8)

    def test_first_frequency_converges_at_order_four(self):
        # Hermite cubics converge as h^4 in the frequencies; the fitted order between 5, 10
        # and 20 elements lies within 0.5 of 4 (the pre-asymptotic range is already past).
        p = beamlqr.BeamParameters()
        k1 = beamlqr.clamped_clamped_root(1)
        exact = k1**2 * math.sqrt(p.bending_stiffness / p.mass_per_length) / p.length**2
        errors = []
        for elements in (5, 10, 20):
            modal = beamlqr.compute_modal_model(
                beamlqr.BeamModel(beamlqr.BeamParameters(elements=elements)), modes=3)
            self.assertEqual(modal.frequencies.shape, (3,))
            errors.append(modal.frequencies[0] / exact - 1)
        orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
        np.testing.assert_allclose(orders, 4.0, atol=0.5)

    def test_mass_normalized_shapes(self):
        model = beamlqr.BeamModel(beamlqr.BeamParameters(elements=10))
        modal = beamlqr.compute_modal_model(model)
        Phi = modal.shapes
        self.assertEqual(Phi.shape, (18, 18))
        # Each shape is renormalised from its computed phi^T M phi: ones to a few roundings
        # per entry of the 18-term products.
        np.testing.assert_allclose(np.diag(Phi.T @ (model.mass() @ Phi)), 1.0, rtol=0,
                                   atol=18 * 4 * EPS)
        np.testing.assert_allclose(modal.modal_mass, 1.0, rtol=0, atol=18 * 4 * EPS)
        np.testing.assert_array_equal(modal.damping_ratios, 5e-5)
        unit = beamlqr.compute_modal_model(model, modes=2, normalization="unit-max")
        self.assertEqual(np.abs(unit.shapes[::2, 0]).max(), 1.0)
        self.assertAlmostEqual(beamlqr.modal_assurance_criterion(Phi[:, 0], -2 * Phi[:, 0]), 1.0,
                               delta=4 * EPS)
        bound = beamlqr.frequency_rounding_bound(model, modal)
        self.assertEqual(bound.shape, (18,))
        with self.assertRaises(ValueError):
            beamlqr.compute_modal_model(model, modes=19)
        # The paper's normalization is the analytic modes' (Appendix A.2), not the mesh's.
        with self.assertRaisesRegex(ValueError, "paper normalization applies to the analytic"):
            beamlqr.compute_modal_model(model, normalization="paper")


if __name__ == "__main__":
    unittest.main()
