"""The error mapping and the bad-input table: std::invalid_argument -> ValueError with the
library's message, beamlqr::NumericalError -> beamlqr.NumericalError (an ArithmeticError),
and every malformed array a ValueError or TypeError naming the argument, never a crash or a
conversion that changes the answer."""
import unittest

import numpy as np

import beamlqr


def problem():
    """A small well-posed CARE: the double integrator with Q = I, R = 1."""
    return {"A": np.array([[0.0, 1.0], [0.0, 0.0]]), "B": np.array([[0.0], [1.0]]),
            "Q": np.eye(2), "R": np.eye(1)}


# (label, replacement for the argument, exception type); the message must name the argument.
def bad_values(shape):
    good = np.ones(shape)
    wrong_shape = np.ones((shape[0] + 1, shape[1]))
    nan = good.copy()
    nan[0, 0] = np.nan
    inf = good.copy()
    inf[-1, -1] = -np.inf
    return [
        ("None", None, TypeError),
        ("complex", good.astype(complex), TypeError),
        ("complex with zero imaginary part", good + 0j, TypeError),
        ("object", good.astype(object), TypeError),
        ("bool", good.astype(bool), TypeError),
        ("string", "matrix", TypeError),
        ("dict", {"a": 1}, TypeError),
        ("float128", good.astype(np.longdouble), TypeError),
        ("integer above 2^53", np.full(shape, 2**53 + 1, dtype=np.int64), ValueError),
        ("integer below -2^53", np.full(shape, -2**53 - 1, dtype=np.int64), ValueError),
        ("unsigned above 2^53", np.full(shape, 2**53 + 1, dtype=np.uint64), ValueError),
        ("1-D", np.ones(shape[0]), ValueError),
        ("3-D", np.ones(shape + (1,)), ValueError),
        ("wrong shape", wrong_shape, ValueError),
        ("empty", np.ones((0, 0)), ValueError),
        ("NaN", nan, ValueError),
        ("infinity", inf, ValueError),
    ]


class BadInputTableTest(unittest.TestCase):
    def test_every_argument_of_solve_care(self):
        base = problem()
        for name, value in base.items():
            for label, bad, error in bad_values(value.shape):
                if name == "A" and label == "wrong shape":
                    bad = np.ones((2, 3))  # A's own shape is free; a non-square A is not
                with self.subTest(argument=name, input=label):
                    arguments = dict(base, **{name: bad})
                    with self.assertRaises(error) as caught:
                        beamlqr.solve_care(**arguments)
                    if label != "empty":  # an empty A makes B's row count the complaint
                        self.assertIn(name, str(caught.exception))

    def test_cross_term_and_lqr_and_lyapunov_name_their_arguments(self):
        base = problem()
        with self.assertRaisesRegex(ValueError, "N must have 2 rows"):
            beamlqr.solve_care(**base, N=np.ones((3, 1)))
        with self.assertRaisesRegex(TypeError, "N must be a real"):
            beamlqr.solve_care(**base, N=np.ones((2, 1), dtype=complex))
        with self.assertRaisesRegex(TypeError, "R must be a real"):
            beamlqr.lqr(base["A"], base["B"], base["Q"], None)
        with self.assertRaisesRegex(ValueError, "Q has a non-finite entry"):
            beamlqr.solve_lyapunov(-np.eye(2), np.full((2, 2), np.nan))
        with self.assertRaisesRegex(ValueError, "x0 must have 2 entries"):
            beamlqr.static_gain_cost(**base, F=np.zeros((1, 2)), x0=np.zeros(3))

    def test_element_wise_functions_refuse_complex_and_nan(self):
        with self.assertRaisesRegex(TypeError, "x must be a real"):
            beamlqr.clamped_clamped_green_function(0.5 + 0j, 0.5)
        with self.assertRaisesRegex(TypeError, "xi must be a real"):
            beamlqr.clamped_clamped_green_function(0.5, None)
        with self.assertRaisesRegex(ValueError, "k has a non-finite entry"):
            beamlqr.clamped_clamped_sigma(np.array([5.0, np.nan]))
        with self.assertRaisesRegex(ValueError, "x must be a scalar or a 1-D array"):
            beamlqr.feedback_kernel("paper", np.ones((2, 2)), 0.5, 5)

    def test_options_are_checked(self):
        with self.assertRaisesRegex(ValueError, "method must be one of 'schur'"):
            beamlqr.solve_care(**problem(), method="newton")
        with self.assertRaises(TypeError):
            beamlqr.solve_care(**problem(), max_iterations=2.5)
        for flag in ("balance", "estimate_condition"):
            for value in (None, 0, "yes"):  # only True or False, never a truthy stand-in
                with self.subTest(flag=flag, value=value), self.assertRaises(TypeError):
                    beamlqr.solve_care(**problem(), **{flag: value})
        with self.assertRaisesRegex(ValueError, "kernel must be one of"):
            beamlqr.feedback_kernel("sinc", 0.5, 0.5, 5)
        with self.assertRaisesRegex(ValueError, "boundary"):
            beamlqr.BeamModel(beamlqr.BeamParameters(), "free-free")


class AcceptedInputTest(unittest.TestCase):
    """Inputs that are converted exactly, and so must give the very same answer."""

    def reference(self):
        return beamlqr.solve_care(**problem()).P

    def test_integer_arrays_are_converted_exactly(self):
        arguments = {name: value.astype(np.int64) for name, value in problem().items()}
        np.testing.assert_array_equal(beamlqr.solve_care(**arguments).P, self.reference())

    def test_lists_and_float32(self):
        arguments = {name: value.tolist() for name, value in problem().items()}
        np.testing.assert_array_equal(beamlqr.solve_care(**arguments).P, self.reference())
        arguments = {name: value.astype(np.float32) for name, value in problem().items()}
        np.testing.assert_array_equal(beamlqr.solve_care(**arguments).P, self.reference())

    def test_non_contiguous_and_read_only_arrays(self):
        strided = {}
        for name, value in problem().items():
            wide = np.zeros((2 * value.shape[0], 3 * value.shape[1]))
            wide[::2, ::3] = value
            strided[name] = wide[::2, ::3]
        self.assertFalse(strided["A"].flags.c_contiguous or strided["A"].flags.f_contiguous)
        np.testing.assert_array_equal(beamlqr.solve_care(**strided).P, self.reference())
        transposed = {name: np.asfortranarray(value) for name, value in problem().items()}
        np.testing.assert_array_equal(beamlqr.solve_care(**transposed).P, self.reference())
        read_only = problem()
        for value in read_only.values():
            value.flags.writeable = False
        np.testing.assert_array_equal(beamlqr.solve_care(**read_only).P, self.reference())

    def test_inputs_are_not_modified(self):
        arguments = problem()
        copies = {name: value.copy() for name, value in arguments.items()}
        beamlqr.solve_care(**arguments)
        for name, value in arguments.items():
            np.testing.assert_array_equal(value, copies[name])


class ErrorMappingTest(unittest.TestCase):
    def test_invalid_argument_is_value_error_with_the_library_message(self):
        base = problem()
        base["R"] = -np.eye(1)
        with self.assertRaisesRegex(ValueError, r"^solve_care: .*R"):
            beamlqr.solve_care(**base)
        with self.assertRaisesRegex(ValueError, "^clamped_clamped_root"):
            beamlqr.clamped_clamped_root(0)

    def test_numerical_error_is_an_arithmetic_error(self):
        self.assertTrue(issubclass(beamlqr.NumericalError, ArithmeticError))
        # An uncontrollable unstable mode: no stabilizing solution exists.
        with self.assertRaises(beamlqr.NumericalError) as caught:
            beamlqr.solve_care(np.eye(1), np.zeros((1, 1)), np.eye(1), np.eye(1))
        self.assertIn("solve_care", str(caught.exception))
        with self.assertRaises(ArithmeticError):
            beamlqr.lqr(np.eye(1), np.zeros((1, 1)), np.eye(1), np.eye(1))

    def test_singular_lyapunov_operator(self):
        # lambda_1 + lambda_2 = 0 for A = diag(1, -1).
        with self.assertRaises(beamlqr.NumericalError):
            beamlqr.solve_lyapunov(np.diag([1.0, -1.0]), np.eye(2))


if __name__ == "__main__":
    unittest.main()
