"""The error mapping and the bad-input table: std::invalid_argument -> ValueError with the
library's message, beamlqr::NumericalError -> beamlqr.NumericalError (an ArithmeticError),
beamlqr::AllocationError -> beamlqr.AllocationError (a MemoryError and a ValueError), and
every malformed array a ValueError or TypeError naming the argument, never a crash or a
conversion that changes the answer."""
import os
import pathlib
import subprocess
import sys
import textwrap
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


GIB = 1 << 30


class AllocationLimitTest(unittest.TestCase):
    """Requests above the allocation limit are refused before anything is allocated, naming
    the request or argument, its size, the estimate and the limit. The limit is set to 16 GiB
    so that every refusal below holds on any machine; none of them allocates."""

    def setUp(self):
        beamlqr.set_allocation_limit(16 * GIB)
        self.addCleanup(beamlqr.set_allocation_limit, None)

    def test_the_error_is_a_memory_error_and_a_value_error(self):
        self.assertTrue(issubclass(beamlqr.AllocationError, MemoryError))
        self.assertTrue(issubclass(beamlqr.AllocationError, ValueError))

    def test_the_limit_is_read_set_and_reset(self):
        self.assertEqual(beamlqr.allocation_limit(), 16 * GIB)
        beamlqr.set_allocation_limit(None)
        self.assertGreater(beamlqr.allocation_limit(), 0)
        self.assertLessEqual(beamlqr.allocation_limit(),
                             os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
        with self.assertRaisesRegex(ValueError, "must be > 0"):
            beamlqr.set_allocation_limit(0)
        with self.assertRaises(TypeError):
            beamlqr.set_allocation_limit(-1)

    def test_a_numpy_argument_too_large_to_copy_names_the_argument(self):
        # A broadcast view: 10^10 entries in no memory. Its float64 copy and the Eigen copy
        # would take 2 x 8e10 bytes = 149 GiB.
        huge = np.broadcast_to(np.float32(1.0), (100000, 100000))
        base = problem()
        for name in base:
            with self.subTest(argument=name):
                with self.assertRaises(beamlqr.AllocationError) as caught:
                    beamlqr.solve_care(**dict(base, **{name: huge}))
                message = str(caught.exception)
                self.assertRegex(message, rf"^{name}: an array of shape \(100000, 100000\), "
                                          r"10000000000 entries, as 2 float64 copies")
                self.assertIn("estimated 149 GiB", message)
                self.assertIn("limit of 16 GiB", message)
        with self.assertRaisesRegex(beamlqr.AllocationError,
                                    r"^k: an array of shape \(100000, 100000\)"):
            beamlqr.clamped_clamped_sigma(np.broadcast_to(5.0, (100000, 100000)))
        # Two small arguments whose broadcast result would be 74.5 GiB.
        with self.assertRaisesRegex(beamlqr.AllocationError,
                                    r"^x and xi: a broadcast result of 10000000000 float64 "
                                    r"entries: needs an estimated 74.5 GiB"):
            beamlqr.clamped_clamped_green_function(np.zeros((100000, 1)), np.zeros((1, 100000)))

    def test_a_copy_numpy_cannot_allocate_is_a_memory_error_naming_the_argument(self):
        # Under a 3 GiB address-space limit, with the allocation limit raised past it, numpy's
        # own 11.9 GiB allocation fails: the MemoryError names the argument, not a null array.
        script = textwrap.dedent("""
            import resource
            import numpy as np
            import beamlqr
            resource.setrlimit(resource.RLIMIT_AS, (3 << 30, resource.RLIM_INFINITY))
            beamlqr.set_allocation_limit(1 << 62)
            try:
                beamlqr.solve_care(np.broadcast_to(np.float32(1), (40000, 40000)),
                                   np.ones((40000, 1)), np.eye(2), np.eye(1))
            except MemoryError as error:
                print(type(error).__name__, error)
            """)
        environment = dict(os.environ, OPENBLAS_NUM_THREADS="1")
        run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                             env=environment, cwd=pathlib.Path(__file__).parent, check=False)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertRegex(run.stdout, r"^MemoryError A: an array of shape \(40000, 40000\) could "
                                     r"not be copied \(MemoryError: Unable to allocate")

    def test_analytic_tables(self):
        with self.assertRaises(beamlqr.AllocationError) as caught:
            beamlqr.clamped_clamped_mode_table(np.linspace(0.0, 1.0, 100001), 100000)
        self.assertRegex(str(caught.exception),
                         r"^clamped_clamped_mode_table: 100001 points x 100000 modes .*"
                         r"estimated 74.5 GiB .* limit of 16 GiB")
        # Each table alone would fit (8 GB); both tables, the kernel and the product's
        # temporary (41 GiB) do not, and are refused before the first table is computed.
        points = np.linspace(0.0, 1.0, 50001)
        with self.assertRaisesRegex(beamlqr.AllocationError,
                                    r"^feedback_kernel: a 50001 x 50001 kernel from 20000 modes"):
            beamlqr.feedback_kernel("position", points, points, 20000)
        with self.assertRaisesRegex(beamlqr.AllocationError,
                                    r"^clamped_clamped_roots: 2147483647 roots .* 32 GiB"):
            beamlqr.clamped_clamped_roots(2**31 - 1)
        with self.assertRaisesRegex(beamlqr.AllocationError,
                                    r"^feedback_kernel_weights: 2147483647 modes .* 48 GiB"):
            beamlqr.feedback_kernel_weights("paper", 2**31 - 1)

    def test_finite_element_models(self):
        with self.assertRaisesRegex(beamlqr.AllocationError,
                                    r"^BeamModel: 16777216 elements .* estimated 22.3 GiB"):
            beamlqr.BeamModel(beamlqr.BeamParameters(elements=2**24))
        model = beamlqr.BeamModel(beamlqr.BeamParameters(elements=100000))
        with self.assertRaisesRegex(beamlqr.AllocationError,
                                    r"^compute_modal_model: 199998 modes of 199998 DOFs "
                                    r"\(100000 elements.* estimated 1490 GiB"):
            beamlqr.compute_modal_model(model)

    def test_studies(self):
        spec = beamlqr.KernelStudySpec(grid_points=100001, truncation_orders=[100000])
        with self.assertRaisesRegex(beamlqr.AllocationError,
                                    r"^KernelStudySpec: the mode tables of grid_points x max "
                                    r"truncation_orders = 100001 x 100000"):
            beamlqr.run_kernel_study(spec)


if __name__ == "__main__":
    unittest.main()
