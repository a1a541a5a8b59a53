#pragma once
/// @file
/// Detail interface of the control module (not a stable API; shared with the distributed
/// module): the CARE A^T P + P A - (P B + N) R^-1 (B^T P + N^T) + Q = 0 checked, in the form
/// the methods use, and in balanced coordinates.

#include <Eigen/Dense>
#include <string>

namespace beamlqr::control::detail {

/// The equation in the form the methods use: A^T P + P A - P Bt^T Bt P + Q = 0 with
/// Bt = L^-1 B^T (R = L L^T), the cross term folded into A and Q (A - B R^-1 N^T,
/// Q - N R^-1 N^T).
struct RiccatiData {
  Eigen::MatrixXd A, Q, Bt, Nt;  ///< Nt = L^-1 N^T (empty without cross term)
  Eigen::LLT<Eigen::MatrixXd> cholesky;
};

/// Throws std::invalid_argument, the message starting with `function`, naming the first
/// problem of the caller's data: non-conforming or empty sizes, non-finite entries, Q or R not
/// symmetric (N may be null: no cross term).
void check_care_inputs(const std::string& function, const Eigen::Ref<const Eigen::MatrixXd>& A,
                       const Eigen::Ref<const Eigen::MatrixXd>& B,
                       const Eigen::Ref<const Eigen::MatrixXd>& Q,
                       const Eigen::Ref<const Eigen::MatrixXd>& R, const Eigen::MatrixXd* N);

/// The equation of checked data, ready for the methods: R's Cholesky factor, Bt, the cross
/// term folded in, Q symmetrized. About m^3 / 3 + n m^2 (+ 2 n^2 m with N) flops.
/// @throws std::invalid_argument if R is not positive definite to working precision.
[[nodiscard]] RiccatiData prepare_care_equation(const std::string& function,
                                                const Eigen::Ref<const Eigen::MatrixXd>& A,
                                                const Eigen::Ref<const Eigen::MatrixXd>& B,
                                                const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                                const Eigen::Ref<const Eigen::MatrixXd>& R,
                                                const Eigen::MatrixXd* N);

/// The equation in balanced coordinates x = D x~: A~ = D^-1 A D, Bt~ = Bt D^-1, Q~ = D Q D,
/// G~ = Bt~^T Bt~, P = D^-1 P~ D^-1 (D diagonal, powers of two: exact).
struct BalancedEquation {
  Eigen::VectorXd d;
  Eigen::MatrixXd A, Bt, Q, G;
};

/// `data` in the coordinates of balance_hamiltonian (hamiltonian_balancing.hpp), or unbalanced
/// (d = 1) when `balance` is false.
[[nodiscard]] BalancedEquation balanced_equation(const RiccatiData& data, bool balance);

/// Throws beamlqr::NumericalError "function: no stabilizing solution: detail_text (...)".
[[noreturn]] void throw_no_stabilizing_solution(const std::string& function,
                                                const std::string& detail_text);

}  // namespace beamlqr::control::detail
