# Google Benchmark binaries. Run them from the release preset (see README, "Benchmarks").
function(beamlqr_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${B_LIBS} beamlqr_warnings)
endfunction()

beamlqr_add_benchmark(bench_spectrum SOURCES spectrum_benchmark.cpp LIBS beamlqr::analytic)

# The quasi-triangular Lyapunov kernel: normal blocks in closed form vs the Kronecker path.
beamlqr_add_benchmark(bench_lyapunov SOURCES lyapunov_benchmark.cpp LIBS beamlqr::control)

# CARE solvers vs SLICOT (Debian libslicot-dev, optional: without it the SLICOT rows are
# left out) on the finite element beam.
beamlqr_add_benchmark(bench_care SOURCES care_benchmark.cpp
  LIBS beamlqr::control beamlqr::studies)
# The Hamiltonian Schur-form row times the library's private balancing and dgees wrapper.
target_include_directories(bench_care PRIVATE ${PROJECT_SOURCE_DIR}/lib/src/control)
find_library(BEAMLQR_SLICOT_LIBRARY NAMES slicot)
if(BEAMLQR_SLICOT_LIBRARY)
  target_link_libraries(bench_care PRIVATE ${BEAMLQR_SLICOT_LIBRARY} LAPACK::LAPACK)
  target_compile_definitions(bench_care PRIVATE BEAMLQR_HAVE_SLICOT)
endif()

# kalman_filter (three point sensors and force noise) beside the point-force regulator on the
# same beam, in one run.
beamlqr_add_benchmark(bench_kalman SOURCES kalman_benchmark.cpp
  LIBS beamlqr::control beamlqr::fem beamlqr::studies)

# solve_care's methods on one core and on every core (OpenBLAS threads) up to 1000 elements.
beamlqr_add_benchmark(bench_care_threads SOURCES care_threads_benchmark.cpp
  LIBS beamlqr::control beamlqr::studies ${CMAKE_DL_LIBS})

# Eigen's own dense kernels vs Eigen handing them to OpenBLAS/LAPACKE.
beamlqr_add_benchmark(bench_eigen_kernels SOURCES eigen_blas_benchmark.cpp)
beamlqr_add_benchmark(bench_eigen_kernels_blas SOURCES eigen_blas_benchmark.cpp)
target_compile_definitions(bench_eigen_kernels_blas PRIVATE EIGEN_USE_BLAS EIGEN_USE_LAPACKE)
target_link_libraries(bench_eigen_kernels_blas PRIVATE LAPACK::LAPACK lapacke Eigen3::Eigen)
target_link_libraries(bench_eigen_kernels PRIVATE Eigen3::Eigen)

# LU inverse vs symmetric indefinite inverses (why the sign iteration inverts by LU).
beamlqr_add_benchmark(bench_symmetric_inverse SOURCES symmetric_inverse_benchmark.cpp
  LIBS LAPACK::LAPACK Eigen3::Eigen)
target_compile_definitions(bench_symmetric_inverse PRIVATE EIGEN_USE_BLAS)

# structural_lqr (modal energy coordinates, closed form or coupled) against solve_care on the
# nodal form of the beam.
beamlqr_add_benchmark(bench_structural_lqr SOURCES structural_lqr_benchmark.cpp
  LIBS beamlqr::control beamlqr::fem)

# solve_care beside SLICOT SB02MD and SB02RD on every case of the CAREX v2.0 collection
# (needs the collection's generator, SLICOT BB01AD: libslicot-dev).
include(${PROJECT_SOURCE_DIR}/tests/control/carex.cmake)
if(TARGET beamlqr_carex)
  beamlqr_add_benchmark(bench_carex SOURCES carex_benchmark.cpp
    LIBS beamlqr::control beamlqr_carex beamlqr_quad_care_reference)
endif()

# solve_care_distributed beside solve_care on 1 and 2 processes (scripts/bench-distributed).
if(BEAMLQR_DISTRIBUTED_ENABLED)
  add_executable(bench_distributed_care distributed_care_benchmark.cpp)
  target_link_libraries(bench_distributed_care PRIVATE beamlqr::distributed beamlqr::studies
                        beamlqr_warnings)
endif()
