#pragma once
/// @file
/// The exact power-of-two scaling of a continuous-time Riccati equation.
///
/// The CARE A^T P + P A - (P B + N) R^-1 (B^T P + N^T) + Q = 0 is homogeneous: with
///   A = alpha A~,  B = gamma B~,  R = (beta gamma^2 / alpha) R~,  Q = alpha beta Q~,
///   N = beta gamma N~,  P = beta P~
/// it becomes alpha beta times the same equation in the scaled data, so P~ solves the scaled
/// equation exactly when P solves the original one, and the gain is F = (alpha / gamma) F~,
/// the closed-loop poles alpha times the scaled ones. With alpha, beta, gamma powers of two
/// the scaling is exact (no rounding) as long as the scaled entries stay normal numbers, and
/// every relative quantity (residual, condition, forward error, symmetry defect) is unchanged.

#include <Eigen/Dense>
#include <optional>

namespace beamlqr::control {

/// The exponents of alpha = 2^time, beta = 2^solution and gamma = 2^input above.
struct RiccatiScaling {
  int time = 0;      ///< A = 2^time A~: the poles are 2^time times the scaled poles
  int solution = 0;  ///< P = 2^solution P~
  int input = 0;     ///< B = 2^input B~

  /// R = 2^weight() R~ (beta gamma^2 / alpha).
  [[nodiscard]] int weight() const noexcept { return solution + 2 * input - time; }
  /// Q = 2^state_weight() Q~ (alpha beta).
  [[nodiscard]] int state_weight() const noexcept { return time + solution; }
  /// N = 2^cross_weight() N~ (beta gamma).
  [[nodiscard]] int cross_weight() const noexcept { return solution + input; }
  /// F = 2^gain() F~ (alpha / gamma).
  [[nodiscard]] int gain() const noexcept { return time - input; }
};

/// The scaling exponents are multiples of this: a problem within 2^+-32 of unit scale is
/// solved as given (its balancing, which is finer, does the rest), and the rounding to a
/// multiple keeps the choice equivariant under scalings by 2^64k.
inline constexpr int kRiccatiScalingQuantum = 64;

/// The scaling that brings the equation near unit scale where the equation allows it, from
/// the binary exponents a, b, r, q of max |A|, max |B|, max |R|, max |Q| (never overflowing,
/// O(n^2 + nm + m^2) comparisons). With g = 2b - r the exponent of ||B R^-1 B^T|| and
/// s = (q + g) / 2 that of sqrt(||Q|| ||G||):
///   time     = max(a, s)     the fastest rate of the problem: ||A~||, ||Q~||, ||G~|| <= ~1,
///                            the largest of them ~1;
///   solution = (q - g) / 2   SLICOT SB02MD's sqrt(||Q|| / ||G||), so ||Q~|| = ||G~||;
///   input    = b + (time - s) / 2   ||B~|| ~ sqrt(||G~||) and ||R~|| ~ 1, so that neither
///                            leaves the double range before G~ itself would.
/// Q = 0 takes solution = a - g (P ~ ||A|| / ||G||, the scale of an unstable A's P); B = 0
/// or G = 0 takes solution = q - time (the Lyapunov scale). The dimensionless group
/// sqrt(||Q|| ||G||) / ||A|| is invariant under every scaling and stays what it is.
/// Each exponent is then rounded to the nearest multiple of kRiccatiScalingQuantum, which
/// leaves every norm within 2^+-32 of its target.
/// Equivariant: data scaled by alpha', beta', gamma' = 2^64k (entries staying normal) give
/// exponents shifted by exactly those, hence bit-identical scaled data and a solution that is
/// exactly the scaled one; other powers of two give the same equation up to a scaling of at
/// most 2^+-32 in each, solved to the same accuracy.
[[nodiscard]] RiccatiScaling choose_riccati_scaling(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                                    const Eigen::Ref<const Eigen::MatrixXd>& B,
                                                    const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                                    const Eigen::Ref<const Eigen::MatrixXd>& R);

/// The time and solution exponents above (input = 0) from the binary exponents of max |A|,
/// ||G|| and max |Q| (empty for a zero matrix), for an equation given with G = B R^-1 B^T:
/// the rule of choose_riccati_scaling with g known instead of estimated as 2b - r.
[[nodiscard]] RiccatiScaling choose_riccati_scaling(std::optional<int> a, std::optional<int> g,
                                                    std::optional<int> q);

/// The binary exponent of max |M| (std::ilogb), empty for a zero or empty matrix.
[[nodiscard]] std::optional<int> max_exponent(const Eigen::Ref<const Eigen::MatrixXd>& M);

/// M * 2^exponent entry by entry (std::ldexp: exact unless the result leaves the normal range).
[[nodiscard]] Eigen::MatrixXd scaled_by_power_of_two(const Eigen::Ref<const Eigen::MatrixXd>& M,
                                                     int exponent);

}  // namespace beamlqr::control
