// The double integrator's CARE (A = [0 1; 0 0], B = [0; 1], Q = I, R = 1; P = [√3 1; 1 √3])
// on every process of MPI_COMM_WORLD, from research code linking the installed
// beamlqr::distributed.
#include <mpi.h>

#include <beamlqr/distributed/care_distributed.hpp>
#include <cmath>
#include <iostream>

int main(int argc, char* argv[]) {
  MPI_Init(&argc, &argv);
  int status = 1;
  {
    namespace bd = beamlqr::distributed;
    const bd::ProcessGrid grid = bd::ProcessGrid::squarest(MPI_COMM_WORLD, 64);
    Eigen::MatrixXd A(2, 2), B(2, 1), P_exact(2, 2);
    A << 0, 1, 0, 0;
    B << 0, 1;
    P_exact << std::sqrt(3.0), 1, 1, std::sqrt(3.0);
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2), R = Eigen::MatrixXd::Identity(1, 1);
    const bd::DistributedCareResult result = bd::solve_care_distributed(grid, A, B, Q, R);
    if (grid.is_root()) {  // result.P and result.gain live on rank 0
      const double error = (result.P - P_exact).norm() / P_exact.norm();
      std::cout << result.report() << "\n||P - P_exact||_F / ||P_exact||_F = " << error << "\n";
      // The solver's residual target; this CARE's condition is O(1), so P's error is as small.
      status = result.relative_residual < 1e-13 && error < 1e-13 ? 0 : 1;
    }
    MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  }
  MPI_Finalize();
  return status;
}
