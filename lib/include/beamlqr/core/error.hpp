#pragma once
/// @file
/// Error types and status codes shared by every module.
///
/// Convention (README, "Errors"): bad input throws std::invalid_argument naming the
/// function and the offending values; a problem without a solution throws NumericalError;
/// an iteration limit is a ComputationInfo in the result, never an exception or silence.

#include <stdexcept>
#include <string>

namespace beamlqr {

/// Outcome of an iterative computation, in the spirit of Eigen's ComputationInfo.
enum class ComputationInfo { Success, NoConvergence, NumericalIssue };

/// Human-readable name of a ComputationInfo ("success", "no-convergence", ...).
[[nodiscard]] const char* to_string(ComputationInfo info) noexcept;

/// Thrown when a well-posed request has no numerical answer (no stabilizing Riccati
/// solution, a root finder that could not bracket, a singular factorization, ...).
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown when results cannot be written (unwritable directory, disk full, ...).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws std::invalid_argument with `message` when `condition` is false.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

}  // namespace beamlqr
