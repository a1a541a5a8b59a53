// The steady-state Kalman filter beside the regulator on the same finite element beam, in one
// run: kalman_filter with a displacement and a velocity sensor at L/3, L/2 and 2L/3 and force
// noise at the same three points, and solve_care on the paper's point-force LQR (Section
// 3.4.2: forces at L/3, L/2, 2L/3, its modal weights). Both on the Table 1 beam with all modes
// kept, so the filter's dual regulator (A^T, C^T, G W G^T, V) has the regulator's order.
// Further rows split the filter's time: solve_care on the dual data formed beforehand (the
// filter less its checks and G W G^T), and forming G W G^T alone.
//
//   bench_kalman [--large] [--benchmark_out=kalman.json --benchmark_out_format=json]
//
// Element counts 50, 100, 200 (and 400 with --large). Counters: states, elements,
// relative_residual, forward_error_estimate, condition_estimate, info (0 success, 1 no
// convergence, 2 numerical issue: ComputationInfo), iterations (sign or doubling steps) and
// newton_steps (refinement steps) of the solve_care run.
#include <benchmark/benchmark.h>

#include <cstring>
#include <map>
#include <vector>

#include "beamlqr/control/care.hpp"
#include "beamlqr/control/kalman_filter.hpp"
#include "beamlqr/fem/sensors.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "run_benchmarks.hpp"

namespace {

namespace fem = beamlqr::fem;
namespace control = beamlqr::control;
namespace studies = beamlqr::studies;

bool g_large = false;

// The regulator's problem and the filter's data on one beam.
struct BeamProblems {
  studies::LqrProblem regulator;
  Eigen::MatrixXd A, G, C, W, V;
};

BeamProblems make_problems(int elements) {
  studies::BeamStudyOptions options = studies::paper_study_options(studies::PointForces{});
  options.parameters.elements = elements;
  const studies::BeamStudy study = studies::make_beam_study(options);
  BeamProblems problems;
  problems.regulator = study.problem;
  problems.A = study.problem.A;
  const std::vector<double>& positions = study.actuator_positions_m;
  // The filter tests' intensities: force noise 1e-6 N^2 s at each point, sensor noise
  // 1e-12 m^2 s (displacement) and 1e-8 (m/s)^2 s (velocity); only W / V shapes L.
  const fem::ProcessNoise noise = fem::point_disturbances(
      study.model, study.modal, positions, std::vector<double>(positions.size(), 1e-6));
  problems.G = noise.G;
  problems.W = noise.W;
  fem::SensorLayout layout;
  for (const double x : positions) {
    layout.points.push_back({fem::SensorQuantity::Displacement, x, 1e-12});
    layout.points.push_back({fem::SensorQuantity::Velocity, x, 1e-8});
  }
  const fem::SensorOutput output = fem::sensor_output(study.model, study.modal, layout);
  problems.C = output.C;
  problems.V = output.V;
  return problems;
}

const BeamProblems& problems_for(int elements) {
  static std::map<int, BeamProblems> cache;
  auto found = cache.find(elements);
  if (found == cache.end()) found = cache.emplace(elements, make_problems(elements)).first;
  return found->second;
}

void set_counters(benchmark::State& state, const control::CareResult& result) {
  const auto states = static_cast<double>(result.P.rows());
  state.counters["states"] = states;
  state.counters["elements"] = static_cast<double>(state.range(0));
  state.counters["relative_residual"] = result.relative_residual;
  state.counters["forward_error_estimate"] = result.forward_error_estimate;
  state.counters["condition_estimate"] = result.condition_estimate;
  state.counters["info"] = static_cast<double>(static_cast<int>(result.info));
  state.counters["iterations"] = result.iterations;
  state.counters["newton_steps"] = result.refinement_steps;
  state.SetComplexityN(static_cast<int64_t>(result.P.rows()));
}

void BM_KalmanFilter(benchmark::State& state) {
  const BeamProblems& problems = problems_for(static_cast<int>(state.range(0)));
  control::KalmanResult result;
  for (auto _ : state) {
    result = control::kalman_filter(problems.A, problems.G, problems.C, problems.W, problems.V);
    benchmark::DoNotOptimize(result.P.data());
  }
  set_counters(state, result.dual);
}

void BM_Regulator(benchmark::State& state) {
  const studies::LqrProblem& problem = problems_for(static_cast<int>(state.range(0))).regulator;
  control::CareResult result;
  for (auto _ : state) {
    result = control::solve_care(problem.A, problem.B, problem.Q, problem.R);
    benchmark::DoNotOptimize(result.P.data());
  }
  set_counters(state, result);
}

// The filter's dual regulator A_d = A^T, B_d = C^T, Q_d = G W G^T, R_d = V (kalman_filter.hpp),
// formed outside the loop.
void BM_DualCare(benchmark::State& state) {
  const BeamProblems& problems = problems_for(static_cast<int>(state.range(0)));
  const Eigen::MatrixXd A_dual = problems.A.transpose();
  const Eigen::MatrixXd B_dual = problems.C.transpose();
  const Eigen::MatrixXd GW = problems.G * problems.W;
  const Eigen::MatrixXd Q_dual = GW * problems.G.transpose();
  control::CareResult result;
  for (auto _ : state) {
    result = control::solve_care(A_dual, B_dual, Q_dual, problems.V);
    benchmark::DoNotOptimize(result.P.data());
  }
  set_counters(state, result);
}

// G W G^T alone: 2 n^2 q + 2 n q^2 flops (n states, q noise inputs).
void BM_ProcessNoiseIntensity(benchmark::State& state) {
  const BeamProblems& problems = problems_for(static_cast<int>(state.range(0)));
  Eigen::MatrixXd Q_dual;
  for (auto _ : state) {
    const Eigen::MatrixXd GW = problems.G * problems.W;
    Q_dual.noalias() = GW * problems.G.transpose();
    benchmark::DoNotOptimize(Q_dual.data());
  }
  state.counters["states"] = static_cast<double>(problems.A.rows());
  state.counters["elements"] = static_cast<double>(state.range(0));
}

void element_counts(benchmark::internal::Benchmark* benchmark) {
  for (const int elements : {50, 100, 200}) benchmark->Arg(elements);
  if (g_large) benchmark->Arg(400);
  benchmark->ArgName("elements");
  benchmark->Unit(benchmark::kMillisecond);
  benchmark->MeasureProcessCPUTime();
  benchmark->UseRealTime();
}

void register_benchmarks() {
  benchmark::RegisterBenchmark("KalmanFilter", BM_KalmanFilter)->Apply(element_counts);
  benchmark::RegisterBenchmark("Regulator", BM_Regulator)->Apply(element_counts);
  benchmark::RegisterBenchmark("DualCare", BM_DualCare)->Apply(element_counts);
  benchmark::RegisterBenchmark("ProcessNoiseIntensity", BM_ProcessNoiseIntensity)
      ->Apply(element_counts);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> arguments;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--large") == 0) {
      g_large = true;
    } else {
      arguments.push_back(argv[i]);
    }
  }
  register_benchmarks();
  return beamlqr::benchmarks::run_benchmarks("bench_kalman", static_cast<int>(arguments.size()),
                                             arguments.data());
}
