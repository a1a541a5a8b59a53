// The Riccati driver's contract (tests/control/care_backend_contract.hpp) on both backends:
// the dense solve_care, and solve_care_distributed with dense input (every method: the sign
// function on the grid, Schur and doubling on the root) and with distributed input (the sign
// function), on every grid shape of the processes.

#ifdef BEAMLQR_HAVE_CAREX

#include <mpi.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "beamlqr/distributed/care_distributed.hpp"
#include "beamlqr/distributed/distributed_matrix.hpp"
#include "beamlqr/distributed/process_grid.hpp"
#include "care_backend_contract.hpp"

namespace {

using beamlqr::distributed::DistributedCareOptions;
using beamlqr::distributed::DistributedMatrix;
using beamlqr::distributed::ProcessGrid;
using beamlqr::test::ContractBackend;
using beamlqr::test::ContractProblem;

DistributedCareOptions distributed_options(const beamlqr::control::CareOptions& options) {
  DistributedCareOptions distributed;
  static_cast<beamlqr::control::CareOptions&>(distributed) = options;
  return distributed;
}

// The same P on every process: the root's, broadcast (the dense overload returns it there).
beamlqr::control::CareResult on_every_process(beamlqr::control::CareResult result, int n,
                                              const ProcessGrid& grid) {
  if (!grid.is_root()) result.P.resize(n, n);
  MPI_Bcast(result.P.data(), n * n, MPI_DOUBLE, 0, grid.communicator());
  return result;
}

std::vector<ContractBackend> backends(const ProcessGrid& grid) {
  const std::string shape =
      std::to_string(grid.process_rows()) + " x " + std::to_string(grid.process_cols());
  ContractBackend dense_input{
      "distributed, dense input, grid " + shape,
      [&grid](const ContractProblem& problem, const beamlqr::control::CareOptions& options) {
        beamlqr::control::CareResult result = beamlqr::distributed::solve_care_distributed(
            grid, problem.A, problem.B, problem.Q, problem.R, distributed_options(options));
        // The gain lives on the root; the contract reads its shape there.
        if (!grid.is_root()) result.gain.resize(problem.B.cols(), problem.A.rows());
        return on_every_process(std::move(result), static_cast<int>(problem.A.rows()), grid);
      }};
  ContractBackend distributed_input{
      "distributed, distributed input, grid " + shape,
      [&grid](const ContractProblem& problem, const beamlqr::control::CareOptions& options) {
        const Eigen::MatrixXd G = problem.B * problem.R.llt().solve(problem.B.transpose());
        const DistributedMatrix A = DistributedMatrix::scatter(grid, problem.A);
        const DistributedMatrix G_distributed =
            DistributedMatrix::scatter(grid, (G + G.transpose()) / 2.0);
        const DistributedMatrix Q = DistributedMatrix::scatter(grid, problem.Q);
        beamlqr::distributed::DistributedCareResult result =
            beamlqr::distributed::solve_care_distributed(A, G_distributed, Q,
                                                         distributed_options(options));
        beamlqr::control::CareResult contract = result;
        contract.P = result.P_distributed->gather();
        // No gain without B: the contract's shape check gets F = R^-1 B^T P.
        if (grid.is_root())
          contract.gain = problem.R.llt().solve(problem.B.transpose() * contract.P);
        else
          contract.gain.resize(problem.B.cols(), problem.A.rows());
        return on_every_process(std::move(contract), static_cast<int>(problem.A.rows()), grid);
      },
      [](beamlqr::control::CareMethod method) {
        return method == beamlqr::control::CareMethod::SignFunction;
      }};
  return {dense_input, distributed_input};
}

}  // namespace

TEST_CASE("every CareResult invariant holds on every backend, method and problem",
          "[distributed][contract]") {
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  for (int rows = 1; rows <= size; ++rows) {
    if (size % rows != 0) continue;
    const ProcessGrid grid(MPI_COMM_WORLD, rows, size / rows, 4);
    std::vector<ContractBackend> all = backends(grid);
    all.insert(all.begin(), beamlqr::test::dense_backend());
    beamlqr::test::run_care_contract(all);
  }
}

TEST_CASE("solve_care_distributed: the closed-loop poles from the grid are solve_care's",
          "[distributed]") {
  // The beam's closed loop has well separated eigenvalues, each computed by a backward-stable
  // QR iteration: the two sets agree to sqrt(eps) max |lambda| (the sensitivity of an
  // eigenvalue up to a double one), sorted the same way.
  const ContractProblem beam = beamlqr::test::contract_problems().back();
  const beamlqr::control::CareResult dense =
      beamlqr::control::solve_care(beam.A, beam.B, beam.Q, beam.R);
  const auto sorted = [](const Eigen::VectorXcd& values) {
    std::vector<std::complex<double>> list(values.data(), values.data() + values.size());
    std::sort(list.begin(), list.end(), [](std::complex<double> x, std::complex<double> y) {
      return x.imag() != y.imag() ? x.imag() < y.imag() : x.real() < y.real();
    });
    return list;
  };
  const std::vector<std::complex<double>> expected = sorted(dense.closed_loop_poles);
  const double tolerance = std::sqrt(std::numeric_limits<double>::epsilon()) *
                           dense.closed_loop_poles.cwiseAbs().maxCoeff();
  for (const int block : {2, 4, 16}) {
    const ProcessGrid grid = ProcessGrid::squarest(MPI_COMM_WORLD, block);
    const beamlqr::distributed::DistributedCareResult result =
        beamlqr::distributed::solve_care_distributed(grid, beam.A, beam.B, beam.Q, beam.R);
    INFO("block " << block << ": " << result.report());
    const std::vector<std::complex<double>> poles = sorted(result.closed_loop_poles);
    REQUIRE(poles.size() == expected.size());
    for (std::size_t i = 0; i < poles.size(); ++i)
      CHECK(std::abs(poles[i] - expected[i]) <= tolerance);
  }
}

TEST_CASE("solve_care_distributed: distributed input refuses a method that is not distributed",
          "[distributed][errors]") {
  const ProcessGrid grid = ProcessGrid::squarest(MPI_COMM_WORLD, 4);
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(3, 3);
  const DistributedMatrix A = DistributedMatrix::scatter(grid, -identity);
  const DistributedMatrix G = DistributedMatrix::scatter(grid, identity);
  const DistributedMatrix Q = DistributedMatrix::scatter(grid, identity);
  DistributedCareOptions options;
  options.method = beamlqr::control::CareMethod::Schur;
  CHECK_THROWS_WITH(beamlqr::distributed::solve_care_distributed(A, G, Q, options),
                    Catch::Matchers::Contains("sign-function only"));
}

#endif  // BEAMLQR_HAVE_CAREX
