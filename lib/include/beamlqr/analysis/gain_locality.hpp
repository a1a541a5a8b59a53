#pragma once
/// @file
/// How local a feedback gain matrix is: |gain| against the node distance between an
/// actuator (row) and a sensor (column), its exponential decay, band fractions, bandwidth.

#include <Eigen/Core>
#include <vector>

namespace beamlqr::analysis {

/// |gain| over the entries whose distance rounds to `distance` node spacings.
struct DistanceBin {
  int distance = 0;
  int entries = 0;
  double mean_abs = 0.0;
  double max_abs = 0.0;
};

/// Least-squares fit of log max|gain| = log amplitude - rate * d over the distance bins
/// first_distance..last_distance that were used (bins whose max|gain| is zero or below the
/// noise floor are skipped, so sign changes and exact zeros do not bias it).
struct DecayFit {
  double rate = 0.0;              ///< decay rate per node spacing (> 0 for a decaying gain)
  double amplitude = 0.0;         ///< fitted |gain| at distance 0
  int first_distance = 0;         ///< smallest distance used
  int last_distance = 0;          ///< largest distance used
  int points = 0;                 ///< bins used
  double rms_log_residual = 0.0;  ///< root-mean-square residual of the fit in log |gain|
};

struct DecayFitOptions {
  int min_distance = 0;   ///< fit range, in node spacings (inclusive)
  int max_distance = -1;  ///< inclusive; -1 means the largest distance present
  /// Bins with max|gain| <= noise_floor * max|gain| are left out: what a Riccati solution
  /// resolves is ~eps * cond relative to the largest gain, and log of rounding noise would
  /// flatten the fit.
  double noise_floor = 1e-10;
};

/// Fraction of the rows' absolute sums held within +-half_width node spacings.
struct BandFraction {
  double half_width = 0.0;
  Eigen::VectorXd per_row;  ///< sum_{d_ij <= k} |g_ij| / sum_j |g_ij| (1 for a zero row)
  double minimum = 0.0;     ///< over the rows
  double mean = 0.0;
};

/// A gain matrix whose entry (i, j) couples the actuator of row i, at node position r_i, to the
/// sensor of column j, at c_j; positions in node spacings (x / h), so d_ij = |r_i - c_j|.
/// Distances within 8 eps max|position| of a band edge count as inside (positions computed
/// as x / h carry that rounding). Rows with a zero absolute sum count as fully local.
/// @code
///   const GainLocality locality(f_1z);   // a node-indexed square block
///   const double rate = locality.fit_decay().rate;
///   const Eigen::MatrixXd tridiagonal = locality.banded(1);
/// @endcode
class GainLocality {
 public:
  /// A square block indexed by node on both sides: r_i = i, c_j = j.
  /// @throws std::invalid_argument if gain is empty, not square or not finite.
  explicit GainLocality(const Eigen::Ref<const Eigen::MatrixXd>& gain);

  /// Rows and columns at the given node positions (e.g. point actuators between nodes).
  /// @throws std::invalid_argument if gain is empty or not finite, or the positions do not
  ///   match its rows and columns or are not finite.
  GainLocality(const Eigen::Ref<const Eigen::MatrixXd>& gain,
               const Eigen::Ref<const Eigen::VectorXd>& row_positions,
               const Eigen::Ref<const Eigen::VectorXd>& column_positions);

  [[nodiscard]] const Eigen::MatrixXd& gain() const noexcept { return gain_; }
  /// d_ij = |r_i - c_j| in node spacings.
  [[nodiscard]] const Eigen::MatrixXd& distances() const noexcept { return distances_; }

  /// Mean and max |gain| per distance, the distances rounded to whole node spacings, from 0 to
  /// the largest (empty bins have entries = 0).
  [[nodiscard]] std::vector<DistanceBin> distance_profile() const;

  /// Exponential decay rate of the envelope max|gain|(d) (see DecayFit).
  /// @throws std::invalid_argument if min_distance < 0, max_distance < -1 or below
  ///   min_distance, or noise_floor outside [0, 1).
  /// @throws beamlqr::NumericalError if fewer than two bins in the range are above the floor
  ///   (e.g. a diagonal gain: there is no decay to fit).
  [[nodiscard]] DecayFit fit_decay(const DecayFitOptions& options = {}) const;

  /// Fraction of each row's absolute sum within +-half_width node spacings.
  /// @throws std::invalid_argument if half_width < 0 or not finite.
  [[nodiscard]] BandFraction band_fraction(double half_width) const;
  /// band_fraction for every half width (the study's 0, 1, 2, 5 by default).
  [[nodiscard]] std::vector<BandFraction> band_fractions(const std::vector<double>& half_widths = {
                                                             0.0, 1.0, 2.0, 5.0}) const;

  /// Smallest half width k (one of the distances present) such that every row keeps at least
  /// `fraction` of its absolute sum within +-k (0.99: the study's 99% bandwidth); computed as
  /// sum_{d_ij > k} |g_ij| <= (1 - fraction) sum_j |g_ij|, so fraction = 1 is exact.
  /// @throws std::invalid_argument unless 0 < fraction <= 1.
  [[nodiscard]] double bandwidth(double fraction = 0.99) const;

  /// The gain with every entry farther than half_width node spacings set to zero.
  /// @throws std::invalid_argument if half_width < 0 or not finite.
  [[nodiscard]] Eigen::MatrixXd banded(double half_width) const;

 private:
  [[nodiscard]] bool within(double distance, double half_width) const noexcept;

  Eigen::MatrixXd gain_;
  Eigen::MatrixXd distances_;
  double distance_slack_ = 0.0;
};

}  // namespace beamlqr::analysis
