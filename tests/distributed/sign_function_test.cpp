// The private Lyapunov sign iteration of the distributed Newton step (Roberts 1971) on
// equations with a known solution, and its sign(F) as the stability test of the closed loop.
#include "sign_function.hpp"  // private (lib/src/distributed)

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "beamlqr/distributed/distributed_matrix.hpp"
#include "beamlqr/distributed/process_grid.hpp"

namespace {

using beamlqr::ComputationInfo;
using beamlqr::distributed::DistributedMatrix;
using beamlqr::distributed::ProcessGrid;
using Eigen::MatrixXd;

constexpr int kOrder = 40;
// F = -2 I + E with ||E||_2 <= 0.3: the Lyapunov operator X -> F^T X + X F has condition
// <= 2 ||F|| / (2 (2 - 0.3)) < 1.5, and each of the ~6 steps adds a relative rounding of
// order n eps; 100 n eps covers both with a wide margin.
const double kTolerance = 100.0 * kOrder * std::numeric_limits<double>::epsilon();

MatrixXd perturbation(double size) {
  const MatrixXd E = MatrixXd::Random(kOrder, kOrder);  // the same on every rank (same seed)
  return size * E / E.operatorNorm();
}

}  // namespace

TEST_CASE("lyapunov_sign_function: F^T X + X F = C for a stable F, and sign(F) = -I",
          "[distributed]") {
  std::srand(17);
  const MatrixXd F = -2.0 * MatrixXd::Identity(kOrder, kOrder) + perturbation(0.3);
  const MatrixXd Y = MatrixXd::Random(kOrder, kOrder);
  const MatrixXd X = Y * Y.transpose() + MatrixXd::Identity(kOrder, kOrder);
  const MatrixXd C = F.transpose() * X + X * F;
  for (const int block : {3, 16}) {
    const ProcessGrid grid = ProcessGrid::squarest(MPI_COMM_WORLD, block);
    DistributedMatrix F_distributed = DistributedMatrix::scatter(grid, F);
    DistributedMatrix C_distributed = DistributedMatrix::scatter(grid, C);
    const beamlqr::distributed::detail::SignIteration iteration =
        beamlqr::distributed::detail::lyapunov_sign_function(F_distributed, C_distributed, 50);
    const MatrixXd solution = C_distributed.gather();
    const MatrixXd sign = F_distributed.gather();
    CHECK(iteration.info == ComputationInfo::Success);
    if (grid.is_root()) {
      CHECK((solution - X).norm() / X.norm() <= kTolerance);
      CHECK((sign + MatrixXd::Identity(kOrder, kOrder)).norm() <= kTolerance);
    }
  }
}

TEST_CASE("lyapunov_sign_function: an unstable F has sign(F) + I of norm >= 1", "[distributed]") {
  // One eigenvalue of F at +1: sign(F) has an eigenvalue +1, so ||sign(F) + I|| >= 2, which
  // the Newton step reads as "P not stabilizing" (threshold 1).
  std::srand(18);
  MatrixXd F = -2.0 * MatrixXd::Identity(kOrder, kOrder);
  F(0, 0) = 1.0;
  F += perturbation(0.1);
  const MatrixXd C = MatrixXd::Identity(kOrder, kOrder);
  const ProcessGrid grid = ProcessGrid::squarest(MPI_COMM_WORLD, 8);
  DistributedMatrix F_distributed = DistributedMatrix::scatter(grid, F);
  DistributedMatrix C_distributed = DistributedMatrix::scatter(grid, C);
  const beamlqr::distributed::detail::SignIteration iteration =
      beamlqr::distributed::detail::lyapunov_sign_function(F_distributed, C_distributed, 50);
  const MatrixXd sign = F_distributed.gather();
  CHECK(iteration.info == ComputationInfo::Success);
  if (grid.is_root()) {
    CHECK((sign + MatrixXd::Identity(kOrder, kOrder)).cwiseAbs().colwise().sum().maxCoeff() >= 1.0);
  }
}

TEST_CASE("lyapunov_sign_function: a zero right-hand side gives X = 0", "[distributed]") {
  std::srand(19);
  const MatrixXd F = -2.0 * MatrixXd::Identity(kOrder, kOrder) + perturbation(0.3);
  const ProcessGrid grid = ProcessGrid::squarest(MPI_COMM_WORLD, 8);
  DistributedMatrix F_distributed = DistributedMatrix::scatter(grid, F);
  DistributedMatrix C_distributed(grid, kOrder, kOrder);
  const beamlqr::distributed::detail::SignIteration iteration =
      beamlqr::distributed::detail::lyapunov_sign_function(F_distributed, C_distributed, 50);
  const MatrixXd solution = C_distributed.gather();
  CHECK(iteration.info == ComputationInfo::Success);
  if (grid.is_root()) CHECK(solution.norm() == 0.0);
}
