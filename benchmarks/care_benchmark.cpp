// Cost and accuracy of the CARE solvers on the finite element beam as the element count
// grows: solve_care with each method (and the Schur method's unrefined P0 without the
// condition estimate), SLICOT's SB02OD (generalized Schur on the extended pencil) and SB02MD
// (Schur on the Hamiltonian, SCAL = 'G') on the same matrices in the same run, one dense
// (2n) x (2n) product as the floor of a dense O(n^3) method, the real Schur form of the
// balanced Hamiltonian alone (LAPACK dgees), the Schur method's own floor, and SLICOT's
// structure-preserving MB03XD + MB03ZD on the same balanced Hamiltonian (white-box rows: they
// use the library's private balancing and dgees wrapper).
//
//   bench_care [--large] [--benchmark_out=care.json --benchmark_out_format=json]
//   bench_care [--large] --export-problems=DIR
//
// Element counts 5, 10, 20, 50, 100, 200 (and 400 with --large), scenarios distributed
// (Section 3.4.1) and point (Section 3.4.2). Counters: states, relative_residual (the
// definition of CareResult), iterations, elements; the complexity fit is over states.
// --export-problems writes the same A, B, Q, R as NumPy .npy files,
// DIR/<scenario>_<elements>_<name>.npy (scenario 0 or 1), for benchmarks/scipy_care.py, and
// exits: scripts/bench-care runs both on the same matrices in one run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "beamlqr/control/care.hpp"
#include "beamlqr/control/detail/hamiltonian_balancing.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "dense_kernels.hpp"
#include "npy_file.hpp"
#include "real_schur.hpp"
#include "run_benchmarks.hpp"
#include "slicot.hpp"

namespace {

using beamlqr::studies::LqrProblem;
// The benchmarks' scenario argument: 0 the paper's nodal loads, 1 its point forces.
beamlqr::studies::ActuatorLayout layout_of(int scenario) {
  if (scenario == 0) return beamlqr::studies::NodalLoads{};
  return beamlqr::studies::PointForces{};
}

const LqrProblem& problem_for(int scenario, int elements) {
  static std::map<std::pair<int, int>, LqrProblem> cache;
  const std::pair<int, int> key{scenario, elements};
  auto found = cache.find(key);
  if (found == cache.end()) {
    beamlqr::fem::BeamParameters parameters;
    parameters.elements = elements;
    found = cache.emplace(key, beamlqr::studies::make_lqr_problem(layout_of(scenario), parameters))
                .first;
  }
  return found->second;
}

void set_counters(benchmark::State& state, const LqrProblem& problem, double residual,
                  double iterations) {
  const auto states = static_cast<double>(problem.A.rows());
  state.counters["states"] = states;
  state.counters["elements"] = static_cast<double>(state.range(0));
  state.counters["relative_residual"] = residual;
  state.counters["iterations"] = iterations;
  state.SetComplexityN(static_cast<int64_t>(problem.A.rows()));
}

int scenario_of(const benchmark::State& state) { return static_cast<int>(state.range(1)); }

// solve_care with `method`; with `refine` false, no Newton-Kleinman step: with
// estimate_condition also false, the least a complete solve of that method does.
void run_solve_care(benchmark::State& state, beamlqr::control::CareMethod method,
                    bool estimate_condition, bool refine) {
  const LqrProblem& problem = problem_for(scenario_of(state), static_cast<int>(state.range(0)));
  beamlqr::control::CareOptions options;
  options.method = method;
  options.estimate_condition = estimate_condition;
  if (!refine) options.max_refinement_steps = 0;
  beamlqr::control::CareResult result;
  for (auto _ : state) {
    result = beamlqr::control::solve_care(problem.A, problem.B, problem.Q, problem.R, options);
    benchmark::DoNotOptimize(result.P.data());
  }
  set_counters(state, problem, result.relative_residual,
               result.iterations + result.refinement_steps);
  state.counters["newton_steps"] = result.refinement_steps;
  state.counters["condition"] = result.condition_estimate;
  state.counters["forward_error"] = result.forward_error_estimate;
}

// The Hamiltonian blocks H = [A, -G; -Q, -A^T] solve_care factors, balanced as it balances
// them: x = D x~, so that P = D^-1 P~ D^-1 (d holds the diagonal of D).
struct BalancedHamiltonian {
  Eigen::MatrixXd A, G, Q;
  Eigen::VectorXd d;
};

BalancedHamiltonian balanced_hamiltonian(const LqrProblem& problem) {
  const Eigen::MatrixXd Bt = problem.R.llt().matrixL().solve(problem.B.transpose());
  BalancedHamiltonian blocks;
  blocks.d = beamlqr::control::detail::balance_hamiltonian(problem.A, Bt, problem.Q);
  blocks.A = blocks.d.cwiseInverse().asDiagonal() * problem.A * blocks.d.asDiagonal();
  const Eigen::MatrixXd Bt_balanced = Bt * blocks.d.cwiseInverse().asDiagonal();
  blocks.G = Bt_balanced.transpose() * Bt_balanced;
  blocks.Q = blocks.d.asDiagonal() * problem.Q * blocks.d.asDiagonal();
  return blocks;
}

// The Schur method's floor: the unordered real Schur form, with vectors, of the balanced
// Hamiltonian.
void BM_HamiltonianSchurForm(benchmark::State& state) {
  const LqrProblem& problem = problem_for(scenario_of(state), static_cast<int>(state.range(0)));
  const BalancedHamiltonian blocks = balanced_hamiltonian(problem);
  const Eigen::Index n = blocks.A.rows();
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << blocks.A, -blocks.G, -blocks.Q, -blocks.A.transpose();
  for (auto _ : state) {
    const beamlqr::control::detail::RealSchurForm form = beamlqr::control::detail::real_schur(H);
    benchmark::DoNotOptimize(form.schur_form.data());
  }
  set_counters(state, problem, 0.0, 0.0);
}

// The floor: one (2n) x (2n) product, n states.
void BM_DenseProduct(benchmark::State& state) {
  const LqrProblem& problem = problem_for(scenario_of(state), static_cast<int>(state.range(0)));
  const Eigen::Index order = 2 * problem.A.rows();
  beamlqr::benchmarks::time_dense_product(state, Eigen::MatrixXd::Random(order, order),
                                          Eigen::MatrixXd::Random(order, order));
  set_counters(state, problem, 0.0, 0.0);
}

#ifdef BEAMLQR_HAVE_SLICOT
// Counters of a reference solver's run: its INFO, and the relative residual of its P (as
// CareResult defines it) or -1 when it failed.
void set_reference_counters(benchmark::State& state, const LqrProblem& problem,
                            const Eigen::MatrixXd& P, int info) {
  set_counters(state, problem,
               info == 0 ? beamlqr::control::care_relative_residual(problem.A, problem.B, problem.Q,
                                                                    problem.R, P)
                         : -1.0,
               0.0);
  state.counters["info"] = info;
}

void BM_SlicotSB02OD(benchmark::State& state) {
  const LqrProblem& problem = problem_for(scenario_of(state), static_cast<int>(state.range(0)));
  const int n = static_cast<int>(problem.A.rows()), m = static_cast<int>(problem.B.cols());
  const int p = 1, ls = 2 * n + m, l2n = 2 * n;
  const Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, m);
  Eigen::MatrixXd X(n, n), S(ls, ls), T(ls, ls), U(l2n, l2n);
  std::vector<double> alfar(l2n), alfai(l2n), beta(l2n);
  std::vector<int> iwork(std::max({1, m, l2n})), bwork(l2n);
  const int ldwork = std::max({7 * (2 * n + 1) + 16, 16 * n, 2 * n + m, 3 * m}) * 4;
  std::vector<double> dwork(ldwork);
  const double tol = 0.0;
  double rcond = 0.0;
  int info = 0;
  for (auto _ : state) {
    sb02od_("C", "B", "N", "U", "Z", "S", &n, &m, &p, problem.A.data(), &n, problem.B.data(), &n,
            problem.Q.data(), &n, problem.R.data(), &m, L.data(), &n, &rcond, X.data(), &n,
            alfar.data(), alfai.data(), beta.data(), S.data(), &ls, T.data(), &ls, U.data(), &l2n,
            &tol, iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1, 1);
    benchmark::DoNotOptimize(X.data());
  }
  const Eigen::MatrixXd P = (X + X.transpose()) / 2.0;
  set_reference_counters(state, problem, P, info);
}

void BM_SlicotSB02MD(benchmark::State& state) {
  const LqrProblem& problem = problem_for(scenario_of(state), static_cast<int>(state.range(0)));
  const int n = static_cast<int>(problem.A.rows()), l2n = 2 * n;
  const Eigen::MatrixXd G = problem.B * problem.R.llt().solve(problem.B.transpose());
  Eigen::MatrixXd A(n, n), Gw(n, n), X(n, n), S(l2n, l2n), U(l2n, l2n);
  std::vector<double> wr(l2n), wi(l2n);
  std::vector<int> iwork(l2n), bwork(l2n);
  const int ldwork = std::max(2, 6 * n) * 8;
  std::vector<double> dwork(ldwork);
  double rcond = 0.0;
  int info = 0;
  for (auto _ : state) {
    state.PauseTiming();  // SB02MD overwrites A, G and Q
    A = problem.A;
    Gw = G;
    X = problem.Q;
    state.ResumeTiming();
    sb02md_("C", "D", "U", "G", "S", &n, A.data(), &n, Gw.data(), &n, X.data(), &n, &rcond,
            wr.data(), wi.data(), S.data(), &l2n, U.data(), &l2n, iwork.data(), dwork.data(),
            &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1);
    benchmark::DoNotOptimize(X.data());
  }
  // SB02MD returns the upper triangle (UPLO = 'U') symmetrized in X.
  const Eigen::MatrixXd P = X.selfadjointView<Eigen::Upper>();
  set_reference_counters(state, problem, P, info);
}

// The structure-preserving alternative to the Hamiltonian's Schur form: MB03XD (symplectic
// URV and periodic Schur decompositions) and MB03ZD (the stable invariant subspace [X1; X2]
// from them) on the balanced Hamiltonian, then P = X2 X1^-1, unrefined.
void BM_SlicotMB03XD(benchmark::State& state) {
  const LqrProblem& problem = problem_for(scenario_of(state), static_cast<int>(state.range(0)));
  const BalancedHamiltonian blocks = balanced_hamiltonian(problem);
  const int n = static_cast<int>(blocks.A.rows()), l2n = 2 * n, one = 1;
  // MB03XD's H = [A, G; Q, -A^T]: columns 1..n of QG hold the lower triangle of Q, columns
  // 2..n+1 the upper triangle of G, here -Q and -G.
  Eigen::MatrixXd QG_input = Eigen::MatrixXd::Zero(n, n + 1);
  QG_input.leftCols(n).triangularView<Eigen::Lower>() = -blocks.Q;
  QG_input.rightCols(n).triangularView<Eigen::Upper>() = -blocks.G;
  Eigen::MatrixXd A(n, n), QG(n, n + 1), T(n, n), U1(n, n), U2(n, n), V1(n, n), V2(n, n);
  Eigen::MatrixXd US(l2n, n), unused(1, 1);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(n, n);
  std::vector<double> wr(n), wi(n), scale(n);
  std::vector<int> select(n, 1), iwork(l2n), lwork(l2n);
  const int ldwork = 8 * n * n + 64 * n;
  std::vector<double> dwork(ldwork);
  int ilo = 1, m = 0, info = 0;
  for (auto _ : state) {
    A = blocks.A;
    QG = QG_input;
    mb03xd_("N", "G", "U", "V", &n, A.data(), &n, QG.data(), &n, T.data(), &n, U1.data(), &n,
            U2.data(), &n, V1.data(), &n, V2.data(), &n, wr.data(), wi.data(), &ilo, scale.data(),
            dwork.data(), &ldwork, &info, 1, 1, 1, 1);
    // A failure is recorded in the counters, as SB02OD's is (the loop must run to its end).
    if (info != 0) continue;
    mb03zd_("A", "S", "S", "N", "B", select.data(), &n, &n, &ilo, scale.data(), A.data(), &n,
            T.data(), &n, unused.data(), &one, U1.data(), &n, U2.data(), &n, V1.data(), &n,
            V2.data(), &n, &m, wr.data(), wi.data(), US.data(), &l2n, unused.data(), &one,
            lwork.data(), iwork.data(), dwork.data(), &ldwork, &info, 1, 1, 1, 1, 1);
    if (info != 0) continue;
    // P~ = X2 X1^-1: X1^T P~ = X2^T (P~ symmetric).
    X = US.topRows(n).transpose().partialPivLu().solve(US.bottomRows(n).transpose());
    benchmark::DoNotOptimize(X.data());
  }
  const Eigen::MatrixXd P_balanced = (X + X.transpose()) / 2.0;
  const Eigen::MatrixXd P =
      blocks.d.cwiseInverse().asDiagonal() * P_balanced * blocks.d.cwiseInverse().asDiagonal();
  set_reference_counters(state, problem, P, info);
}
#endif

bool g_large = false;

std::vector<int> element_count_list() {
  std::vector<int> counts{5, 10, 20, 50, 100, 200};
  if (g_large) counts.push_back(400);
  return counts;
}

int export_problems(const std::filesystem::path& directory) {
  std::filesystem::create_directories(directory);
  for (const int scenario : {0, 1}) {
    for (const int elements : element_count_list()) {
      const LqrProblem& problem = problem_for(scenario, elements);
      const std::string stem = std::to_string(scenario) + "_" + std::to_string(elements) + "_";
      beamlqr::benchmarks::write_npy(directory / (stem + "A.npy"), problem.A);
      beamlqr::benchmarks::write_npy(directory / (stem + "B.npy"), problem.B);
      beamlqr::benchmarks::write_npy(directory / (stem + "Q.npy"), problem.Q);
      beamlqr::benchmarks::write_npy(directory / (stem + "R.npy"), problem.R);
    }
  }
  return 0;
}

void element_counts(benchmark::internal::Benchmark* benchmark) {
  const std::vector<int> counts = element_count_list();
  for (const int scenario : {0, 1})
    for (const int elements : counts) benchmark->Args({elements, scenario});
  benchmark->ArgNames({"elements", "scenario"});
  benchmark->Unit(benchmark::kMillisecond);
  benchmark->Complexity(benchmark::oNCubed);
  benchmark->MeasureProcessCPUTime();
  benchmark->UseRealTime();
}

void register_benchmarks() {
  using beamlqr::control::CareMethod;
  const std::pair<const char*, CareMethod> methods[] = {
      {"CareSignFunction", CareMethod::SignFunction},
      {"CareDoubling", CareMethod::Doubling},
      {"CareSchur", CareMethod::Schur}};
  for (const auto& [name, method] : methods) {
    benchmark::RegisterBenchmark(name, run_solve_care, method, true, true)->Apply(element_counts);
    benchmark::RegisterBenchmark((std::string(name) + "NoCondition").c_str(), run_solve_care,
                                 method, false, true)
        ->Apply(element_counts);
  }
  // The Schur method's P0 alone: how much of the solve the refinement and the condition
  // estimate take, and what the refinement step buys in residual.
  benchmark::RegisterBenchmark("CareSchurUnrefinedNoCondition", run_solve_care, CareMethod::Schur,
                               false, false)
      ->Apply(element_counts);
#ifdef BEAMLQR_HAVE_SLICOT
  benchmark::RegisterBenchmark("SlicotSB02OD", BM_SlicotSB02OD)->Apply(element_counts);
  benchmark::RegisterBenchmark("SlicotSB02MD", BM_SlicotSB02MD)->Apply(element_counts);
  benchmark::RegisterBenchmark("SlicotMB03XD", BM_SlicotMB03XD)->Apply(element_counts);
#endif
  benchmark::RegisterBenchmark("HamiltonianSchurForm", BM_HamiltonianSchurForm)
      ->Apply(element_counts);
  benchmark::RegisterBenchmark("DenseProduct", BM_DenseProduct)->Apply(element_counts);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> arguments;
  std::string export_directory;
  const std::string export_flag = "--export-problems=";
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--large") == 0) {
      g_large = true;
    } else if (std::strncmp(argv[i], export_flag.c_str(), export_flag.size()) == 0) {
      export_directory = argv[i] + export_flag.size();
    } else {
      arguments.push_back(argv[i]);
    }
  }
  if (!export_directory.empty()) {
    try {
      return export_problems(export_directory);
    } catch (const std::exception& error) {
      std::cerr << "bench_care: " << error.what() << "\n";
      return 2;
    }
  }
  register_benchmarks();
  return beamlqr::benchmarks::run_benchmarks("bench_care", static_cast<int>(arguments.size()),
                                             arguments.data());
}
