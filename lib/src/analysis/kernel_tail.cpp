#include "beamlqr/analysis/kernel_tail.hpp"

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "beamlqr/core/error.hpp"

namespace beamlqr::analysis {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

KernelTail fit_kernel_tail(const Eigen::Ref<const Eigen::VectorXd>& points,
                           const Eigen::Ref<const Eigen::VectorXd>& values, double x0, double s_min,
                           double s_max, double algebraic_power, double relative_floor) {
  require(points.size() == values.size() && points.size() >= 3,
          "fit_kernel_tail: need at least 3 points and one value per point, got " +
              std::to_string(points.size()) + " points and " + std::to_string(values.size()) +
              " values");
  require(0.0 < s_min && s_min < s_max && relative_floor > 0.0,
          "fit_kernel_tail: need 0 < s_min < s_max and relative_floor > 0, got s_min = " +
              std::to_string(s_min) + ", s_max = " + std::to_string(s_max) +
              ", relative_floor = " + std::to_string(relative_floor));
  Eigen::Index diagonal = -1;
  for (Eigen::Index i = 0; i < points.size(); ++i) {
    require(i == 0 || points(i) > points(i - 1), "fit_kernel_tail: points must increase strictly");
    if (points(i) == x0) diagonal = i;
  }
  require(diagonal >= 0, "fit_kernel_tail: x0 = " + std::to_string(x0) + " is not a grid point");
  const double floor = relative_floor * std::abs(values(diagonal));

  std::vector<double> offsets;
  std::vector<double> logs;
  std::vector<double> zeros;
  for (Eigen::Index i = diagonal + 1; i + 1 < points.size(); ++i) {
    const double s = points(i) - x0;
    if (s > s_max) break;
    if (s < s_min) continue;
    const double a = std::abs(values(i));
    if (a >= floor && a > std::abs(values(i - 1)) && a >= std::abs(values(i + 1))) {
      offsets.push_back(s);
      logs.push_back(std::log(a) + algebraic_power * std::log(s));
    }
    if ((values(i) > 0.0) != (values(i + 1) > 0.0)) {
      const double t = values(i) / (values(i) - values(i + 1));  // linear interpolation
      zeros.push_back(s + t * (points(i + 1) - points(i)));
    }
  }
  // Zeros count only up to the last extremum above the floor: beyond it they are rounding.
  if (!offsets.empty())
    while (!zeros.empty() && zeros.back() > offsets.back()) zeros.pop_back();

  KernelTail tail;
  tail.extrema = static_cast<int>(offsets.size());
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (offsets.size() < 3) {
    tail.decay_rate = tail.wavenumber = tail.fit_residual = kNaN;
    return tail;
  }
  // Least squares log = a - alpha s.
  const auto n = static_cast<Eigen::Index>(offsets.size());
  Eigen::MatrixXd design(n, 2);
  Eigen::VectorXd rhs(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    design(i, 0) = 1.0;
    design(i, 1) = -offsets[static_cast<std::size_t>(i)];
    rhs(i) = logs[static_cast<std::size_t>(i)];
  }
  const Eigen::Vector2d fit = design.colPivHouseholderQr().solve(rhs);
  tail.decay_rate = fit(1);
  tail.fit_residual = (design * fit - rhs).norm() / std::sqrt(static_cast<double>(n));
  tail.wavenumber = zeros.size() >= 2 ? kPi * static_cast<double>(zeros.size() - 1) /
                                            (zeros.back() - zeros.front())
                                      : kNaN;
  return tail;
}

}  // namespace beamlqr::analysis
