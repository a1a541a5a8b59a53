// The symplectic balancing of distributed input against control::detail::balance_hamiltonian
// (the dense input's) on the beam's CAREs and CAREX cases, over every process grid the run's
// MPI_COMM_WORLD admits and several block sizes; then solve_care_distributed on distributed
// input against its dense-input path. Comparisons happen on the root after every collective.
#include "distributed_balancing.hpp"  // lib/src/distributed

#include <mpi.h>

#include <catch2/catch.hpp>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "beamlqr/control/detail/hamiltonian_balancing.hpp"
#include "beamlqr/distributed/care_distributed.hpp"
#include "beamlqr/distributed/distributed_matrix.hpp"
#include "beamlqr/distributed/process_grid.hpp"
#include "beamlqr/studies/beam_study.hpp"
#ifdef BEAMLQR_HAVE_CAREX
#include "carex.hpp"
#endif

namespace {

using beamlqr::ComputationInfo;
using beamlqr::distributed::DistributedCareResult;
using beamlqr::distributed::DistributedMatrix;
using beamlqr::distributed::ProcessGrid;
using beamlqr::distributed::solve_care_distributed;
using Eigen::MatrixXd;

// The distributed solver's target for the relative residual, that of the dense-input path.
constexpr double kResidualTarget = 1e-13;

int world_rank() {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

std::vector<std::pair<int, int>> grid_shapes() {
  int size = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::vector<std::pair<int, int>> shapes;
  for (int rows = 1; rows <= size; ++rows) {
    if (size % rows == 0) shapes.emplace_back(rows, size / rows);
  }
  return shapes;
}

// A CARE as both overloads of solve_care_distributed take it: A, B, Q, R for the dense one;
// Bt = L^-1 B^T (R = L L^T) and G = Bt^T Bt as the dense path forms them, and Q symmetric.
struct Equation {
  std::string name;
  MatrixXd A, B, Q, R, Bt, G;
};

Equation make_equation(std::string name, const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q,
                       const MatrixXd& R) {
  Equation eq{std::move(name), A, B, (Q + Q.transpose()) / 2.0, R, MatrixXd(), MatrixXd()};
  const Eigen::LLT<MatrixXd> cholesky((R + R.transpose()) / 2.0);
  eq.Bt = cholesky.matrixL().solve(B.transpose());
  eq.G = eq.Bt.transpose() * eq.Bt;
  return eq;
}

Equation beam_equation(const beamlqr::studies::ActuatorLayout& scenario, int elements) {
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = elements;
  const beamlqr::studies::LqrProblem p = beamlqr::studies::make_lqr_problem(scenario, parameters);
  return make_equation(
      std::string(std::holds_alternative<beamlqr::studies::PointForces>(scenario) ? "point"
                                                                                  : "distributed") +
          " beam, " + std::to_string(elements) + " elements",
      p.A, p.B, p.Q, p.R);
}

#ifdef BEAMLQR_HAVE_CAREX
Equation carex_equation(const beamlqr::carex::CarexCase& example) {
  const beamlqr::carex::CarexProblem p = beamlqr::carex::generate(example);
  return make_equation("CAREX " + beamlqr::carex::to_string(example), p.A, p.B, p.Q, p.R);
}
#endif

// max |x| / min |x| over the nonzero entries of A, G and Q.
double entry_span(const Equation& eq) {
  double largest = 0.0, smallest = std::numeric_limits<double>::infinity();
  for (const MatrixXd* M : {&eq.A, &eq.G, &eq.Q}) {
    for (Eigen::Index k = 0; k < M->size(); ++k) {
      const double x = std::abs(M->data()[k]);
      if (x == 0.0) continue;
      largest = std::max(largest, x);
      smallest = std::min(smallest, x);
    }
  }
  return largest / smallest;
}

std::vector<Equation> equations() {
  using beamlqr::studies::NodalLoads;
  using beamlqr::studies::PointForces;
  std::vector<Equation> result = {beam_equation(NodalLoads{}, 10), beam_equation(NodalLoads{}, 50),
                                  beam_equation(PointForces{}, 50)};
#ifdef BEAMLQR_HAVE_CAREX
  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  // 1.6, 2.6, 2.9, 4.2 and 4.4: entries of A and Q spanning 10^9 to 10^56.
  for (const beamlqr::carex::CarexCase example :
       {beamlqr::carex::CarexCase{1, 1, kNaN, 0}, beamlqr::carex::CarexCase{1, 6, kNaN, 0},
        beamlqr::carex::CarexCase{2, 2, 1e-4, 0}, beamlqr::carex::CarexCase{2, 3, 1.0, 0},
        beamlqr::carex::CarexCase{2, 6, 1e6, 0}, beamlqr::carex::CarexCase{2, 7, 1e-6, 0},
        beamlqr::carex::CarexCase{2, 9, kNaN, 1}, beamlqr::carex::CarexCase{3, 1, kNaN, 20},
        beamlqr::carex::CarexCase{4, 2, kNaN, 100}, beamlqr::carex::CarexCase{4, 4, kNaN, 10}}) {
    result.push_back(carex_equation(example));
  }
#endif
  return result;
}

}  // namespace

TEST_CASE("distributed balancing: the scaling of control::detail::balance_hamiltonian",
          "[distributed][balancing]") {
  for (const Equation& eq : equations()) {
    const Eigen::VectorXd reference =
        beamlqr::control::detail::balance_hamiltonian(eq.A, eq.Bt, eq.Q);
    // Many blocks per process, and one block (a process may hold nothing).
    for (const int block : {2, 64}) {
      for (const auto& [rows, cols] : grid_shapes()) {
        INFO(eq.name << ", block " << block << ", grid " << rows << " x " << cols);
        const ProcessGrid grid(MPI_COMM_WORLD, rows, cols, block);
        const DistributedMatrix A = DistributedMatrix::scatter(grid, eq.A);
        const DistributedMatrix G = DistributedMatrix::scatter(grid, eq.G);
        const DistributedMatrix Q = DistributedMatrix::scatter(grid, eq.Q);
        const Eigen::VectorXd d = beamlqr::distributed::detail::balance_hamiltonian(A, G, Q);
        // Exact: the same powers of two, since no sum added in another order crosses a
        // rounding or acceptance threshold on these problems (see the header).
        CHECK(d == reference);
      }
    }
  }
}

TEST_CASE("distributed balancing: solve_care_distributed on distributed input as dense input",
          "[distributed][balancing]") {
  std::vector<Equation> cases;
  cases.push_back(beam_equation(beamlqr::studies::NodalLoads{}, 50));
#ifdef BEAMLQR_HAVE_CAREX
  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  // 4.4: entries of A and Q spanning 10^32. 2.2 at eps = 1e-4 (spanning 10^5): the block
  // scaling alone, the former distributed-input path, left a residual of 4e-13 on a 1 x 2 grid.
  cases.push_back(carex_equation({4, 4, kNaN, 10}));
  cases.push_back(carex_equation({2, 2, 1e-4, 0}));
#endif
  for (const Equation& eq : cases) {
    const ProcessGrid grid = ProcessGrid::squarest(MPI_COMM_WORLD, 16);
    const DistributedCareResult dense = solve_care_distributed(grid, eq.A, eq.B, eq.Q, eq.R);
    const DistributedMatrix A = DistributedMatrix::scatter(grid, eq.A);
    const DistributedMatrix G = DistributedMatrix::scatter(grid, eq.G);
    const DistributedMatrix Q = DistributedMatrix::scatter(grid, eq.Q);
    const DistributedCareResult distributed = solve_care_distributed(A, G, Q);
    const MatrixXd P = distributed.P_distributed->gather();
    INFO(eq.name << " (entries spanning " << entry_span(eq) << "): " << distributed.report());
    CHECK(distributed.info == ComputationInfo::Success);
    CHECK(distributed.relative_residual <= kResidualTarget);
    if (world_rank() == 0) {
      const double difference = (P - dense.P).norm() / dense.P.norm();
      WARN(eq.name << " (entries spanning " << entry_span(eq) << "): relative residual "
                   << distributed.relative_residual << " (dense input " << dense.relative_residual
                   << "), ||P - P_dense||_F / ||P_dense||_F = " << difference);
      // The same D, the same scaled A, G, Q (G as the dense path forms it) and the same
      // collective operations on the same grid: the same P, bit for bit.
      CHECK(P == dense.P);
      CHECK(distributed.relative_residual == dense.relative_residual);
    }
  }
}
