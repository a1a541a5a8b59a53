// solve_care_distributed beside solve_care on the finite element beam's distributed-actuator
// CARE (Section 3.4.1), on the processes of the run's MPI_COMM_WORLD (scripts/bench-distributed
// runs it on 1 and 2): wall times, residuals, iteration counts, time per sign step and the
// peak resident memory of every rank, one JSON record per element count. A plain main rather
// than Google Benchmark: every solve is collective, and one solve of the large sizes takes
// seconds to minutes, so each is timed once (the solve_care rows on the root, the others
// waiting at a barrier).
//
//   mpirun -np N bench_distributed_care [--elements=50,100,200,400] [--block=64]
//                          [--process-rows=R] [--out=FILE.json] [--matrices=DIR]
//
// The grid is the squarest (1 x 2 on two processes) unless --process-rows gives R x N/R.
// --matrices writes the distributed P of each size to DIR/P_<elements>_np<N>.npy, which
// benchmarks/distributed_care_table.py compares across process counts. The root also times
// one 1000 x 1000 dgemm (the per-core rate of the report's model).
#include <mpi.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "beamlqr/control/care.hpp"
#include "beamlqr/distributed/care_distributed.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "npy_file.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The peak resident set of this process in MiB (VmHWM of /proc/self/status), 0 if unknown.
double peak_resident_mib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream fields(line.substr(6));
      double kib = 0.0;
      fields >> kib;
      return kib / 1024.0;
    }
  }
  return 0.0;
}

std::vector<int> parse_list(const std::string& text) {
  std::vector<int> values;
  std::istringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) values.push_back(std::stoi(item));
  return values;
}

// Seconds per flop of one n x n dgemm (Eigen hands it to OpenBLAS), best of three.
double gemm_gflops(int n) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n), B = Eigen::MatrixXd::Random(n, n);
  Eigen::MatrixXd C(n, n);
  double best = 1e300;
  for (int k = 0; k < 3; ++k) {
    const Clock::time_point start = Clock::now();
    C.noalias() = A * B;
    best = std::min(best, seconds_since(start));
  }
  return 2.0 * n * n * static_cast<double>(n) / best / 1e9;
}

}  // namespace

int main(int argc, char* argv[]) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::vector<int> element_counts = {50, 100, 200, 400};
  int block = 64;
  int process_rows = 0;  // 0: the squarest grid
  std::string out, matrices;
  for (int k = 1; k < argc; ++k) {
    const std::string argument = argv[k];
    const auto value = [&](const std::string& option) {
      return argument.substr(option.size() + 1);
    };
    if (argument.rfind("--elements=", 0) == 0) {
      element_counts = parse_list(value("--elements"));
    } else if (argument.rfind("--process-rows=", 0) == 0) {
      process_rows = std::stoi(value("--process-rows"));
    } else if (argument.rfind("--block=", 0) == 0) {
      block = std::stoi(value("--block"));
    } else if (argument.rfind("--out=", 0) == 0) {
      out = value("--out");
    } else if (argument.rfind("--matrices=", 0) == 0) {
      matrices = value("--matrices");
    } else {
      if (rank == 0) std::cerr << "bench_distributed_care: unknown argument " << argument << "\n";
      MPI_Finalize();
      return 2;
    }
  }
  std::ostringstream json;
  json.precision(6);
  json << "{\"processes\": " << size << ", \"block\": " << block;
  if (rank == 0) json << ", \"gemm_gflops_per_core\": " << gemm_gflops(1000);
  json << ", \"runs\": [";
  {  // the grid is released before MPI_Finalize
    const beamlqr::distributed::ProcessGrid grid =
        process_rows > 0 ? beamlqr::distributed::ProcessGrid(MPI_COMM_WORLD, process_rows,
                                                             size / process_rows, block)
                         : beamlqr::distributed::ProcessGrid::squarest(MPI_COMM_WORLD, block);
    for (std::size_t index = 0; index < element_counts.size(); ++index) {
      const int elements = element_counts[index];
      beamlqr::studies::LqrProblem problem;
      beamlqr::control::CareResult schur, sign;
      double schur_seconds = 0.0, sign_seconds = 0.0;
      if (rank == 0) {
        beamlqr::fem::BeamParameters parameters;
        parameters.elements = elements;
        problem = beamlqr::studies::make_lqr_problem(beamlqr::studies::NodalLoads{}, parameters);
        Clock::time_point start = Clock::now();
        schur = beamlqr::control::solve_care(problem.A, problem.B, problem.Q, problem.R);
        schur_seconds = seconds_since(start);
        beamlqr::control::CareOptions options;
        options.method = beamlqr::control::CareMethod::SignFunction;
        start = Clock::now();
        sign = beamlqr::control::solve_care(problem.A, problem.B, problem.Q, problem.R, options);
        sign_seconds = seconds_since(start);
      }
      MPI_Barrier(MPI_COMM_WORLD);
      const Clock::time_point start = Clock::now();
      const beamlqr::distributed::DistributedCareResult result =
          beamlqr::distributed::solve_care_distributed(grid, problem.A, problem.B, problem.Q,
                                                       problem.R);
      const double distributed_seconds = seconds_since(start);
      std::vector<double> resident(static_cast<std::size_t>(size));
      const double mine = peak_resident_mib();
      MPI_Gather(&mine, 1, MPI_DOUBLE, resident.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
      if (rank != 0) continue;
      const long states = problem.A.rows();
      if (!matrices.empty()) {
        beamlqr::benchmarks::write_npy(
            matrices + "/P_" + std::to_string(elements) + "_np" + std::to_string(size) + ".npy",
            result.P);
      }
      const double difference = (result.P - schur.P).norm() / schur.P.norm();
      json << (index == 0 ? "" : ",") << "\n  {\"elements\": " << elements
           << ", \"states\": " << states << ", \"grid\": \"" << grid.process_rows() << "x"
           << grid.process_cols() << "\", \"schur_seconds\": " << schur_seconds
           << ", \"schur_residual\": " << schur.relative_residual
           << ", \"schur_forward_error_estimate\": " << schur.forward_error_estimate
           << ", \"schur_condition_estimate\": " << schur.condition_estimate
           << ", \"sign_seconds\": " << sign_seconds
           << ", \"sign_residual\": " << sign.relative_residual
           << ", \"sign_iterations\": " << sign.iterations
           << ", \"distributed_seconds\": " << distributed_seconds
           << ", \"distributed_sign_seconds\": " << result.sign_seconds
           << ", \"distributed_refinement_seconds\": " << result.refinement_seconds
           << ", \"distributed_iterations\": " << result.iterations
           << ", \"seconds_per_sign_step\": " << result.sign_seconds / result.iterations
           << ", \"lyapunov_iterations\": " << result.lyapunov_iterations
           << ", \"refinement_steps\": " << result.refinement_steps
           << ", \"distributed_residual\": " << result.relative_residual
           << ", \"unrefined_residual\": " << result.unrefined_relative_residual
           << ", \"difference_to_schur\": " << difference << ", \"info\": \""
           << beamlqr::to_string(result.info) << "\", \"peak_resident_mib\": [";
      for (int r = 0; r < size; ++r) json << (r == 0 ? "" : ", ") << resident[r];
      json << "]}";
      std::cerr << "bench_distributed_care: " << elements << " elements on " << size
                << " processes: " << distributed_seconds << " s (solve_care " << schur_seconds
                << " s), " << result.report() << "\n";
    }
  }
  json << "\n]}\n";
  if (rank == 0) {
    if (out.empty()) {
      std::cout << json.str();
    } else {
      std::ofstream(out) << json.str();
    }
  }
  MPI_Finalize();
  return 0;
}
