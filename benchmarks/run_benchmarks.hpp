#pragma once
// The shared main of the benchmark binaries: Google Benchmark's own flags, but an
// unrecognized flag or a filter that matches nothing is one error line and exit status 2
// (BENCHMARK_MAIN returns 1 for the first and runs nothing, successfully, for the second).
#include <benchmark/benchmark.h>

#include <cstddef>
#include <iostream>

namespace beamlqr::benchmarks {

inline int run_benchmarks(const char* program, int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  const std::size_t ran = benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (ran == 0) {
    std::cerr << program
              << ": no benchmark ran (the filter matches none, or is not a valid "
                 "regular expression)\n";
    return 2;
  }
  return 0;
}

}  // namespace beamlqr::benchmarks
