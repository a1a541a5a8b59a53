#include "beamlqr/analysis/gain_locality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "beamlqr/core/error.hpp"

namespace beamlqr::analysis {
namespace {

std::string shape(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

void require_finite_gain(const Eigen::Ref<const Eigen::MatrixXd>& gain) {
  require(gain.size() > 0, "GainLocality: gain must be non-empty");
  require(gain.allFinite(), "GainLocality: gain must be finite");
}

void require_half_width(double half_width, const char* function) {
  require(std::isfinite(half_width) && half_width >= 0.0,
          std::string("GainLocality::") + function + ": half_width must be finite and >= 0, got " +
              std::to_string(half_width));
}

Eigen::VectorXd node_indices(Eigen::Index count) {
  return Eigen::VectorXd::LinSpaced(count, 0.0, static_cast<double>(count - 1));
}

}  // namespace

GainLocality::GainLocality(const Eigen::Ref<const Eigen::MatrixXd>& gain)
    : GainLocality(gain, node_indices(gain.rows()), node_indices(gain.cols())) {
  require(gain.rows() == gain.cols(), "GainLocality: a node-indexed gain must be square, got " +
                                          shape(gain) +
                                          " (give row and column positions otherwise)");
}

GainLocality::GainLocality(const Eigen::Ref<const Eigen::MatrixXd>& gain,
                           const Eigen::Ref<const Eigen::VectorXd>& row_positions,
                           const Eigen::Ref<const Eigen::VectorXd>& column_positions)
    : gain_(gain) {
  require_finite_gain(gain);
  require(row_positions.size() == gain.rows() && column_positions.size() == gain.cols(),
          "GainLocality: " + std::to_string(row_positions.size()) + " row and " +
              std::to_string(column_positions.size()) + " column positions for a " + shape(gain) +
              " gain");
  require(row_positions.allFinite() && column_positions.allFinite(),
          "GainLocality: positions must be finite");
  distances_.resize(gain.rows(), gain.cols());
  for (Eigen::Index i = 0; i < gain.rows(); ++i) {
    for (Eigen::Index j = 0; j < gain.cols(); ++j) {
      distances_(i, j) = std::abs(row_positions(i) - column_positions(j));
    }
  }
  const double largest_position =
      std::max(row_positions.cwiseAbs().maxCoeff(), column_positions.cwiseAbs().maxCoeff());
  distance_slack_ = 8.0 * std::numeric_limits<double>::epsilon() * largest_position;
}

bool GainLocality::within(double distance, double half_width) const noexcept {
  return distance <= half_width + distance_slack_;
}

std::vector<DistanceBin> GainLocality::distance_profile() const {
  const int largest = static_cast<int>(std::lround(distances_.maxCoeff()));
  std::vector<DistanceBin> bins(static_cast<std::size_t>(largest) + 1);
  for (int d = 0; d <= largest; ++d) bins[static_cast<std::size_t>(d)].distance = d;
  for (Eigen::Index i = 0; i < gain_.rows(); ++i) {
    for (Eigen::Index j = 0; j < gain_.cols(); ++j) {
      DistanceBin& bin = bins[static_cast<std::size_t>(std::lround(distances_(i, j)))];
      const double magnitude = std::abs(gain_(i, j));
      ++bin.entries;
      bin.mean_abs += magnitude;  // the sum until divided below
      bin.max_abs = std::max(bin.max_abs, magnitude);
    }
  }
  for (DistanceBin& bin : bins) {
    if (bin.entries > 0) bin.mean_abs /= bin.entries;
  }
  return bins;
}

DecayFit GainLocality::fit_decay(const DecayFitOptions& options) const {
  require(options.min_distance >= 0 &&
              (options.max_distance == -1 || options.max_distance >= options.min_distance),
          "GainLocality::fit_decay: need 0 <= min_distance <= max_distance (or max_distance = "
          "-1), got " +
              std::to_string(options.min_distance) + ", " + std::to_string(options.max_distance));
  require(options.noise_floor >= 0.0 && options.noise_floor < 1.0,
          "GainLocality::fit_decay: noise_floor must lie in [0, 1), got " +
              std::to_string(options.noise_floor));
  const double floor = options.noise_floor * gain_.cwiseAbs().maxCoeff();
  std::vector<double> d, log_magnitude;
  for (const DistanceBin& bin : distance_profile()) {
    const bool in_range = bin.distance >= options.min_distance &&
                          (options.max_distance == -1 || bin.distance <= options.max_distance);
    if (in_range && bin.max_abs > 0.0 && bin.max_abs > floor) {
      d.push_back(bin.distance);
      log_magnitude.push_back(std::log(bin.max_abs));
    }
  }
  if (d.size() < 2) {
    throw NumericalError("GainLocality::fit_decay: " + std::to_string(d.size()) +
                         " distance(s) with |gain| above the noise floor in [" +
                         std::to_string(options.min_distance) + ", " +
                         std::to_string(options.max_distance) + "]: no decay to fit");
  }
  const double count = static_cast<double>(d.size());
  const double mean_d = std::accumulate(d.begin(), d.end(), 0.0) / count;
  const double mean_log = std::accumulate(log_magnitude.begin(), log_magnitude.end(), 0.0) / count;
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t p = 0; p < d.size(); ++p) {
    sxx += (d[p] - mean_d) * (d[p] - mean_d);
    sxy += (d[p] - mean_d) * (log_magnitude[p] - mean_log);
  }
  const double slope = sxy / sxx;
  const double intercept = mean_log - slope * mean_d;
  double squared_residuals = 0.0;
  for (std::size_t p = 0; p < d.size(); ++p) {
    const double r = log_magnitude[p] - (intercept + slope * d[p]);
    squared_residuals += r * r;
  }
  DecayFit fit;
  fit.rate = -slope;
  fit.amplitude = std::exp(intercept);
  fit.first_distance = static_cast<int>(d.front());
  fit.last_distance = static_cast<int>(d.back());
  fit.points = static_cast<int>(d.size());
  fit.rms_log_residual = std::sqrt(squared_residuals / count);
  return fit;
}

BandFraction GainLocality::band_fraction(double half_width) const {
  require_half_width(half_width, "band_fraction");
  BandFraction band;
  band.half_width = half_width;
  band.per_row.resize(gain_.rows());
  for (Eigen::Index i = 0; i < gain_.rows(); ++i) {
    double inside = 0.0, total = 0.0;
    for (Eigen::Index j = 0; j < gain_.cols(); ++j) {
      const double magnitude = std::abs(gain_(i, j));
      total += magnitude;
      if (within(distances_(i, j), half_width)) inside += magnitude;
    }
    band.per_row(i) = total > 0.0 ? inside / total : 1.0;
  }
  band.minimum = band.per_row.minCoeff();
  band.mean = band.per_row.mean();
  return band;
}

std::vector<BandFraction> GainLocality::band_fractions(
    const std::vector<double>& half_widths) const {
  std::vector<BandFraction> bands;
  bands.reserve(half_widths.size());
  for (const double k : half_widths) bands.push_back(band_fraction(k));
  return bands;
}

double GainLocality::bandwidth(double fraction) const {
  require(fraction > 0.0 && fraction <= 1.0,
          "GainLocality::bandwidth: fraction must lie in (0, 1], got " + std::to_string(fraction));
  double result = 0.0;
  std::vector<Eigen::Index> order(static_cast<std::size_t>(gain_.cols()));
  for (Eigen::Index i = 0; i < gain_.rows(); ++i) {
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    std::sort(order.begin(), order.end(),
              [&](Eigen::Index a, Eigen::Index b) { return distances_(i, a) > distances_(i, b); });
    const double allowed = (1.0 - fraction) * gain_.row(i).cwiseAbs().sum();
    // Walk the distinct distances from the farthest inward: the band +-k with k the current
    // distance leaves out `tail`, everything strictly farther.
    double tail = 0.0;
    std::size_t p = 0;
    double row_bandwidth = distances_(i, order[0]);
    while (p < order.size()) {
      const double k = distances_(i, order[p]);
      if (tail > allowed) break;
      row_bandwidth = k;
      while (p < order.size() && distances_(i, order[p]) == k) {
        tail += std::abs(gain_(i, order[p]));
        ++p;
      }
    }
    result = std::max(result, row_bandwidth);
  }
  return result;
}

Eigen::MatrixXd GainLocality::banded(double half_width) const {
  require_half_width(half_width, "banded");
  Eigen::MatrixXd truncated = gain_;
  for (Eigen::Index i = 0; i < gain_.rows(); ++i) {
    for (Eigen::Index j = 0; j < gain_.cols(); ++j) {
      if (!within(distances_(i, j), half_width)) truncated(i, j) = 0.0;
    }
  }
  return truncated;
}

}  // namespace beamlqr::analysis
