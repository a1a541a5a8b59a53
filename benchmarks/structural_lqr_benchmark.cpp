// structural_lqr on the finite element beam (Table 1 parameters) against solve_care on the
// nodal form x = (q, q'), A = [[0, I], [-M^-1 K, -M^-1 C]], at 40-320 elements, one core:
//   consistent cost, control field: L = M, Q_q = M, Q_v = 0.01 M, R = 0.01 M (the modes
//     decouple: closed form; "coupled" forces the modal CARE for comparison);
//   point forces at L/3, L/2, 2L/3: Q_q = M, Q_v = 0.1 M, R = 0.1 I (coupled modal CARE).
// Counters: states, relative_residual (of the nodal CARE), condition (structural_lqr: of the
// modal CARE it solves; nodal: of the nodal one), forward_error, and for the coupled rows
// gain_difference, ||F - F_closed|| / ||F_closed||. The nodal rows stop at 160 elements: at
// 320 solve_care on the nodal form runs for over a minute and fails; a row where
// it throws (the point forces from 80 elements) is reported as an error with its message.
// The "factored" rows pass K = B^T B (fem::stiffness_factor): an SVD of B L^-T instead of the
// symmetric eigensolver; counter omega_1_error against fem::compute_modal_model (which factors
// K, so its low frequencies are relatively accurate), for both paths.
//   OPENBLAS_NUM_THREADS=1 build/release/benchmarks/bench_structural_lqr
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "beamlqr/control/care.hpp"
#include "beamlqr/control/structural_lqr.hpp"
#include "beamlqr/fem/beam_model.hpp"
#include "beamlqr/fem/loads.hpp"
#include "beamlqr/fem/modal_model.hpp"
#include "beamlqr/fem/stiffness_factor.hpp"
#include "run_benchmarks.hpp"

namespace {

using beamlqr::control::StructuralCost;
using beamlqr::control::StructuralLqrOptions;
using beamlqr::control::StructuralLqrResult;
using beamlqr::control::StructuralSystem;
using Eigen::MatrixXd;

enum class Layout { ControlField, PointForces };

struct Problem {
  StructuralSystem system;
  StructuralCost cost;
};

Problem beam_problem(Layout layout, int elements) {
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = elements;
  const beamlqr::fem::BeamModel model(parameters);
  const MatrixXd M = MatrixXd(model.mass());
  const double length = parameters.length;
  Problem problem;
  problem.system.mass = M;
  problem.system.stiffness = MatrixXd(model.stiffness());
  problem.system.modal_damping_ratio = parameters.damping_ratio;
  problem.cost.displacement = M;
  if (layout == Layout::ControlField) {
    problem.system.input = M;
    problem.cost.velocity = 0.01 * M;
    problem.cost.control = 0.01 * M;
  } else {
    problem.system.input =
        beamlqr::fem::point_force_matrix(model, {length / 3.0, length / 2.0, 2.0 * length / 3.0});
    problem.cost.velocity = 0.1 * M;
    problem.cost.control = 0.1 * MatrixXd::Identity(3, 3);
  }
  return problem;
}

void set_counters(benchmark::State& state, const Problem& problem,
                  const beamlqr::control::CareResult& care) {
  state.counters["states"] = static_cast<double>(2 * problem.system.mass.rows());
  state.counters["relative_residual"] = care.relative_residual;
  state.counters["condition"] = care.condition_estimate;
  state.counters["forward_error"] = care.forward_error_estimate;
}

void time_structural_lqr(benchmark::State& state, Layout layout, bool closed_form,
                         bool factored = false) {
  const int elements = static_cast<int>(state.range(0));
  Problem problem = beam_problem(layout, elements);
  beamlqr::fem::BeamParameters parameters;
  parameters.elements = elements;
  const beamlqr::fem::BeamModel model(parameters);
  if (factored) problem.system.stiffness_factor = MatrixXd(beamlqr::fem::stiffness_factor(model));
  StructuralLqrOptions options;
  options.use_closed_form = closed_form;
  StructuralLqrResult result;
  for (auto _ : state) {
    result = beamlqr::control::structural_lqr(problem.system, problem.cost, options);
    benchmark::DoNotOptimize(result.care.gain.data());
  }
  set_counters(state, problem, result.care);
  state.counters["closed_form"] = result.closed_form ? 1.0 : 0.0;
  const double omega_1 = beamlqr::fem::compute_modal_model(model).frequencies(0);
  state.counters["omega_1_error"] = std::abs(result.frequencies(0) / omega_1 - 1.0);
  if (layout == Layout::ControlField && !closed_form) {
    const StructuralLqrResult reference =
        beamlqr::control::structural_lqr(problem.system, problem.cost);
    state.counters["gain_difference"] =
        (result.care.gain - reference.care.gain).norm() / reference.care.gain.norm();
  }
}

// The nodal form, with the modal damping C = M Phi diag(2 zeta omega) Phi^T M.
void time_nodal_solve_care(benchmark::State& state, Layout layout) {
  const Problem problem = beam_problem(layout, static_cast<int>(state.range(0)));
  const StructuralSystem& s = problem.system;
  const Eigen::Index n = s.mass.rows();
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> modes(s.stiffness, s.mass);
  const MatrixXd M_Phi = s.mass * modes.eigenvectors();
  const MatrixXd C = M_Phi *
                     (2.0 * s.modal_damping_ratio * modes.eigenvalues().cwiseSqrt()).asDiagonal() *
                     M_Phi.transpose();
  const Eigen::LLT<MatrixXd> mass(s.mass);
  MatrixXd A = MatrixXd::Zero(2 * n, 2 * n), B = MatrixXd::Zero(2 * n, s.input.cols());
  MatrixXd Q = MatrixXd::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = -mass.solve(s.stiffness);
  A.bottomRightCorner(n, n) = -mass.solve(C);
  B.bottomRows(n) = mass.solve(s.input);
  Q.topLeftCorner(n, n) = problem.cost.displacement;
  Q.bottomRightCorner(n, n) = problem.cost.velocity;
  beamlqr::control::CareResult result;
  for (auto _ : state) {
    try {
      result = beamlqr::control::solve_care(A, B, Q, problem.cost.control);
    } catch (const beamlqr::NumericalError& error) {
      state.SkipWithError(error.what());  // the nodal form's failure is a result here
      return;
    }
    benchmark::DoNotOptimize(result.gain.data());
  }
  set_counters(state, problem, result);
  if (layout == Layout::ControlField) {
    const StructuralLqrResult reference = beamlqr::control::structural_lqr(s, problem.cost);
    state.counters["gain_difference"] =
        (result.gain - reference.care.gain).norm() / reference.care.gain.norm();
  }
}

void BM_StructuralLqr_ControlField(benchmark::State& state) {
  time_structural_lqr(state, Layout::ControlField, true);
}
void BM_StructuralLqr_ControlFieldFactored(benchmark::State& state) {
  time_structural_lqr(state, Layout::ControlField, true, true);
}
void BM_StructuralLqr_ControlFieldCoupled(benchmark::State& state) {
  time_structural_lqr(state, Layout::ControlField, false);
}
// One solve with the modal basis of a StructuralLqrFactorization made beforehand: what a sweep
// over control weights pays per weight (beside BM_StructuralLqr_ControlField, which includes
// the eigenproblem).
void BM_StructuralLqr_ControlFieldReusedBasis(benchmark::State& state) {
  const int elements = static_cast<int>(state.range(0));
  const Problem problem = beam_problem(Layout::ControlField, elements);
  const beamlqr::control::StructuralLqrFactorization factorization(problem.system);
  StructuralLqrResult result;
  for (auto _ : state) {
    result = factorization.solve(problem.cost);
    benchmark::DoNotOptimize(result.care.gain.data());
  }
  set_counters(state, problem, result.care);
  state.counters["closed_form"] = result.closed_form ? 1.0 : 0.0;
}
void BM_StructuralLqr_PointForces(benchmark::State& state) {
  time_structural_lqr(state, Layout::PointForces, true);
}
void BM_NodalSolveCare_ControlField(benchmark::State& state) {
  time_nodal_solve_care(state, Layout::ControlField);
}
void BM_NodalSolveCare_PointForces(benchmark::State& state) {
  time_nodal_solve_care(state, Layout::PointForces);
}

void elements(benchmark::internal::Benchmark* benchmark, const std::vector<int>& counts) {
  for (const int count : counts) benchmark->Arg(count);
  benchmark->ArgName("elements");
  benchmark->Unit(benchmark::kMillisecond);
  benchmark->MeasureProcessCPUTime();
  benchmark->UseRealTime();
}
void all_sizes(benchmark::internal::Benchmark* benchmark) {
  elements(benchmark, {40, 80, 160, 320});
}
void nodal_sizes(benchmark::internal::Benchmark* benchmark) { elements(benchmark, {40, 80, 160}); }

BENCHMARK(BM_StructuralLqr_ControlField)->Apply(all_sizes);
BENCHMARK(BM_StructuralLqr_ControlFieldFactored)->Apply(all_sizes);
BENCHMARK(BM_StructuralLqr_ControlFieldReusedBasis)->Apply(all_sizes);
BENCHMARK(BM_StructuralLqr_ControlFieldCoupled)->Apply(all_sizes);
BENCHMARK(BM_StructuralLqr_PointForces)->Apply(all_sizes);
BENCHMARK(BM_NodalSolveCare_ControlField)->Apply(nodal_sizes);
BENCHMARK(BM_NodalSolveCare_PointForces)->Apply(nodal_sizes);

}  // namespace

int main(int argc, char** argv) {
  return beamlqr::benchmarks::run_benchmarks("bench_structural_lqr", argc, argv);
}
