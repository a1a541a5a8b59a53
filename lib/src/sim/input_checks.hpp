#pragma once
// Argument checks shared by the sim propagators (private to lib/src/sim).

#include <Eigen/Core>
#include <string>

#include "beamlqr/core/error.hpp"

namespace beamlqr::sim::detail {

inline std::string shape(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

/// Throws unless every entry of `m` is finite; `what` names the function and the argument.
inline void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& m, const std::string& what) {
  require(m.allFinite(), what + " must be finite");
}

/// Output times: at least one, finite, strictly increasing (times(0) is the initial time).
inline void require_output_times(const Eigen::Ref<const Eigen::VectorXd>& times,
                                 const std::string& function) {
  require(times.size() >= 1, function + ": times must hold at least the initial time");
  require_finite(times, function + ": times");
  for (Eigen::Index k = 1; k < times.size(); ++k) {
    require(times(k) > times(k - 1), function + ": times must be strictly increasing, got t[" +
                                         std::to_string(k - 1) +
                                         "] = " + std::to_string(times(k - 1)) + " >= t[" +
                                         std::to_string(k) + "] = " + std::to_string(times(k)));
  }
}

/// A square, finite system matrix and a conforming finite initial state.
inline void require_system(const Eigen::Ref<const Eigen::MatrixXd>& A,
                           const Eigen::Ref<const Eigen::VectorXd>& x0,
                           const std::string& function) {
  require(A.rows() == A.cols() && A.rows() > 0,
          function + ": A must be square and non-empty, got " + shape(A));
  require(x0.size() == A.rows(),
          function + ": x0 has " + std::to_string(x0.size()) + " entries, A is " + shape(A));
  require_finite(A, function + ": A");
  require_finite(x0, function + ": x0");
}

}  // namespace beamlqr::sim::detail
