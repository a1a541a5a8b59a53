// solve_care's three methods on one core and on every core as the beam grows: which method to
// pick for a large model on one machine. The distributed-actuator CARE of Section 3.4.1 (the
// largest of the paper's problems), Table 1 beam; OpenBLAS's thread count is set per row.
//
//   bench_care_threads [--large] [--benchmark_out=threads.json --benchmark_out_format=json]
//
// Element counts 100, 200, 400 (and 700, 1000 with --large, all cores only: minutes each);
// threads 1 and the machine's core count. Counters: states, threads, relative_residual,
// iterations (sign or doubling steps), newton_steps, forward_error (the estimate), info (0 =
// success). One iteration per row: a 1000-element solve takes minutes.
#include <benchmark/benchmark.h>
#include <dlfcn.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "beamlqr/control/care.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "run_benchmarks.hpp"

namespace {

using beamlqr::control::CareMethod;
using beamlqr::studies::LqrProblem;

const LqrProblem& problem_for(int elements) {
  static std::map<int, LqrProblem> cache;
  auto found = cache.find(elements);
  if (found == cache.end()) {
    beamlqr::fem::BeamParameters parameters;
    parameters.elements = elements;
    found = cache
                .emplace(elements, beamlqr::studies::make_lqr_problem(
                                       beamlqr::studies::NodalLoads{}, parameters))
                .first;
  }
  return found->second;
}

// OpenBLAS's runtime thread control, looked up so that another BLAS leaves the rows skipped
// rather than the binary unlinkable.
using SetThreads = void (*)(int);
SetThreads openblas_set_threads() {
  return reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
}

void run_solve_care(benchmark::State& state, CareMethod method) {
  const int elements = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const SetThreads set_threads = openblas_set_threads();
  if (set_threads == nullptr) {
    state.SkipWithError("the BLAS is not OpenBLAS: its thread count cannot be set");
    for (auto _ : state) {
    }
    return;
  }
  const LqrProblem& problem = problem_for(elements);
  set_threads(threads);
  beamlqr::control::CareOptions options;
  options.method = method;
  beamlqr::control::CareResult result;
  for (auto _ : state) {
    result = beamlqr::control::solve_care(problem.A, problem.B, problem.Q, problem.R, options);
    benchmark::DoNotOptimize(result.P.data());
  }
  set_threads(1);
  state.counters["states"] = static_cast<double>(problem.A.rows());
  state.counters["elements"] = elements;
  state.counters["threads"] = threads;
  state.counters["relative_residual"] = result.relative_residual;
  state.counters["iterations"] = result.iterations;
  state.counters["newton_steps"] = result.refinement_steps;
  state.counters["forward_error"] = result.forward_error_estimate;
  state.counters["info"] = static_cast<double>(result.info);
}

bool g_large = false;

void register_rows() {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::vector<int64_t>> rows;
  for (const int elements : {100, 200, 400}) {
    rows.push_back({elements, 1});
    if (cores > 1) rows.push_back({elements, cores});
  }
  if (g_large)
    for (const int elements : {700, 1000}) rows.push_back({elements, cores});
  for (const auto& [name, method] :
       {std::pair{"Schur", CareMethod::Schur}, std::pair{"SignFunction", CareMethod::SignFunction},
        std::pair{"Doubling", CareMethod::Doubling}}) {
    benchmark::internal::Benchmark* benchmark =
        benchmark::RegisterBenchmark(name, run_solve_care, method);
    benchmark->ArgNames({"elements", "threads"})
        ->Iterations(1)
        ->UseRealTime()
        ->Unit(benchmark::kSecond);
    for (const auto& row : rows) benchmark->Args(row);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> arguments;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--large") == 0)
      g_large = true;
    else
      arguments.push_back(argv[i]);
  }
  int count = static_cast<int>(arguments.size());
  register_rows();
  return beamlqr::benchmarks::run_benchmarks("bench_care_threads", count, arguments.data());
}
