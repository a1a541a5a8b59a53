"""The studies from Python, spec -> run -> result: the paper's LQR problems, the feedback kernel
study of Figure 2, and the vocabulary the control studies' specs share - actuator layouts,
costs, controllers and Riccati options, by value or by the library's names (beamlqr/studies/).
The runs of the other studies are tested in test_lqr_study, test_locality_study,
test_convergence_study and test_fem_validation."""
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
        small = beamlqr.make_lqr_problem("nodal", beamlqr.BeamParameters(elements=5))
        self.assertEqual(small.A.shape, (16, 16))
        self.assertEqual(small.B.shape, (16, 8))  # a force and a torque at each free node
        with self.assertRaisesRegex(ValueError, "^layout: unknown actuator layout 'sideways'"):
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


class StudyVocabularyTest(unittest.TestCase):
    def test_names_are_the_librarys(self):
        # Each value's name is the library's to_string; each name builds that value's default.
        layouts = {"nodal": beamlqr.NodalLoads(), "field": beamlqr.ControlField(),
                   "point": beamlqr.PointForces([1 / 3, 1 / 2, 2 / 3])}
        costs = {"paper": beamlqr.ModalWeightCost(), "l2": beamlqr.FieldCostSpec(),
                 "energy": beamlqr.FieldCostSpec(kind="energy")}
        for name, value in list(layouts.items()) + list(costs.items()):
            with self.subTest(name=name):
                self.assertEqual(value.name, name)
                options = beamlqr.BeamStudyOptions(**{"layout" if name in layouts else "cost":
                                                      name})
                self.assertEqual(options.layout if name in layouts else options.cost, value)
        controllers = {"lqr": beamlqr.LqrController(), "collocated":
                       beamlqr.CollocatedController(), "banded": beamlqr.BandedLqrController(1)}
        for name, value in controllers.items():
            with self.subTest(name=name):
                self.assertEqual(value.name, name)
                self.assertEqual(beamlqr.LqrStudySpec(controller=name).controller, value)
        self.assertEqual(beamlqr.CareOptions(method="doubling").method, "doubling")
        for method in ("schur", "sign-function", "doubling"):
            self.assertEqual(beamlqr.CareOptions(method=method).method, method)

    def test_values_and_defaults(self):
        point = beamlqr.PointForces([0.25, 0.75])
        self.assertEqual(point.fractions, [0.25, 0.75])
        self.assertEqual(repr(point), "PointForces([0.25, 0.75])")
        with self.assertRaises(AttributeError):  # immutable, like the C++ variant's values
            point.fractions = [0.5]
        field = beamlqr.FieldCostSpec(kind="energy", displacement_weight=2.0)
        self.assertEqual((field.kind, field.displacement_weight, field.velocity_weight,
                          field.control_weight), ("energy", 2.0, 0.01, 0.01))
        paper = beamlqr.ModalWeightCost(velocity_weight=0.1, normalization="unit-max")
        self.assertEqual((paper.velocity_weight, paper.input_weight, paper.normalization),
                         (0.1, None, "unit-max"))
        collocated = beamlqr.CollocatedController()
        self.assertEqual((collocated.min_scale, collocated.max_scale, collocated.grid_points),
                         (0.01, 100.0, 41))
        care = beamlqr.CareOptions()
        self.assertEqual((care.method, care.balance, care.max_iterations,
                          care.max_refinement_steps, care.refinement_target,
                          care.estimate_condition), ("schur", True, 100, 3, 4 * EPS, True))
        response = beamlqr.ResponseOptions()
        self.assertEqual((response.horizon_s, response.samples, response.settling_fraction),
                         (2.0, 2001, 0.01))
        # The spec's members are edited in place.
        spec = beamlqr.LqrStudySpec()
        spec.setup.parameters.elements = 12
        spec.care.method = "sign-function"
        spec.setup.layout = "field"
        self.assertEqual((spec.setup.parameters.elements, spec.care.method, spec.setup.layout),
                         (12, "sign-function", beamlqr.ControlField()))

    def test_bad_names_and_types_name_the_field(self):
        with self.assertRaisesRegex(ValueError, "^layout: .*'sideways'"):
            beamlqr.BeamStudyOptions(layout="sideways")
        with self.assertRaisesRegex(TypeError, "^layout must be a NodalLoads, ControlField or "
                                               "PointForces, or one of 'nodal', 'field', "
                                               "'point'; got an object of type int"):
            beamlqr.BeamStudyOptions(layout=3)
        with self.assertRaisesRegex(ValueError, "^cost: .*'state'"):
            beamlqr.BeamStudyOptions(cost="state")
        with self.assertRaisesRegex(TypeError, "^cost must be .*'paper', 'l2', 'energy'"):
            beamlqr.BeamStudyOptions(cost=beamlqr.NodalLoads())
        with self.assertRaisesRegex(ValueError, "^boundary_condition: .*'free-free'"):
            beamlqr.BeamStudyOptions(boundary_condition="free-free")
        with self.assertRaisesRegex(ValueError, "^kind: .*'state'"):
            beamlqr.FieldCostSpec(kind="state")
        with self.assertRaisesRegex(ValueError, "^normalization must be one of"):
            beamlqr.ModalWeightCost(normalization="unit")
        with self.assertRaisesRegex(ValueError, "^method must be one of 'schur', "
                                                "'sign-function', 'doubling', got 'newton'"):
            beamlqr.CareOptions(method="newton")
        options = beamlqr.BeamStudyOptions()
        with self.assertRaisesRegex(ValueError, "^layout: "):
            options.layout = "sideways"


if __name__ == "__main__":
    unittest.main()
