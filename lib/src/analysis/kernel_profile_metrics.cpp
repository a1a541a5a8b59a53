#include "beamlqr/analysis/kernel_profile_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "beamlqr/core/error.hpp"

namespace beamlqr::analysis {
namespace {

// Where the interpolant crosses `level` between points i and j (values on either side).
double crossing(const Eigen::Ref<const Eigen::VectorXd>& points,
                const Eigen::Ref<const Eigen::VectorXd>& values, Eigen::Index i, Eigen::Index j,
                double level) {
  const double t = (level - values(i)) / (values(j) - values(i));
  return points(i) + t * (points(j) - points(i));
}

struct Interval {
  double left;
  double right;
  Eigen::Index first;  // first grid index inside
  Eigen::Index last;   // last grid index inside
};

// The connected interval around index centre on which the profile stays above `level`
// (>= when inclusive), its ends interpolated linearly and clipped to the grid.
Interval level_interval(const Eigen::Ref<const Eigen::VectorXd>& points,
                        const Eigen::Ref<const Eigen::VectorXd>& values, Eigen::Index centre,
                        double level, bool inclusive) {
  const auto above = [&](Eigen::Index i) {
    return inclusive ? values(i) >= level : values(i) > level;
  };
  Interval interval{points(centre), points(centre), centre, centre};
  while (interval.first > 0 && above(interval.first - 1)) --interval.first;
  while (interval.last + 1 < points.size() && above(interval.last + 1)) ++interval.last;
  interval.left = interval.first == 0
                      ? points(0)
                      : crossing(points, values, interval.first - 1, interval.first, level);
  interval.right = interval.last + 1 == points.size()
                       ? points(points.size() - 1)
                       : crossing(points, values, interval.last, interval.last + 1, level);
  return interval;
}

// int |f| over one cell of a linear f from value f1 to f2, length h; exact also when f changes
// sign inside the cell (two triangles).
double abs_linear_cell(double f1, double f2, double h) {
  const double a1 = std::abs(f1), a2 = std::abs(f2);
  if (a1 + a2 == 0.0) return 0.0;
  if ((f1 >= 0.0) == (f2 >= 0.0)) return 0.5 * h * (a1 + a2);
  return 0.5 * h * (a1 * a1 + a2 * a2) / (a1 + a2);
}

}  // namespace

double integrate_abs_piecewise_linear(const Eigen::Ref<const Eigen::VectorXd>& points,
                                      const Eigen::Ref<const Eigen::VectorXd>& values, double a,
                                      double b) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i + 1 < points.size(); ++i) {
    const double lo = std::max(a, points(i)), hi = std::min(b, points(i + 1));
    if (!(lo < hi)) continue;
    const double slope = (values(i + 1) - values(i)) / (points(i + 1) - points(i));
    const double f_lo = values(i) + slope * (lo - points(i));
    const double f_hi = values(i) + slope * (hi - points(i));
    sum += abs_linear_cell(f_lo, f_hi, hi - lo);
  }
  return sum;
}

KernelProfileMetrics measure_kernel_profile(const Eigen::Ref<const Eigen::VectorXd>& points,
                                            const Eigen::Ref<const Eigen::VectorXd>& values,
                                            double x0, double radius) {
  const Eigen::Index size = points.size();
  require(size >= 3 && values.size() == size,
          "measure_kernel_profile: need >= 3 points and as many values, got " +
              std::to_string(size) + " points and " + std::to_string(values.size()) + " values");
  require(std::isfinite(radius) && radius > 0.0,
          "measure_kernel_profile: radius must be positive, got " + std::to_string(radius));
  for (Eigen::Index i = 0; i < size; ++i) {
    require(std::isfinite(points(i)) && std::isfinite(values(i)),
            "measure_kernel_profile: non-finite point or value at index " + std::to_string(i));
    require(i == 0 || points(i) > points(i - 1),
            "measure_kernel_profile: points must be strictly increasing (index " +
                std::to_string(i) + ")");
  }
  const double* begin = points.data();
  const double* end = begin + size;
  const double* found = std::lower_bound(begin, end, x0);
  require(found != end && *found == x0,
          "measure_kernel_profile: x0 = " + std::to_string(x0) + " is not a grid point");
  const Eigen::Index centre = found - begin;

  KernelProfileMetrics metrics;
  metrics.peak = values(centre);
  require(metrics.peak > 0.0, "measure_kernel_profile: K(x0, x0) must be positive, got " +
                                  std::to_string(metrics.peak));
  Eigen::Index largest = 0;
  values.cwiseAbs().maxCoeff(&largest);
  metrics.peak_offset = largest == centre ? 0.0 : points(largest) - x0;

  const Interval half = level_interval(points, values, centre, 0.5 * metrics.peak, true);
  metrics.fwhm = half.right - half.left;
  const Interval lobe = level_interval(points, values, centre, 0.0, false);
  metrics.main_lobe_width = lobe.right - lobe.left;

  double side = 0.0, far = 0.0;
  for (Eigen::Index i = 0; i < size; ++i) {
    const double magnitude = std::abs(values(i));
    if (i < lobe.first || i > lobe.last) side = std::max(side, magnitude);
    if (std::abs(points(i) - x0) > radius) far = std::max(far, magnitude);
  }
  metrics.side_lobe_ratio = side / metrics.peak;
  metrics.far_ratio = far / metrics.peak;

  const double total = integrate_abs_piecewise_linear(points, values, points(0), points(size - 1));
  metrics.mass_fraction =
      integrate_abs_piecewise_linear(points, values, x0 - radius, x0 + radius) / total;
  return metrics;
}

}  // namespace beamlqr::analysis
