#pragma once
/// @file
/// Estimates of the memory a command's largest allocations take, in bytes, computed from its
/// options before anything is allocated; require_memory (cli_support.hpp) compares them with
/// --max-memory. Each is an upper estimate of the peak, not a measurement.

namespace beamlqr::cli {

/// A CSV table of `rows` x `columns` numbers, held as cells and rendered as text (the
/// rendering and its copy in the stream).
[[nodiscard]] double csv_table_bytes(double rows, double columns);

/// `count` dense matrices of order `order`.
[[nodiscard]] double dense_matrices_bytes(double count, double order);

/// The dense symmetric generalized eigenproblem of `dofs` degrees of freedom, all modes and
/// shapes (fem::compute_modal_model): the stiffness, its Cholesky factor, the reduced mass, the
/// eigensolver's vectors and workspace, the shapes.
[[nodiscard]] double dense_modal_solve_bytes(double dofs);

}  // namespace beamlqr::cli
