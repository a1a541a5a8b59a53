// libFuzzer target: solve_care under the exact scalings of the Riccati equation. The input
// picks a problem with a known solution, a method and balancing, and the exponents (t, s, i)
// of the scaling A 2^t, B 2^i, R 2^(s + 2i - t), Q 2^(t + s), whose solution is P 2^s
// (riccati_scaling.hpp). With the data representable, solve_care must return the scaled
// solution with Success - bit for bit when every exponent is a multiple of the scaling
// quantum - or throw a NumericalError that names the precision limit of double. A wrong
// success, a false "not stabilizable", an undocumented exception or a sanitizer report is a
// finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "../control/riccati_scaling_cases.hpp"
#include "beamlqr/control/care.hpp"
#include "beamlqr/control/riccati_scaling.hpp"
#include "beamlqr/core/error.hpp"

namespace {

using beamlqr::control::CareOptions;
using beamlqr::control::CareResult;
using beamlqr::control::scaled_by_power_of_two;
using Eigen::MatrixXd;

using beamlqr::testing::names_precision_limit;
using beamlqr::testing::scales_exactly;

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "care_scaling_fuzzer: %s\n", what.c_str());
  std::abort();
}

// An exponent in [-2200, 2200] from two bytes.
int exponent(const std::uint8_t* data, std::size_t size, std::size_t& position) {
  int value = 0;
  for (int k = 0; k < 2; ++k) value = 256 * value + (position < size ? data[position++] : 0);
  return value % 4401 - 2200;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::size_t position = 0;
  const std::uint8_t selector = position < size ? data[position++] : 0;
  static const std::vector<beamlqr::testing::RiccatiCase> cases =
      beamlqr::testing::small_riccati_cases();
  const beamlqr::testing::RiccatiCase& base_problem = cases[selector % cases.size()];
  CareOptions options;
  options.method = static_cast<beamlqr::control::CareMethod>((selector / 3) % 3);
  options.balance = (selector & 0x80) == 0;
  // The contract under test is scale invariance of the verdict: a configuration that is not
  // the default (no balancing, or another method) may break down at one scale and not at
  // another, so balanced Schur decides, as the unscaled problem's Success requires.
  options.fallback_to_schur = true;
  const int t = exponent(data, size, position), s = exponent(data, size, position),
            i = exponent(data, size, position);
  const int q = t + s, r = s + 2 * i - t;
  if (!scales_exactly(base_problem.A, t) || !scales_exactly(base_problem.B, i) ||
      !scales_exactly(base_problem.Q, q) || !scales_exactly(base_problem.R, r))
    return 0;  // the caller's data themselves are not representable
  const CareResult base = beamlqr::control::solve_care(base_problem.A, base_problem.B,
                                                       base_problem.Q, base_problem.R, options);
  if (base.info != beamlqr::ComputationInfo::Success) finding("the unscaled problem fails");
  try {
    const CareResult result = beamlqr::control::solve_care(
        scaled_by_power_of_two(base_problem.A, t), scaled_by_power_of_two(base_problem.B, i),
        scaled_by_power_of_two(base_problem.Q, q), scaled_by_power_of_two(base_problem.R, r),
        options);
    if (result.info != beamlqr::ComputationInfo::Success)
      finding("a scaled problem is not solved: " + result.report() + ": " + result.info_detail);
    const MatrixXd unscaled = scaled_by_power_of_two(result.P, -s);
    constexpr int kQuantum = beamlqr::control::kRiccatiScalingQuantum;
    if (t % kQuantum == 0 && s % kQuantum == 0 && i % kQuantum == 0) {
      if (!(unscaled == base.P)) finding("a scaling by 2^64k is not bit-identical");
    } else {
      // Both within their forward-error estimates of the exact solution.
      const double difference =
          (unscaled - base.P).cwiseAbs().maxCoeff() / base.P.cwiseAbs().maxCoeff();
      const double bound = std::sqrt(static_cast<double>(base.P.size())) *
                           (result.forward_error_estimate + base.forward_error_estimate);
      if (!(difference <= bound)) finding("a scaled solution differs beyond its estimates");
    }
  } catch (const beamlqr::NumericalError& error) {
    if (!names_precision_limit(error.what()))
      finding(std::string("a refusal that does not name the precision limit: ") + error.what());
  } catch (const std::exception& e) {
    finding(std::string("undocumented exception: ") + e.what());
  }
  return 0;
}
