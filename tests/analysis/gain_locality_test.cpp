// Locality metrics of gain matrices on closed forms: a^{|i-j|} (decay rate -ln a), diagonal
// (bandwidth 0, every fraction 1), tridiagonal (fractions 1/2 and 2/3 within 0 nodes).
#include "beamlqr/analysis/gain_locality.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "beamlqr/core/error.hpp"

namespace {
using beamlqr::analysis::DecayFitOptions;
using beamlqr::analysis::GainLocality;

constexpr double kEps = std::numeric_limits<double>::epsilon();

Eigen::MatrixXd exponential_gain(int n, double a) {
  Eigen::MatrixXd g(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) g(i, j) = std::pow(a, std::abs(i - j));
  }
  return g;
}

Eigen::MatrixXd second_difference(int n) {
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    g(i, i) = 2.0;
    if (i > 0) g(i, i - 1) = -1.0;
    if (i + 1 < n) g(i, i + 1) = -1.0;
  }
  return g;
}

// sum_{m=1}^{count} a^m, the geometric sum written without cancellation for a < 1.
double geometric(double a, int count) { return a * (1.0 - std::pow(a, count)) / (1.0 - a); }
}  // namespace

TEST_CASE("a^|i-j| has decay rate -ln a, amplitude 1 and a profile of a^d", "[analysis]") {
  const int n = 20;
  const double a = 0.6;
  const GainLocality locality(exponential_gain(n, a));
  const auto profile = locality.distance_profile();
  REQUIRE(profile.size() == static_cast<std::size_t>(n));
  for (int d = 0; d < n; ++d) {
    const auto& bin = profile[static_cast<std::size_t>(d)];
    CHECK(bin.distance == d);
    CHECK(bin.entries == (d == 0 ? n : 2 * (n - d)));
    // pow is correctly rounded to within an ulp or two, and the mean of equal values is exact
    // up to the rounding of the sum (entries * eps).
    CHECK(std::abs(bin.max_abs - std::pow(a, d)) <= 2 * kEps * std::pow(a, d));
    CHECK(std::abs(bin.mean_abs - std::pow(a, d)) <= 2 * n * kEps * std::pow(a, d));
  }
  const auto fit = locality.fit_decay();
  // Each log|g| is off by at most (1 + |log g|) eps; the least-squares slope over d = 0..n-1
  // amplifies a perturbation by sum|d - mean| / sum (d - mean)^2 ~ 3/n < 1. Factor 4: the
  // rounding of the sums.
  const double log_tolerance = 4 * (1 + (n - 1) * std::abs(std::log(a))) * kEps;
  CHECK(std::abs(fit.rate + std::log(a)) <= log_tolerance);
  CHECK(std::abs(std::log(fit.amplitude)) <= n * log_tolerance);
  CHECK(fit.rms_log_residual <= n * log_tolerance);
  CHECK(fit.first_distance == 0);
  CHECK(fit.last_distance == n - 1);
  CHECK(fit.points == n);
}

TEST_CASE("the fraction of a^|i-j| within +-k nodes matches its geometric sums", "[analysis]") {
  const int n = 15;
  const double a = 0.5;
  const GainLocality locality(exponential_gain(n, a));
  const auto bands = locality.band_fractions();
  REQUIRE(bands.size() == 4);
  const double expected_k[] = {0.0, 1.0, 2.0, 5.0};
  for (std::size_t b = 0; b < bands.size(); ++b) {
    const int k = static_cast<int>(expected_k[b]);
    CHECK(bands[b].half_width == expected_k[b]);
    REQUIRE(bands[b].per_row.size() == n);
    for (int i = 0; i < n; ++i) {
      const double inside =
          1.0 + geometric(a, std::min(k, i)) + geometric(a, std::min(k, n - 1 - i));
      const double total = 1.0 + geometric(a, i) + geometric(a, n - 1 - i);
      // n terms summed in each of the two sums: n eps each, relative.
      CHECK(std::abs(bands[b].per_row(i) - inside / total) <= 4 * n * kEps);
    }
    CHECK(bands[b].minimum == bands[b].per_row.minCoeff());
    CHECK(bands[b].mean == Approx(bands[b].per_row.mean()).epsilon(4 * n * kEps));
  }
  // Every entry is non-zero: holding all of every row needs the full width.
  CHECK(locality.bandwidth(1.0) == n - 1);
  // 99%: the middle row (i = 7) sums to 1 + 2 (1 - 2^-7) = 2.984; beyond k it holds
  // 2 (2^-k - 2^-7): 0.047 > 1% of the sum at k = 5, 0.0156 < 0.0298 at k = 6. The end rows
  // (sum ~2, tail 2^-k - 2^-14) also need k = 6, the rows between no more.
  double k99 = 0.0;
  for (int k = 0; k < n; ++k) {
    if (locality.band_fraction(k).minimum >= 0.99) {
      k99 = k;
      break;
    }
  }
  CHECK(locality.bandwidth(0.99) == k99);
  CHECK(k99 == 6.0);
}

TEST_CASE("a diagonal gain has bandwidth 0, fraction 1 and no decay to fit", "[analysis]") {
  const Eigen::Vector4d diagonal(3.0, -1.0, 0.5, 2.0);
  const GainLocality locality(Eigen::MatrixXd(diagonal.asDiagonal()));
  CHECK(locality.bandwidth(0.99) == 0.0);
  CHECK(locality.bandwidth(1.0) == 0.0);
  for (const auto& band : locality.band_fractions({0.0, 1.0, 3.5})) {
    CHECK(band.minimum == 1.0);
    CHECK(band.mean == 1.0);
  }
  CHECK(locality.banded(0.0) == locality.gain());
  CHECK_THROWS_AS(locality.fit_decay(), beamlqr::NumericalError);
}

TEST_CASE("a tridiagonal gain keeps 1/2 (2/3 at the ends) on the diagonal", "[analysis]") {
  const int n = 6;
  const GainLocality locality(second_difference(n));
  const auto within0 = locality.band_fraction(0.0);
  CHECK(within0.per_row(0) == 2.0 / 3.0);
  CHECK(within0.per_row(n - 1) == 2.0 / 3.0);
  for (int i = 1; i < n - 1; ++i) CHECK(within0.per_row(i) == 0.5);
  CHECK(within0.minimum == 0.5);
  CHECK(locality.band_fraction(1.0).minimum == 1.0);
  CHECK(locality.bandwidth(0.99) == 1.0);
  // Exactly half of an interior row is on the diagonal: a 50% band is 0 wide.
  CHECK(locality.bandwidth(0.5) == 0.0);
  CHECK(locality.bandwidth(0.51) == 1.0);
  CHECK(locality.banded(0.0) == Eigen::MatrixXd(2.0 * Eigen::MatrixXd::Identity(n, n)));
  CHECK(locality.banded(1.0) == locality.gain());
  const auto profile = locality.distance_profile();
  CHECK(profile[1].max_abs == 1.0);
  CHECK(profile[1].mean_abs == 1.0);
  CHECK(profile[2].max_abs == 0.0);
  CHECK(profile[2].entries == 2 * (n - 2));
}

TEST_CASE("banded truncation zeroes exactly the entries beyond k nodes", "[analysis]") {
  const int n = 9;
  const Eigen::MatrixXd g = exponential_gain(n, 0.7);
  const GainLocality locality(g);
  const Eigen::MatrixXd band2 = locality.banded(2.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) CHECK(band2(i, j) == (std::abs(i - j) <= 2 ? g(i, j) : 0.0));
  }
  CHECK(GainLocality(band2).bandwidth(1.0) == 2.0);
}

TEST_CASE("the decay fit skips exact zeros and sign changes", "[analysis]") {
  // g = a^d cos(pi d / 2): zero at every odd distance, alternating sign at even ones. The
  // envelope at even d is still a^d.
  const int n = 16;
  const double a = 0.8;
  Eigen::MatrixXd g(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int d = std::abs(i - j);
      g(i, j) = d % 2 == 1 ? 0.0 : (d % 4 == 0 ? 1.0 : -1.0) * std::pow(a, d);
    }
  }
  const auto fit = GainLocality(g).fit_decay();
  CHECK(fit.points == n / 2);
  CHECK(fit.last_distance == n - 2);
  // As for a^|i-j|, over the even distances (the amplification 3/(n/2) < 1 still).
  CHECK(std::abs(fit.rate + std::log(a)) <= 4 * (1 + n * std::abs(std::log(a))) * kEps);
}

TEST_CASE("the fit range and the noise floor select the bins", "[analysis]") {
  const int n = 12;
  // a^d near the diagonal, rounding-level noise far from it.
  Eigen::MatrixXd g = exponential_gain(n, 0.5);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (std::abs(i - j) >= 8) g(i, j) = 1e-13;
    }
  }
  const GainLocality locality(g);
  const auto fit = locality.fit_decay();  // default floor 1e-10: the noise is left out
  CHECK(fit.last_distance == 7);
  CHECK(std::abs(fit.rate - std::log(2.0)) <= 4 * (1 + 7 * std::log(2.0)) * kEps);
  DecayFitOptions window;
  window.min_distance = 2;
  window.max_distance = 5;
  const auto windowed = locality.fit_decay(window);
  CHECK(windowed.first_distance == 2);
  CHECK(windowed.last_distance == 5);
  CHECK(windowed.points == 4);
  CHECK(std::abs(windowed.rate - std::log(2.0)) <= 4 * (1 + 5 * std::log(2.0)) * kEps);
  DecayFitOptions no_floor;
  no_floor.noise_floor = 0.0;
  const auto noisy = locality.fit_decay(no_floor);
  CHECK(noisy.last_distance == n - 1);
  CHECK(noisy.rms_log_residual > 1.0);  // the flat noise tail does not fit a^d at all
}

TEST_CASE("actuator rows at fractional node positions", "[analysis]") {
  // One actuator at node position 2.5 (between nodes 2 and 3) and sensors at nodes 0..5.
  const Eigen::MatrixXd g = (Eigen::MatrixXd(1, 6) << 1, 2, 4, 4, 2, 1).finished();
  const Eigen::VectorXd rows = Eigen::VectorXd::Constant(1, 2.5);
  const Eigen::VectorXd columns = Eigen::VectorXd::LinSpaced(6, 0.0, 5.0);
  const GainLocality locality(g, rows, columns);
  CHECK(locality.distances()(0, 0) == 2.5);
  CHECK(locality.distances()(0, 3) == 0.5);
  CHECK(locality.band_fraction(0.0).minimum == 0.0);
  CHECK(locality.band_fraction(0.5).minimum == 8.0 / 14.0);
  CHECK(locality.band_fraction(1.5).minimum == 12.0 / 14.0);
  CHECK(locality.bandwidth(0.5) == 0.5);
  CHECK(locality.bandwidth(0.9) == 2.5);
  // Bins round to whole spacings (0.5 -> 1, 1.5 -> 2, 2.5 -> 3): distance 0 is empty.
  const auto profile = locality.distance_profile();
  REQUIRE(profile.size() == 4);
  CHECK(profile[0].entries == 0);
  CHECK(profile[1].max_abs == 4.0);
  CHECK(profile[3].mean_abs == 1.0);
}

TEST_CASE("positions computed as x / h count as on the node they round to", "[analysis]") {
  const double position = 0.3 / 0.1;  // 2.9999999999999996, meant as node 3
  REQUIRE(position != 3.0);
  const Eigen::MatrixXd g = (Eigen::MatrixXd(1, 5) << 0, 0, 0, 1, 0).finished();
  const GainLocality locality(g, Eigen::VectorXd::Constant(1, position),
                              Eigen::VectorXd::LinSpaced(5, 0.0, 4.0));
  CHECK(locality.band_fraction(0.0).minimum == 1.0);
  CHECK(locality.banded(0.0) == g);
}

TEST_CASE("a zero row counts as fully local", "[analysis]") {
  Eigen::MatrixXd g = second_difference(4);
  g.row(2).setZero();
  const GainLocality locality(g);
  CHECK(locality.band_fraction(0.0).per_row(2) == 1.0);
  CHECK(locality.bandwidth(0.99) == 1.0);
}

TEST_CASE("GainLocality rejects bad input", "[analysis]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(GainLocality(Eigen::MatrixXd(0, 0)), Catch::Contains("non-empty"));
  CHECK_THROWS_WITH(GainLocality(Eigen::MatrixXd::Constant(2, 2, nan)), Catch::Contains("finite"));
  CHECK_THROWS_WITH(GainLocality(Eigen::MatrixXd::Ones(2, 3)), Catch::Contains("square"));
  CHECK_THROWS_WITH(
      GainLocality(Eigen::MatrixXd::Ones(2, 3), Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2)),
      Catch::Contains("2 row and 2 column positions for a 2x3"));
  CHECK_THROWS_WITH(GainLocality(Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd::Constant(1, nan),
                                 Eigen::VectorXd::Zero(1)),
                    Catch::Contains("positions must be finite"));

  const GainLocality locality(exponential_gain(5, 0.5));
  DecayFitOptions options;
  options.min_distance = -1;
  CHECK_THROWS_AS(locality.fit_decay(options), std::invalid_argument);
  options.min_distance = 3;
  options.max_distance = 2;
  CHECK_THROWS_WITH(locality.fit_decay(options), Catch::Contains("min_distance <= max_distance"));
  options.min_distance = 0;
  options.max_distance = -2;
  CHECK_THROWS_AS(locality.fit_decay(options), std::invalid_argument);
  options.max_distance = -1;
  options.noise_floor = 1.0;
  CHECK_THROWS_WITH(locality.fit_decay(options), Catch::Contains("noise_floor"));
  options.noise_floor = -0.1;
  CHECK_THROWS_AS(locality.fit_decay(options), std::invalid_argument);
  options.noise_floor = 1e-10;
  options.min_distance = 4;
  options.max_distance = 4;  // one bin: a line needs two
  CHECK_THROWS_WITH(locality.fit_decay(options), Catch::Contains("no decay to fit"));

  CHECK_THROWS_WITH(locality.band_fraction(-1.0), Catch::Contains("band_fraction: half_width"));
  CHECK_THROWS_AS(locality.band_fraction(nan), std::invalid_argument);
  CHECK_THROWS_AS(locality.band_fractions({1.0, -2.0}), std::invalid_argument);
  CHECK_THROWS_WITH(locality.banded(-0.5), Catch::Contains("banded: half_width"));
  CHECK_THROWS_WITH(locality.bandwidth(0.0), Catch::Contains("fraction must lie in (0, 1]"));
  CHECK_THROWS_AS(locality.bandwidth(1.5), std::invalid_argument);
}
