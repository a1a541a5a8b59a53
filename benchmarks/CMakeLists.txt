# Google Benchmark binaries. Run them from the release preset (see README, "Benchmarks").
function(beamlqr_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${B_LIBS} beamlqr_warnings)
endfunction()

beamlqr_add_benchmark(bench_spectrum SOURCES spectrum_benchmark.cpp LIBS beamlqr::analytic)
