// libFuzzer target: solve_care's input validation. The input becomes small matrices A (n x n),
// B (n x m), Q, R and the options, with entries drawn from a table of edge values (0, +-1,
// tiny, huge, +-DBL_MAX, +-inf, NaN, denormal) or read raw. solve_care may only return, or
// throw what it documents (std::invalid_argument, beamlqr::NumericalError); a Success must
// carry a finite P and gain, a positive margin and a forward-error estimate within the bound.
// Anything else, or a sanitizer report, is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <stdexcept>

#include "beamlqr/control/care.hpp"
#include "beamlqr/core/error.hpp"

namespace {

// Reads the fuzzer's bytes in order; zeros once they run out.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t byte() { return position_ < size_ ? data_[position_++] : 0; }

  // A selector byte: below the table's size an edge value, else the next eight bytes.
  double entry() {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    constexpr double kMax = std::numeric_limits<double>::max();
    static const double kEdgeValues[] = {0.0,
                                         1.0,
                                         -1.0,
                                         0.5,
                                         1e-300,
                                         -1e-300,
                                         1e300,
                                         -1e300,
                                         1e150,
                                         1e-150,
                                         kMax,
                                         -kMax,
                                         kInf,
                                         -kInf,
                                         std::numeric_limits<double>::quiet_NaN(),
                                         std::numeric_limits<double>::denorm_min()};
    constexpr std::size_t kEdges = sizeof kEdgeValues / sizeof kEdgeValues[0];
    const std::uint8_t selector = byte();
    if (selector < kEdges) return kEdgeValues[selector];
    std::uint8_t raw[sizeof(double)] = {};
    for (std::uint8_t& b : raw) b = byte();
    double value = 0.0;
    std::memcpy(&value, raw, sizeof value);
    return value;
  }

  Eigen::MatrixXd matrix(Eigen::Index rows, Eigen::Index cols) {
    Eigen::MatrixXd m(rows, cols);
    for (Eigen::Index j = 0; j < cols; ++j)
      for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = entry();
    return m;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t position_ = 0;
};

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "care_input_fuzzer: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ByteReader in(data, size);
  const Eigen::Index n = 1 + in.byte() % 4;
  const Eigen::Index m = 1 + in.byte() % 3;
  beamlqr::control::CareOptions options;
  options.method = static_cast<beamlqr::control::CareMethod>(in.byte() % 4);  // 3 is invalid
  const std::uint8_t flags = in.byte();
  options.balance = (flags & 1) != 0;
  options.estimate_condition = (flags & 8) != 0;
  options.max_iterations = static_cast<std::int8_t>(in.byte());
  options.max_refinement_steps = static_cast<std::int8_t>(in.byte()) % 8;
  const Eigen::MatrixXd A = in.matrix(n, n);
  const Eigen::MatrixXd B = in.matrix(n, m);
  Eigen::MatrixXd Q = in.matrix(n, n);
  Eigen::MatrixXd R = in.matrix(m, m);
  // Mostly symmetric Q and SPD R, so that the solver itself is reached, not only the checks.
  if (flags & 2) Q = (0.5 * (Q + Q.transpose())).eval();
  if (flags & 4) R = (R * R.transpose() + Eigen::MatrixXd::Identity(m, m)).eval();
  try {
    const beamlqr::control::CareResult result = beamlqr::control::solve_care(A, B, Q, R, options);
    if (result.info == beamlqr::ComputationInfo::Success) {
      if (!(result.P.allFinite() && result.gain.allFinite()))
        finding("Success with a non-finite P or gain");
      // Success means proven (CareResult::info).
      if (!(result.stability_margin > 0.0)) finding("Success without a positive margin");
      if (result.estimate_status != beamlqr::control::CareEstimateStatus::NotRequested &&
          !(result.forward_error_estimate <= options.max_forward_error))
        finding("Success with a forward-error estimate above the bound");
    }
  } catch (const std::invalid_argument&) {
  } catch (const beamlqr::NumericalError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "care_input_fuzzer: undocumented exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
