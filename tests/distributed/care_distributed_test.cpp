// solve_care_distributed against solve_care on the beam's distributed-actuator CARE and on
// CAREX cases, over every process grid the run's MPI_COMM_WORLD admits (mpirun -np 1, 2, 4),
// block sizes 2, 16 and 64, the full grid against a 1-process grid, and the error paths
// (each rank must throw the same error, never hang). Comparisons happen on the root after
// every collective of a test case, with CHECK, so that a failure cannot desynchronise ranks.
#include "beamlqr/distributed/care_distributed.hpp"

#include <mpi.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "beamlqr/control/care.hpp"
#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/distributed/distributed_matrix.hpp"
#include "beamlqr/distributed/process_grid.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "dense_operations.hpp"  // private (lib/src/distributed): workspace_size
#ifdef BEAMLQR_HAVE_CAREX
#include "carex.hpp"
#endif

namespace {

using beamlqr::ComputationInfo;
using beamlqr::distributed::DistributedCareOptions;
using beamlqr::distributed::DistributedCareResult;
using beamlqr::distributed::DistributedMatrix;
using beamlqr::distributed::ProcessGrid;
using beamlqr::distributed::solve_care_distributed;
using Eigen::MatrixXd;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();
// The target for the distributed solver's backward error; solve_care reaches 1-3 eps
// on these problems, and one Newton step brings the sign method's P there.
constexpr double kResidualTarget = 1e-13;
// First-order forward error bound of a P with relative residual r: cond * r (the condition
// number relates backward to forward error, Kenney & Hewer 1990), plus solve_care's own
// forward_error_estimate for the reference; the estimates are within a factor ~3 (they use
// a power-iteration estimate of ||Omega^-1||), taken 10-fold, plus n eps for the rounding
// of the comparison itself.
constexpr double kForwardErrorSafety = 10.0;

int world_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int world_size() {
  int size = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

// Every nprow x npcol factorisation of the world's size.
std::vector<std::pair<int, int>> grid_shapes() {
  std::vector<std::pair<int, int>> shapes;
  const int size = world_size();
  for (int rows = 1; rows <= size; ++rows) {
    if (size % rows == 0) shapes.emplace_back(rows, size / rows);
  }
  return shapes;
}

double relative_difference(const MatrixXd& P, const MatrixXd& reference) {
  return (P - reference).norm() / reference.norm();
}

// The tolerance for ||P - P_ref|| / ||P_ref|| (kForwardErrorSafety).
double forward_tolerance(const beamlqr::control::CareResult& reference, double residual) {
  return kForwardErrorSafety *
             (reference.forward_error_estimate + reference.condition_estimate * residual) +
         static_cast<double>(reference.P.rows()) * kEpsilon;
}

beamlqr::studies::LqrProblem beam_problem(int elements) {
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = elements;
  return beamlqr::studies::make_lqr_problem(beamlqr::studies::NodalLoads{}, parameters);
}

beamlqr::control::CareResult reference_solution(const MatrixXd& A, const MatrixXd& B,
                                                const MatrixXd& Q, const MatrixXd& R) {
  return beamlqr::control::solve_care(A, B, Q, R);
}

// Whether `text` is the same on every rank (the root's, broadcast and compared).
bool same_on_all_ranks(const std::string& text) {
  int length = static_cast<int>(text.size());
  MPI_Bcast(&length, 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string root_text = world_rank() == 0 ? text : std::string(length, ' ');
  MPI_Bcast(root_text.data(), length, MPI_CHAR, 0, MPI_COMM_WORLD);
  const int local = root_text == text ? 1 : 0;
  int all = 0;
  MPI_Allreduce(&local, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  return all != 0;
}

// The message of the std::invalid_argument that `call` throws ("" if none, "other: ..." for
// another exception), so that every rank finishes the call before any CHECK.
template <class Call>
std::string invalid_argument_of(Call call) {
  try {
    call();
  } catch (const std::invalid_argument& error) {
    return error.what();
  } catch (const std::exception& error) {
    return std::string("other: ") + error.what();
  }
  return "";
}

void check_against_reference(const DistributedCareResult& result,
                             const beamlqr::control::CareResult& reference) {
  CHECK(result.info == ComputationInfo::Success);
  CHECK(result.relative_residual <= kResidualTarget);
  if (world_rank() == 0) {
    REQUIRE(result.P.rows() == reference.P.rows());
    CHECK(relative_difference(result.P, reference.P) <=
          forward_tolerance(reference, result.relative_residual));
    CHECK(result.P == result.P.transpose());
    CHECK(relative_difference(result.gain, reference.gain) <=
          forward_tolerance(reference, result.relative_residual));
  }
}

}  // namespace

TEST_CASE("solve_care_distributed: the beam's distributed-actuator CARE as solve_care",
          "[distributed]") {
  struct Case {
    int elements, block;
  };
  for (const Case c : {Case{10, 2}, Case{10, 16}, Case{25, 16}, Case{50, 64}}) {
    const beamlqr::studies::LqrProblem problem = beam_problem(c.elements);
    const beamlqr::control::CareResult reference =
        reference_solution(problem.A, problem.B, problem.Q, problem.R);
    for (const auto& [rows, cols] : grid_shapes()) {
      INFO(c.elements << " elements, block " << c.block << ", grid " << rows << " x " << cols);
      const ProcessGrid grid(MPI_COMM_WORLD, rows, cols, c.block);
      const DistributedCareResult result =
          solve_care_distributed(grid, problem.A, problem.B, problem.Q, problem.R);
      INFO(result.report());
      CHECK(result.iterations > 0);
      CHECK(result.lyapunov_iterations > 0);
      // The Newton step is accepted and reduces the sign method's residual (4e-15 to 9e-14
      // on these models) to the round-off floor.
      CHECK(result.refinement_steps >= 1);
      CHECK(result.relative_residual < result.unrefined_relative_residual);
      check_against_reference(result, reference);
    }
  }
}

TEST_CASE("solve_care_distributed: data scaled by 2^64k give exactly the scaled solution",
          "[distributed][scaling]") {
  // The exact power-of-two scaling of solve_care (riccati_scaling.hpp): all four matrices by
  // 2^k leave P unchanged, Q and R by 2^k scale it by 2^k, and at multiples of the quantum
  // the scaled equation is bit-identical. Unscaled, 2^500 overflowed the sign iteration.
  const beamlqr::studies::LqrProblem problem = beam_problem(10);
  for (const auto& [rows, cols] : grid_shapes()) {
    const ProcessGrid grid(MPI_COMM_WORLD, rows, cols, 16);
    const DistributedCareResult base =
        solve_care_distributed(grid, problem.A, problem.B, problem.Q, problem.R);
    for (const int k : {-960, -512, -64, 64, 512, 960}) {
      INFO("grid " << rows << " x " << cols << ", k = " << k);
      const double c = std::ldexp(1.0, k);
      const DistributedCareResult same =
          solve_care_distributed(grid, c * problem.A, c * problem.B, c * problem.Q, c * problem.R);
      const DistributedCareResult weighted =
          solve_care_distributed(grid, problem.A, problem.B, c * problem.Q, c * problem.R);
      CHECK(same.relative_residual == base.relative_residual);
      CHECK(weighted.relative_residual == base.relative_residual);
      if (grid.is_root()) {
        CHECK(same.P == base.P);
        CHECK(weighted.P == c * base.P);
        CHECK(same.gain == base.gain);
        // The gain comes from the caller's c P, whose smallest entries are subnormal at
        // k = -960 (rounded below eps ||P||): equal to a few roundings, not bit for bit.
        CHECK(relative_difference(weighted.gain, base.gain) <=
              16.0 * std::numeric_limits<double>::epsilon());
      }
    }
  }
}

TEST_CASE("solve_care_distributed: the condition estimate is solve_care's", "[distributed]") {
  for (const int elements : {10, 25}) {
    const beamlqr::studies::LqrProblem problem = beam_problem(elements);
    const beamlqr::control::CareResult reference =
        reference_solution(problem.A, problem.B, problem.Q, problem.R);
    for (const auto& [rows, cols] : grid_shapes()) {
      INFO(elements << " elements, grid " << rows << " x " << cols);
      const ProcessGrid grid(MPI_COMM_WORLD, rows, cols, 16);
      DistributedCareOptions options;
      options.estimate_condition = false;
      const DistributedCareResult plain =
          solve_care_distributed(grid, problem.A, problem.B, problem.Q, problem.R, options);
      CHECK(std::isnan(plain.condition_estimate));
      CHECK(plain.estimate_status == beamlqr::control::CareEstimateStatus::NotRequested);
      // The stability proof needs no estimate: the margin is there either way.
      CHECK(plain.stability_margin > 0.0);
      options.estimate_condition = true;
      const DistributedCareResult result =
          solve_care_distributed(grid, problem.A, problem.B, problem.Q, problem.R, options);
      INFO(result.report() << "; solve_care: " << reference.report());
      // The same power-method estimate of ||Omega^-1|| from the same start; each comes within
      // 15% below the converged value on the beam models (lyapunov_norm_estimate.hpp), so
      // the two agree within that factor whichever solver's rounding they carry.
      const double ratio = result.condition_estimate / reference.condition_estimate;
      CHECK(ratio >= 0.85);
      CHECK(ratio <= 1.0 / 0.85);
      const double forward = result.forward_error_estimate / reference.forward_error_estimate;
      // The forward error estimates also share the residuals' rounding term, which
      // dominates at round-off: within the same factor, times the residuals' ratio (<= 4).
      CHECK(forward >= 0.85 / 4.0);
      CHECK(forward <= 4.0 / 0.85);
      CHECK(result.estimate_seconds > 0.0);
      CHECK(result.relative_residual == plain.relative_residual);
    }
  }
}

TEST_CASE("solve_care_distributed: the full grid and a 1-process grid agree to round-off",
          "[distributed]") {
  const beamlqr::studies::LqrProblem problem = beam_problem(20);
  const beamlqr::control::CareResult reference =
      reference_solution(problem.A, problem.B, problem.Q, problem.R);
  DistributedCareResult single;
  if (world_rank() == 0) {
    const ProcessGrid alone(MPI_COMM_SELF, 1, 1, 16);
    single = solve_care_distributed(alone, problem.A, problem.B, problem.Q, problem.R);
  }
  const ProcessGrid grid = ProcessGrid::squarest(MPI_COMM_WORLD, 16);
  const DistributedCareResult full =
      solve_care_distributed(grid, problem.A, problem.B, problem.Q, problem.R);
  check_against_reference(full, reference);
  if (world_rank() == 0) {
    check_against_reference(single, reference);
    const double difference = relative_difference(full.P, single.P);
    // Both are within their forward error of the exact P; the bound holds for either.
    CHECK(difference <=
          forward_tolerance(reference, std::max(full.relative_residual, single.relative_residual)));
    CHECK(full.iterations == single.iterations);
    WARN("1 vs " << world_size() << " processes: ||P_N - P_1||_F / ||P_1||_F = " << difference
                 << ", residuals " << single.relative_residual << " and "
                 << full.relative_residual);
  }
}

TEST_CASE("solve_care_distributed: distributed input, never gathered", "[distributed]") {
  const beamlqr::studies::LqrProblem problem = beam_problem(10);
  const beamlqr::control::CareResult reference =
      reference_solution(problem.A, problem.B, problem.Q, problem.R);
  const MatrixXd G = problem.B * problem.R.llt().solve(problem.B.transpose());
  const MatrixXd G_symmetric = (G + G.transpose()) / 2.0;
  const ProcessGrid grid = ProcessGrid::squarest(MPI_COMM_WORLD, 8);
  const DistributedMatrix A = DistributedMatrix::scatter(grid, problem.A);
  const DistributedMatrix G_distributed = DistributedMatrix::scatter(grid, G_symmetric);
  const DistributedMatrix Q = DistributedMatrix::scatter(grid, problem.Q);
  const DistributedCareResult result = solve_care_distributed(A, G_distributed, Q);
  const MatrixXd P = result.P_distributed->gather();
  INFO(result.report());
  CHECK(result.info == ComputationInfo::Success);
  CHECK(result.relative_residual <= kResidualTarget);
  CHECK(result.P.size() == 0);
  if (world_rank() == 0) {
    CHECK(relative_difference(P, reference.P) <=
          forward_tolerance(reference, result.relative_residual));
  }
}

#ifdef BEAMLQR_HAVE_CAREX
TEST_CASE("solve_care_distributed: CAREX cases as solve_care", "[distributed][carex]") {
  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  const std::vector<beamlqr::carex::CarexCase> cases = {
      {1, 1, kNaN, 0}, {1, 6, kNaN, 0}, {2, 3, 1.0, 0}, {3, 1, kNaN, 20}, {4, 4, kNaN, 10}};
  const ProcessGrid grid = ProcessGrid::squarest(MPI_COMM_WORLD, 4);
  for (const beamlqr::carex::CarexCase& example : cases) {
    const beamlqr::carex::CarexProblem problem = beamlqr::carex::generate(example);
    INFO(beamlqr::carex::to_string(example));
    const beamlqr::control::CareResult reference =
        reference_solution(problem.A, problem.B, problem.Q, problem.R);
    const DistributedCareResult result =
        solve_care_distributed(grid, problem.A, problem.B, problem.Q, problem.R);
    INFO(result.report());
    check_against_reference(result, reference);
  }
}
#endif

TEST_CASE("solve_care_distributed: bad input throws the same error on every rank",
          "[distributed]") {
  const beamlqr::studies::LqrProblem problem = beam_problem(5);
  const ProcessGrid grid = ProcessGrid::squarest(MPI_COMM_WORLD, 4);
  const Eigen::Index n = problem.A.rows();

  SECTION("B with the wrong number of rows") {
    const MatrixXd B = problem.B.topRows(n - 1);
    const std::string message = invalid_argument_of(
        [&] { (void)solve_care_distributed(grid, problem.A, B, problem.Q, problem.R); });
    CHECK_THAT(message, Catch::Contains("B must have"));
    CHECK(same_on_all_ranks(message));
  }
  SECTION("a non-finite entry on the root's dense input") {
    MatrixXd Q = problem.Q;
    Q(1, 1) = std::numeric_limits<double>::quiet_NaN();
    const std::string message = invalid_argument_of(
        [&] { (void)solve_care_distributed(grid, problem.A, problem.B, Q, problem.R); });
    CHECK_THAT(message, Catch::Contains("non-finite"));
    CHECK(same_on_all_ranks(message));
  }
  SECTION("a non-finite entry held by the last rank only") {
    DistributedMatrix A = DistributedMatrix::scatter(grid, problem.A);
    const DistributedMatrix G = DistributedMatrix::scatter(grid, MatrixXd::Identity(n, n));
    const DistributedMatrix Q = DistributedMatrix::scatter(grid, problem.Q);
    if (grid.rank() == grid.size() - 1 && A.local_rows() > 0 && A.local_cols() > 0) {
      A.local()(0, 0) = std::numeric_limits<double>::infinity();
    }
    const std::string message = invalid_argument_of([&] { (void)solve_care_distributed(A, G, Q); });
    CHECK_THAT(message, Catch::Contains("non-finite"));
    CHECK(same_on_all_ranks(message));
  }
  SECTION("distributed matrices of different sizes") {
    const DistributedMatrix A = DistributedMatrix::scatter(grid, problem.A);
    const DistributedMatrix G = DistributedMatrix::scatter(grid, MatrixXd::Identity(n + 1, n + 1));
    const DistributedMatrix Q = DistributedMatrix::scatter(grid, problem.Q);
    const std::string message = invalid_argument_of([&] { (void)solve_care_distributed(A, G, Q); });
    CHECK_THAT(message, Catch::Contains("must be n x n"));
    CHECK(same_on_all_ranks(message));
  }
  SECTION("a non-symmetric distributed Q") {
    MatrixXd Q = problem.Q;
    Q(0, 1) += 1.0;
    const DistributedMatrix A = DistributedMatrix::scatter(grid, problem.A);
    const DistributedMatrix G = DistributedMatrix::scatter(grid, MatrixXd::Identity(n, n));
    const DistributedMatrix Q_distributed = DistributedMatrix::scatter(grid, Q);
    const std::string message =
        invalid_argument_of([&] { (void)solve_care_distributed(A, G, Q_distributed); });
    CHECK_THAT(message, Catch::Contains("Q is not symmetric"));
    CHECK(same_on_all_ranks(message));
  }
  SECTION("R not positive definite") {
    const MatrixXd R = -problem.R;
    const std::string message = invalid_argument_of(
        [&] { (void)solve_care_distributed(grid, problem.A, problem.B, problem.Q, R); });
    CHECK_THAT(message, Catch::Contains("R is not positive definite"));
    CHECK(same_on_all_ranks(message));
  }
  SECTION("invalid options") {
    DistributedCareOptions options;
    options.max_iterations = 0;
    const std::string message = invalid_argument_of([&] {
      (void)solve_care_distributed(grid, problem.A, problem.B, problem.Q, problem.R, options);
    });
    CHECK_THAT(message, Catch::Contains("max_iterations"));
    CHECK(same_on_all_ranks(message));
  }
  SECTION("A, G and Q on different grids") {
    const ProcessGrid other = ProcessGrid::squarest(MPI_COMM_WORLD, 4);
    const DistributedMatrix A = DistributedMatrix::scatter(grid, problem.A);
    const DistributedMatrix G = DistributedMatrix::scatter(other, MatrixXd::Identity(n, n));
    const DistributedMatrix Q = DistributedMatrix::scatter(grid, problem.Q);
    const std::string message = invalid_argument_of([&] { (void)solve_care_distributed(A, G, Q); });
    CHECK_THAT(message, Catch::Contains("same grid"));
    CHECK(same_on_all_ranks(message));
  }
  SECTION("an empty matrix to scatter") {
    const std::string message =
        invalid_argument_of([&] { (void)DistributedMatrix::scatter(grid, MatrixXd(0, 3)); });
    CHECK_THAT(message, Catch::Contains("empty"));
    CHECK(same_on_all_ranks(message));
  }
  SECTION("a block size below 1") {
    const std::string message =
        invalid_argument_of([] { ProcessGrid(MPI_COMM_WORLD, 1, world_size(), 0); });
    CHECK_THAT(message, Catch::Contains("must all be >= 1"));
    CHECK(same_on_all_ranks(message));
  }
  SECTION("a grid that does not fit the communicator") {
    const std::string message =
        invalid_argument_of([] { ProcessGrid(MPI_COMM_WORLD, world_size() + 1, 1, 4); });
    CHECK_THAT(message, Catch::Contains("does not fit"));
    CHECK(same_on_all_ranks(message));
  }
}

TEST_CASE("solve_care_distributed: a singular sign iterate is a NumericalError on every rank",
          "[distributed]") {
  // A = 0, B = 0: W = J H = [-Q, 0; 0, 0] is singular at the first step (no stabilizing P).
  const ProcessGrid grid = ProcessGrid::squarest(MPI_COMM_WORLD, 2);
  const MatrixXd A = MatrixXd::Zero(4, 4), B = MatrixXd::Zero(4, 1);
  const MatrixXd Q = MatrixXd::Identity(4, 4), R = MatrixXd::Identity(1, 1);
  std::string message;
  try {
    (void)solve_care_distributed(grid, A, B, Q, R);
  } catch (const beamlqr::NumericalError& error) {
    message = error.what();
  }
  CHECK_THAT(message, Catch::Contains("singular"));
  CHECK(same_on_all_ranks(message));
}

TEST_CASE("solve_care_distributed: the iteration limit is a status on every rank",
          "[distributed]") {
  const beamlqr::studies::LqrProblem problem = beam_problem(10);
  const ProcessGrid grid = ProcessGrid::squarest(MPI_COMM_WORLD, 16);
  DistributedCareOptions options;
  options.max_iterations = 2;
  const DistributedCareResult result =
      solve_care_distributed(grid, problem.A, problem.B, problem.Q, problem.R, options);
  CHECK(result.info == ComputationInfo::NoConvergence);
  CHECK(result.iterations == 2);
  CHECK(result.refinement_steps == 0);
  CHECK(result.lyapunov_iterations == 0);
  CHECK(same_on_all_ranks(beamlqr::to_string(result.info)));
}

TEST_CASE("solve_care_distributed: a block far larger than the matrix is clamped to 2n",
          "[distributed]") {
  // 36 states, W of order 72: a block of 10^6 once made ScaLAPACK ask for (LOCr + NB) NB
  // workspace doubles, which overflowed int (std::length_error). Every block >= 72 leaves each
  // matrix whole on process (0, 0), so the clamped solve is the 72-block one, to the bit.
  const beamlqr::studies::LqrProblem problem = beam_problem(10);
  const int n = static_cast<int>(problem.A.rows());
  REQUIRE(n == 36);
  const MatrixXd G = problem.B * problem.R.inverse() * problem.B.transpose();
  for (const auto& [rows, cols] : grid_shapes()) {
    INFO("grid " << rows << " x " << cols);
    const ProcessGrid huge(MPI_COMM_WORLD, rows, cols, 1'000'000);
    const ProcessGrid exact(MPI_COMM_WORLD, rows, cols, 2 * n);
    const DistributedCareResult clamped =
        solve_care_distributed(huge, problem.A, problem.B, problem.Q, problem.R);
    const DistributedCareResult reference =
        solve_care_distributed(exact, problem.A, problem.B, problem.Q, problem.R);
    CHECK(clamped.relative_residual <= kResidualTarget);
    CHECK(clamped.iterations == reference.iterations);
    // P_distributed lives on the caller's grid, with the caller's block.
    REQUIRE(clamped.P_distributed);
    CHECK(&clamped.P_distributed->grid() == &huge);
    CHECK(clamped.P_distributed->descriptor()[4] == 1'000'000);
    const MatrixXd gathered = clamped.P_distributed->gather();
    if (world_rank() == 0) {
      CHECK(clamped.P == reference.P);
      CHECK(clamped.gain == reference.gain);
      CHECK(gathered == clamped.P);
    }

    // Distributed input on the huge block: copied onto the clamped grid and back.
    const DistributedMatrix A = DistributedMatrix::scatter(huge, problem.A);
    const DistributedMatrix G_huge = DistributedMatrix::scatter(huge, G);
    const DistributedMatrix Q = DistributedMatrix::scatter(huge, problem.Q);
    const DistributedCareResult from_distributed = solve_care_distributed(A, G_huge, Q);
    const DistributedCareResult from_exact = solve_care_distributed(
        DistributedMatrix::scatter(exact, problem.A), DistributedMatrix::scatter(exact, G),
        DistributedMatrix::scatter(exact, problem.Q));
    REQUIRE(from_distributed.P_distributed);
    CHECK(&from_distributed.P_distributed->grid() == &huge);
    const MatrixXd P_huge = from_distributed.P_distributed->gather();
    const MatrixXd P_exact = from_exact.P_distributed->gather();
    if (world_rank() == 0) CHECK(P_huge == P_exact);
  }
}

TEST_CASE("solve_care_distributed: a solve above the allocation limit is refused on every rank",
          "[distributed]") {
  // n = 36 on one process: 11 x 36^2 + 3 x 72^2 doubles = 0.24 MB of local parts, refused
  // against 64 KiB on every rank (the largest process's estimate decides), before any matrix.
  const beamlqr::studies::LqrProblem problem = beam_problem(10);
  const ProcessGrid grid = ProcessGrid::squarest(MPI_COMM_WORLD, 16);
  const beamlqr::ScopedAllocationLimit limit(std::uint64_t{1} << 16);
  std::string message;
  try {
    (void)solve_care_distributed(grid, problem.A, problem.B, problem.Q, problem.R);
  } catch (const beamlqr::AllocationError& error) {
    message = error.what();
  }
  CHECK_THAT(message, Catch::Contains("solve_care_distributed: n = 36") &&
                          Catch::Contains("GiB of memory") &&
                          Catch::Contains("limit of 6.1e-05 GiB"));
  CHECK(same_on_all_ranks(message));
  const DistributedMatrix A = DistributedMatrix::scatter(grid, problem.A);
  const DistributedMatrix G = DistributedMatrix::scatter(grid, MatrixXd::Identity(36, 36));
  const DistributedMatrix Q = DistributedMatrix::scatter(grid, problem.Q);
  std::string distributed_message;
  try {
    (void)solve_care_distributed(A, G, Q);
  } catch (const beamlqr::AllocationError& error) {
    distributed_message = error.what();
  }
  CHECK_THAT(distributed_message, Catch::Contains("solve_care_distributed: n = 36"));
  CHECK(same_on_all_ranks(distributed_message));
}

TEST_CASE("workspace_size: the largest request over the ranks, checked before it is allocated",
          "[distributed]") {
  using beamlqr::distributed::detail::workspace_size;
  // Twice the larger of the query and the minimum, plus 1024; rank r asks for 100 (r + 1).
  const double reported = 100.0 * (world_rank() + 1);
  const int expected = 2 * 100 * world_size() + 1024;
  CHECK(workspace_size(MPI_COMM_WORLD, "pdgetri", reported, 10, sizeof(double)) == expected);
  CHECK(workspace_size(MPI_COMM_WORLD, "pdgetri", 0.0, 500, sizeof(double)) == 2024);
  // A length beyond ScaLAPACK's int LWORK, on every rank (3e9 doubles: 2 x 3e9 + 1024).
  const std::string too_long = invalid_argument_of(
      [] { (void)workspace_size(MPI_COMM_WORLD, "pdgels", 3e9, 0, sizeof(double)); });
  CHECK_THAT(too_long, Catch::Contains("pdgels: a ScaLAPACK workspace of 6000001024 entries") &&
                           Catch::Contains("exceeds the int range"));
  CHECK(same_on_all_ranks(too_long));
  // Above the allocation limit: 2024 doubles against 1 KiB.
  const beamlqr::ScopedAllocationLimit limit(1024);
  std::string refused;
  try {
    (void)workspace_size(MPI_COMM_WORLD, "pdgetri", 0.0, 500, sizeof(double));
  } catch (const beamlqr::AllocationError& error) {
    refused = error.what();
  }
  CHECK_THAT(refused, Catch::Contains("pdgetri: a ScaLAPACK workspace of 2024 entries"));
  CHECK(same_on_all_ranks(refused));
}
