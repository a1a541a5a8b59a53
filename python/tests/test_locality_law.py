"""The locality law and matched performance from Python (beamlqr/studies/locality_law_study.hpp,
decay_rate_calibration.hpp) and the damping models (beamlqr/core/damping_model.hpp): the
sweep's numbers against the same modes solved here one 2x2 Riccati and Lyapunov equation at a
time, its predictions against each other, and bad input."""
import math
import unittest

import numpy as np

import beamlqr
import gil_check

EPS = np.finfo(float).eps
ZETA = 5e-5  # the paper's modal damping ratio
LAMBDAS = [1.0, 3.0, 10.0, 20.0]


class DampingModelTest(unittest.TestCase):
    def test_kind_names_are_the_library_names(self):
        members = beamlqr.DampingKind.__members__
        self.assertEqual(list(members), ["none", "modal", "external", "kelvin_voigt", "rayleigh"])
        for name, kind in members.items():
            with self.subTest(kind=name):
                text = beamlqr.to_string(kind)
                self.assertEqual(text.replace("-", "_"), name)
                self.assertEqual(beamlqr.parse_damping_kind(text), kind)
        self.assertEqual(beamlqr.to_string(beamlqr.DampingKind.kelvin_voigt), "kelvin-voigt")
        with self.assertRaisesRegex(ValueError, "viscous"):
            beamlqr.parse_damping_kind("viscous")

    def test_constructors_text_form_and_coefficients(self):
        models = [beamlqr.DampingModel.none(), beamlqr.DampingModel.modal(ZETA),
                  beamlqr.DampingModel.external(0.25), beamlqr.DampingModel.kelvin_voigt(2e-6),
                  beamlqr.DampingModel.rayleigh(0.3, 1e-7)]
        self.assertEqual([m.kind for m in models], list(beamlqr.DampingKind.__members__.values()))
        self.assertEqual([repr(m) for m in models],
                         ["none", "modal:5e-05", "external:0.25", "kelvin-voigt:2e-06",
                          "rayleigh:0.3,1e-07"])
        for model in models:
            with self.subTest(model=repr(model)):
                self.assertEqual(beamlqr.to_string(model), repr(model))
                self.assertEqual(beamlqr.parse_damping_model(repr(model)), model)
        omega = 40.0
        self.assertEqual([m.modal_coefficient(omega) for m in models],
                         [0.0, 2 * ZETA * omega, 0.25, 2e-6 * omega**2, 0.3 + 1e-7 * omega**2])
        rayleigh = models[4]
        self.assertEqual((rayleigh.ratio, rayleigh.alpha, rayleigh.beta), (0.0, 0.3, 1e-7))
        stretched = rayleigh.in_time_unit(2.0)  # alpha T, beta / T
        self.assertEqual((stretched.alpha, stretched.beta), (0.6, 5e-8))
        self.assertEqual(beamlqr.DampingModel(), beamlqr.DampingModel.none())
        built = beamlqr.DampingModel(kind=beamlqr.DampingKind.modal, ratio=ZETA)
        self.assertEqual(built, models[1])

    def test_bad_models_raise_value_error(self):
        for text in ["modal:-1", "modal", "none:1", "rayleigh:1", "modal:nan", "wet:1"]:
            with self.subTest(text=text), self.assertRaisesRegex(ValueError, "damping model"):
                beamlqr.parse_damping_model(text)
        with self.assertRaises(ValueError):
            beamlqr.DampingModel.modal(-1.0)
        unchecked = beamlqr.DampingModel(kind=beamlqr.DampingKind.none, alpha=1.0)
        with self.assertRaisesRegex(ValueError, "alpha"):
            unchecked.validate()

    def test_default_law_damping_models(self):
        beam = beamlqr.BeamParameters(damping_ratio=0.0)
        T = beam.length**2 * math.sqrt(beam.mass_per_length / beam.bending_stiffness)
        self.assertAlmostEqual(beamlqr.normalised_time_unit(beam), T, delta=4 * EPS * T)
        omega1 = beamlqr.clamped_clamped_root(1)**2 / T
        omega15 = beamlqr.clamped_clamped_root(15)**2 / T
        none, modal, external, kelvin_voigt, rayleigh = beamlqr.default_law_damping_models(beam)
        self.assertEqual(none, beamlqr.DampingModel.none())
        self.assertEqual(modal, beamlqr.DampingModel.modal(ZETA))
        np.testing.assert_allclose(external.alpha, 2 * ZETA * omega1, rtol=1e-14)
        np.testing.assert_allclose(kelvin_voigt.beta, 2 * ZETA / omega1, rtol=1e-14)
        for omega in (omega1, omega15):  # the ratio zeta at modes 1 and 15
            np.testing.assert_allclose(rayleigh.modal_coefficient(omega), 2 * ZETA * omega,
                                       rtol=1e-13)


class LocalityLawSpecTest(unittest.TestCase):
    def test_defaults_are_the_library_defaults(self):
        spec = beamlqr.LocalityLawSpec()
        np.testing.assert_allclose(spec.locality_numbers, 10.0**(np.arange(33) / 16), rtol=EPS)
        self.assertEqual(spec.costs, ["l2", "energy"])
        self.assertEqual(spec.initial_states, ["equal-amplitude", "equal-energy"])
        self.assertEqual(spec.beam.damping_ratio, 0.0)
        self.assertEqual(spec.beam.elements, 50)
        self.assertEqual(spec.damping_models, beamlqr.default_law_damping_models(spec.beam))
        self.assertEqual((spec.displacement_weight, spec.velocity_weight), (1.0, 0.01))
        self.assertEqual((spec.excited_modes, spec.elements_per_width, spec.min_elements,
                          spec.max_elements, spec.analytic_modes), (15, 8, 50, 1000, 1000))
        self.assertEqual(spec.thresholds, [0.01, 0.1])
        self.assertEqual(spec.target_decay_rate, 10.0)
        spec.validate()
        # The default damping models follow the beam given, as the C++ member initializer.
        longer = beamlqr.BeamParameters(length=2.0, damping_ratio=0.0)
        self.assertEqual(beamlqr.LocalityLawSpec(beam=longer).damping_models,
                         beamlqr.default_law_damping_models(longer))
        self.assertEqual(beamlqr.locality_law_elements(spec, 1.0), 50)
        self.assertEqual(beamlqr.locality_law_elements(spec, 100.0), 250)  # ceil(244.6) -> 250

    def test_names_and_bad_specs(self):
        spec = beamlqr.LocalityLawSpec(costs=["energy"], initial_states=["equal-energy"])
        self.assertEqual((spec.costs, spec.initial_states), (["energy"], ["equal-energy"]))
        with self.assertRaisesRegex(ValueError, "state"):
            spec.costs = ["state"]
        with self.assertRaisesRegex(ValueError, "initial_states"):
            spec.initial_states = ["paper"]
        reversed_lambdas = beamlqr.LocalityLawSpec(locality_numbers=[3.0, 1.0])
        with self.assertRaisesRegex(ValueError, "strictly ascending"):
            reversed_lambdas.validate()
        with self.assertRaisesRegex(ValueError, "strictly ascending"):
            beamlqr.run_locality_law(reversed_lambdas)
        damped = beamlqr.LocalityLawSpec(locality_numbers=[1.0], beam=beamlqr.BeamParameters())
        with self.assertRaisesRegex(ValueError, "damping_ratio must be 0"):
            beamlqr.run_locality_law(damped)
        with self.assertRaisesRegex(ValueError, "threshold"):
            beamlqr.run_locality_law(beamlqr.LocalityLawSpec(locality_numbers=[1.0],
                                                             thresholds=[0.0]))


def modal_frequencies(beam, elements):
    beam = beamlqr.BeamParameters(length=beam.length, width=beam.width,
                                  thickness=beam.thickness, density=beam.density,
                                  youngs_modulus=beam.youngs_modulus, damping_ratio=0.0,
                                  elements=elements)
    return beamlqr.compute_modal_model(beamlqr.BeamModel(beam)).frequencies


def mode_matrices(omega, gamma):
    A = np.array([[0.0, 1.0], [-omega**2, -gamma]])
    B = np.array([[0.0], [1.0]])
    return A, B


def slowest_rate(matrices):
    return min(-np.linalg.eigvals(A).real.max() for A in matrices)


class LocalityLawSweepTest(unittest.TestCase):
    """Lambda in {1, 3, 10, 20}, the L2 cost, no damping and the modal ratio 5e-5, the paper's
    x0: 8 points on the 50-element mesh (and its 100-element refinement)."""

    @classmethod
    def setUpClass(cls):
        cls.spec = beamlqr.LocalityLawSpec(
            locality_numbers=LAMBDAS, costs=["l2"],
            damping_models=[beamlqr.DampingModel.none(), beamlqr.DampingModel.modal(ZETA)],
            initial_states=["equal-amplitude"])
        cls.result = beamlqr.run_locality_law(cls.spec)
        cls.points = cls.result.points

    def point(self, damping, lambda_):
        (found,) = [p for p in self.points
                    if p.damping == damping and p.locality_number == lambda_]
        return found

    def test_points_in_order_with_their_geometry(self):
        self.assertEqual(len(self.points), 2 * len(LAMBDAS))
        self.assertEqual([repr(p.damping) for p in self.points],
                         ["none"] * 4 + ["modal:5e-05"] * 4)
        self.assertEqual([p.locality_number for p in self.points], LAMBDAS * 2)
        beam = self.spec.beam
        ratio = beam.mass_per_length / beam.bending_stiffness
        for p in self.points:
            with self.subTest(damping=repr(p.damping), Lambda=p.locality_number):
                self.assertEqual((p.cost, p.initial_states), ("l2", "equal-amplitude"))
                c = beam.length**8 * ratio**2 / p.locality_number**8  # a = 1
                np.testing.assert_allclose(p.control_weight, c, rtol=1e-14)
                np.testing.assert_allclose(p.energy_locality_number,
                                           beam.length * (1 / c)**0.25 * ratio**0.25, rtol=1e-14)
                np.testing.assert_allclose(p.width_m, 3.27 * beam.length / p.locality_number,
                                           rtol=1e-15)
                self.assertEqual(p.elements, beamlqr.locality_law_elements(self.spec,
                                                                           p.locality_number))
                self.assertEqual(p.elements, 50)

    def test_fem_numbers_match_the_modes_solved_one_by_one(self):
        frequencies = modal_frequencies(self.spec.beam, 50)
        a, b = self.spec.displacement_weight, self.spec.velocity_weight
        X = np.zeros(frequencies.size)
        X[:self.spec.excited_modes] = 1e-10  # the paper's modal displacements 1e-5
        for p in self.points:
            with self.subTest(damping=repr(p.damping), Lambda=p.locality_number):
                c = p.control_weight
                optimal_cost, closed_loops = 0.0, []
                for i, omega in enumerate(frequencies):
                    A, B = mode_matrices(omega, p.damping.modal_coefficient(omega))
                    care = beamlqr.solve_care(A, B, np.diag([a, b]), np.array([[c]]))
                    optimal_cost += X[i] * care.P[0, 0]
                    closed_loops.append(A - B @ care.gain)
                np.testing.assert_allclose(p.fem.optimal_cost, optimal_cost, rtol=1e-10)
                np.testing.assert_allclose(p.optimal_decay_rate, slowest_rate(closed_loops),
                                           rtol=1e-10)

                def uniform(k, d):  # J and the closed loops of u = -(k w + d w_t)
                    cost, loops = 0.0, []
                    for i, omega in enumerate(frequencies):
                        A, B = mode_matrices(omega, p.damping.modal_coefficient(omega))
                        F = np.array([[k, d]])
                        Acl = A - B @ F
                        S = beamlqr.solve_lyapunov(Acl, np.diag([a, b]) + c * F.T @ F)
                        cost += X[i] * S[0, 0]
                        loops.append(Acl)
                    return cost, loops

                law = p.fem.damping
                self.assertEqual(law.position_gain, 0.0)
                cost, loops = uniform(0.0, law.velocity_gain)
                np.testing.assert_allclose(law.cost, cost, rtol=1e-10)
                np.testing.assert_allclose(p.damping_decay_rate, slowest_rate(loops), rtol=1e-10)
                # The best d: 1 % either way costs more.
                for factor in (0.99, 1.01):
                    self.assertGreater(uniform(0.0, factor * law.velocity_gain)[0], law.cost)
                law = p.fem.stiffness_damping
                cost, loops = uniform(law.position_gain, law.velocity_gain)
                np.testing.assert_allclose(law.cost, cost, rtol=1e-10)
                np.testing.assert_allclose(p.stiffness_damping_decay_rate, slowest_rate(loops),
                                           rtol=1e-10)

    def test_excess_values_and_agreement(self):
        none = beamlqr.DampingModel.none()
        self.assertLess(self.point(none, 1.0).fem.damping_excess, 1e-5)
        self.assertGreater(self.point(none, 20.0).fem.damping_excess, 0.5)
        for p in self.points:
            with self.subTest(damping=repr(p.damping), Lambda=p.locality_number):
                for e in (p.fem, p.refined, p.analytic, p.infinite):
                    self.assertEqual(e.damping_excess, e.damping.cost / e.optimal_cost - 1.0)
                    self.assertEqual(e.stiffness_damping_excess,
                                     e.stiffness_damping.cost / e.optimal_cost - 1.0)
                    self.assertLessEqual(e.stiffness_damping_excess, e.damping_excess + 1e-12)
                # FEM and analytic modes share J's excited modes, to the FEM's frequency error.
                np.testing.assert_allclose(p.fem.damping_excess, p.analytic.damping_excess,
                                           rtol=1e-2, atol=1e-6)
                np.testing.assert_allclose(p.fem.stiffness_damping_excess,
                                           p.analytic.stiffness_damping_excess, rtol=1e-2,
                                           atol=1e-6)
                # The gains: the analytic ones converted to SI, as the FEM's.
                np.testing.assert_allclose(p.fem.damping.velocity_gain,
                                           p.analytic.damping.velocity_gain, rtol=1e-3)
        self.assertLess(self.result.max_refinement_change, 1e-3)
        changes = [abs(getattr(p.fem, law) - getattr(p.refined, law))
                   / (1 + getattr(p.fem, law))
                   for p in self.points for law in ("damping_excess", "stiffness_damping_excess")]
        self.assertLessEqual(max(changes), self.result.max_refinement_change * (1 + 1e-12))

    def test_thresholds(self):
        thresholds = self.result.thresholds
        self.assertEqual(len(thresholds), 2 * 2 * 2)  # damping models x laws x thresholds
        self.assertEqual({t.law for t in thresholds}, {"damping", "stiffness-damping"})
        self.assertEqual({t.threshold for t in thresholds}, {0.01, 0.1})
        (t,) = [t for t in thresholds
                if t.damping == beamlqr.DampingModel.none() and t.cost == "l2"
                and t.law == "damping" and t.threshold == 0.01]
        self.assertEqual(t.initial_states, "equal-amplitude")
        # Without damping the L2 law is near-optimal from Lambda = 1 up to Lambda* in (10, 20).
        self.assertTrue(math.isnan(t.analytic_lower))
        self.assertTrue(math.isnan(t.fem_lower))
        self.assertGreater(t.fem_upper, 10.0)
        self.assertLess(t.fem_upper, 20.0)
        self.assertGreater(t.analytic_upper, 10.0)
        self.assertLess(t.analytic_upper, 20.0)
        np.testing.assert_allclose(t.fem_upper, t.analytic_upper, rtol=0.05)
        # The FEM crossing: linear in log Lambda and log excess between the bracketing points.
        excess = [self.point(beamlqr.DampingModel.none(), x).fem.damping_excess
                  for x in (10.0, 20.0)]
        s = (math.log(0.01) - math.log(excess[0])) / (math.log(excess[1]) - math.log(excess[0]))
        np.testing.assert_allclose(t.fem_upper, 10.0 * 2.0**s, rtol=1e-12)

    def test_matched_laws_are_the_calibrations(self):
        matched = self.result.matched
        self.assertEqual([(m.cost, repr(m.damping)) for m in matched],
                         [("l2", "none"), ("l2", "modal:5e-05")])
        for m in matched:
            with self.subTest(damping=repr(m.damping)):
                self.assertTrue(m.reachable)
                np.testing.assert_allclose(m.optimal_decay_rate, 10.0, rtol=1e-6)
                calibration = beamlqr.calibrate_decay_rate(beamlqr.DecayRateCalibrationSpec(
                    law=self.spec, cost=m.cost, damping=m.damping,
                    target_decay_rate=self.spec.target_decay_rate,
                    elements=self.spec.min_elements))
                self.assertEqual(m.control_weight, calibration.control_weight)
                self.assertEqual(m.locality_number, calibration.locality_number)
                self.assertLess(m.law.optimal_cost, m.law.damping.cost)
                self.assertGreater(m.optimal_settling_time, 0.0)
                self.assertGreater(m.optimal_peak_effort, 0.0)

    def test_the_sweep_releases_the_gil(self):
        # Released, this thread keeps running: no pause of half the call's time.
        pause = gil_check.longest_pause_fraction(lambda: beamlqr.run_locality_law(self.spec))
        self.assertLess(pause, 0.5)

    def test_points_table_is_the_points(self):
        table = self.result.points_table()
        n = len(self.points)
        for key, column in table.items():
            with self.subTest(column=key):
                self.assertIsInstance(column, np.ndarray)
                self.assertEqual(column.shape, (n,))
        self.assertEqual(list(table["cost"]), [p.cost for p in self.points])
        self.assertEqual(list(table["damping"]), [repr(p.damping) for p in self.points])
        self.assertEqual(list(table["initial_states"]), [p.initial_states for p in self.points])
        self.assertEqual(table["elements"].tolist(), [p.elements for p in self.points])
        fields = {"lambda": "locality_number", "lambda_energy": "energy_locality_number",
                  "control_weight": "control_weight", "width_m": "width_m",
                  "optimal_decay_rate": "optimal_decay_rate",
                  "damping_decay_rate": "damping_decay_rate",
                  "stiffness_damping_decay_rate": "stiffness_damping_decay_rate",
                  "analytic_optimal_decay_rate": "analytic_optimal_decay_rate"}
        for key, field in fields.items():
            np.testing.assert_array_equal(table[key], [getattr(p, field) for p in self.points])
        columns = {"damping_excess": lambda e: e.damping_excess,
                   "stiffness_damping_excess": lambda e: e.stiffness_damping_excess,
                   "damping_d": lambda e: e.damping.velocity_gain,
                   "stiffness_damping_d": lambda e: e.stiffness_damping.velocity_gain,
                   "stiffness_damping_k": lambda e: e.stiffness_damping.position_gain,
                   "optimal_cost": lambda e: e.optimal_cost}
        for prefix in ("fem", "refined", "analytic", "infinite"):
            for column, value in columns.items():
                np.testing.assert_array_equal(
                    table[prefix + "_" + column],
                    [value(getattr(p, prefix)) for p in self.points])
        self.assertEqual(len(table), 8 + 4 * 6 + 4)


class DecayRateCalibrationTest(unittest.TestCase):
    def test_defaults_reach_the_paper_rate(self):
        spec = beamlqr.DecayRateCalibrationSpec()
        self.assertEqual((spec.cost, spec.damping, spec.target_decay_rate, spec.elements),
                         ("l2", beamlqr.DampingModel.modal(ZETA), 10.0, 50))
        self.assertEqual((spec.min_locality_number, spec.max_locality_number), (0.1, 1000.0))
        calibration = beamlqr.calibrate_decay_rate()
        np.testing.assert_allclose(calibration.decay_rate, 10.0, rtol=1e-6)
        self.assertLessEqual(calibration.relative_error, 1e-6)
        self.assertEqual(calibration.relative_error, abs(calibration.decay_rate - 10.0) / 10.0)
        beam = spec.law.beam
        ratio = beam.mass_per_length / beam.bending_stiffness
        np.testing.assert_allclose(
            calibration.control_weight,
            beam.length**8 * ratio**2 / calibration.locality_number**8, rtol=1e-13)
        # The slowest decay rate of those modes at that c, solved here one mode at a time.
        loops = []
        for omega in modal_frequencies(beam, 50):
            A, B = mode_matrices(omega, spec.damping.modal_coefficient(omega))
            care = beamlqr.solve_care(A, B, np.diag([1.0, 0.01]),
                                      np.array([[calibration.control_weight]]))
            loops.append(A - B @ care.gain)
        np.testing.assert_allclose(slowest_rate(loops), calibration.decay_rate, rtol=1e-10)
        # The least authority: a 1 % dearer control cannot reach the target.
        dearer = beamlqr.DecayRateCalibrationSpec(
            max_locality_number=0.99 * calibration.locality_number)
        with self.assertRaises(beamlqr.NumericalError):
            beamlqr.calibrate_decay_rate(dearer)

    def test_errors(self):
        unreachable = beamlqr.DecayRateCalibrationSpec(target_decay_rate=1e4)
        with self.assertRaisesRegex(beamlqr.NumericalError, "unreachable.*best reachable"):
            beamlqr.calibrate_decay_rate(unreachable)
        self.assertTrue(issubclass(beamlqr.NumericalError, ArithmeticError))
        with self.assertRaises(ValueError):
            beamlqr.calibrate_decay_rate(beamlqr.DecayRateCalibrationSpec(target_decay_rate=-1.0))
        with self.assertRaises(ValueError):
            beamlqr.calibrate_decay_rate(beamlqr.DecayRateCalibrationSpec(
                min_locality_number=10.0, max_locality_number=1.0))
        with self.assertRaisesRegex(ValueError, "field cost"):
            beamlqr.DecayRateCalibrationSpec(cost="state")


if __name__ == "__main__":
    unittest.main()
