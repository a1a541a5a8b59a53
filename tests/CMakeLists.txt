# Catch2 v2 (Debian's single header); one executable per module, tests found by
# catch_discover_tests. The main() is compiled once.
add_library(beamlqr_catch_main STATIC catch_main.cpp)
target_link_libraries(beamlqr_catch_main PUBLIC Catch2::Catch2)

# TIMEOUT (seconds, optional) bounds each test of the executable.
function(beamlqr_add_test_executable name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE beamlqr_catch_main ${T_LIBS} beamlqr_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(T_TIMEOUT)
    catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES TIMEOUT ${T_TIMEOUT})
  else()
    catch_discover_tests(${name} TEST_PREFIX "${name}:")
  endif()
endfunction()

beamlqr_add_test_executable(core_tests
  SOURCES core/allocation_budget_test.cpp
  LIBS beamlqr::core)

beamlqr_add_test_executable(analytic_tests
  SOURCES analytic/spectrum_test.cpp analytic/modes_test.cpp
          analytic/beam_spectra_test.cpp
          analytic/modal_riccati_gains_test.cpp analytic/green_function_test.cpp
          analytic/feedback_kernel_test.cpp analytic/feedback_kernel_limit_test.cpp
          analytic/infinite_beam_kernel_test.cpp analytic/damping_model_test.cpp
          analytic/damped_mode_lqr_test.cpp analytic/locality_law_test.cpp
          analytic/decoupled_response_test.cpp analytic/damped_feedback_kernel_test.cpp
  LIBS beamlqr::analytic beamlqr::analysis Boost::headers)

# The fem tests compose fem with analytic (the cross-validation) and control (the consistent
# cost's modal Riccati equations); fem itself never does.
beamlqr_add_test_executable(fem_tests
  SOURCES fem/beam_parameters_test.cpp fem/hermite_element_test.cpp fem/beam_model_test.cpp
          fem/modal_model_test.cpp fem/loads_test.cpp fem/modal_state_space_test.cpp
          fem/convergence_test.cpp fem/consistent_cost_test.cpp
          fem/feedback_kernel_test.cpp fem/stiffness_factor_test.cpp
          fem/damped_feedback_kernel_fem_test.cpp
          fem/sensors_test.cpp
  LIBS beamlqr::fem beamlqr::analytic beamlqr::control Boost::headers)

beamlqr_add_test_executable(io_tests
  SOURCES io/number_format_test.cpp io/csv_table_test.cpp io/atomic_output_directory_test.cpp
  LIBS beamlqr::io)

beamlqr_add_test_executable(analysis_tests
  SOURCES analysis/gain_locality_test.cpp analysis/kernel_profile_metrics_test.cpp
  LIBS beamlqr::analysis)

# Riccati references: binary128 solutions, and the CAREX v2.0 collection (SLICOT BB01AD).
include(control/carex.cmake)

# The control tests use the finite element beam (through studies) for realistic problems;
# control itself never depends on fem.
beamlqr_add_test_executable(control_tests
  SOURCES control/care_test.cpp control/care_reference_test.cpp control/lyapunov_test.cpp
          control/care_scaling_test.cpp
          control/lqr_test.cpp control/modal_kernel_gains_test.cpp
          control/structural_lqr_test.cpp
          control/kalman_filter_test.cpp
          control/lqg_test.cpp
  LIBS beamlqr::control beamlqr::studies beamlqr::analytic Boost::headers quadmath
       beamlqr_quad_care_reference)

# The CAREX v2.0 collection through solve_care; needs libslicot-dev.
if(TARGET beamlqr_carex)
  beamlqr_add_test_executable(carex_tests
    SOURCES control/care_carex_test.cpp control/care_backend_test.cpp
            control/kalman_filter_carex_test.cpp
    LIBS beamlqr::control beamlqr::studies beamlqr_carex beamlqr_quad_care_reference)
endif()

beamlqr_add_test_executable(studies_tests
  SOURCES studies/nodal_gains_test.cpp studies/collocated_controller_test.cpp
          studies/closed_loop_study_test.cpp studies/lqr_study_test.cpp
          studies/locality_study_test.cpp studies/locality_law_study_test.cpp
          studies/kernel_study_test.cpp
          studies/fem_validation_study_test.cpp studies/kernel_convergence_study_test.cpp
          studies/study_estimate_test.cpp
  LIBS beamlqr::studies beamlqr::analytic Boost::headers)

beamlqr_add_test_executable(sim_tests
  SOURCES sim/linear_propagation_test.cpp sim/ode_integration_test.cpp
          sim/response_metrics_test.cpp
  LIBS beamlqr::sim)

if(BEAMLQR_BUILD_APPS)
  beamlqr_add_test_executable(cli_tests
    SOURCES cli/roots_cli_test.cpp cli/kernel_cli_test.cpp cli/fem_cli_test.cpp
            cli/lqr_cli_test.cpp cli/convergence_cli_test.cpp cli/law_cli_test.cpp
            cli/progress_cli_test.cpp
    LIBS beamlqr::io nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_tests PRIVATE
    BEAMLQR_CLI_PATH="$<TARGET_FILE:beamlqr_cli>")
  add_dependencies(cli_tests beamlqr_cli)

  # The output contract: bad input, replaced and concurrent results, signals (which wait
  # for a staging folder to appear, hence the timeout).
  beamlqr_add_test_executable(cli_contract_tests
    SOURCES cli/contract_cli_test.cpp
    LIBS nlohmann_json::nlohmann_json
    TIMEOUT 120)
  target_compile_definitions(cli_contract_tests PRIVATE
    BEAMLQR_CLI_PATH="$<TARGET_FILE:beamlqr_cli>")
  add_dependencies(cli_contract_tests beamlqr_cli)
endif()

# Builds a small project against the *installed* package (find_package(beamlqr)) and runs
# it. Sanitized builds skip it: their static libraries need the sanitizer runtime at link.
if(NOT BEAMLQR_SANITIZE)
  add_test(NAME consumer_find_package
    COMMAND ${CMAKE_COMMAND}
      -DBEAMLQR_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work
      -DCMAKE_GENERATOR=${CMAKE_GENERATOR}
      -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
      -DCONSUMER_PROGRAM=consumer
      -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  # cmake --install writes the build tree's install_manifest.txt: one install at a time.
  set_tests_properties(consumer_find_package PROPERTIES RESOURCE_LOCK beamlqr_build_tree_install
                       TIMEOUT 600)
endif()

# <beamlqr/beamlqr.hpp> includes every public header but the distributed module's (the rule
# at its top); the consumer test above compiles it on its own.
add_test(NAME umbrella_header_includes_all
  COMMAND ${CMAKE_COMMAND} -DHEADER_ROOT=${PROJECT_SOURCE_DIR}/lib/include
          -DUMBRELLA=${PROJECT_SOURCE_DIR}/lib/include/beamlqr/beamlqr.hpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/umbrella_header_test.cmake)

# The report (papers/lqr-decentralization) and the README may only show figures that the
# reproduce pipeline still makes, and the report must build from the pipeline's data.
if(BEAMLQR_BUILD_APPS AND BEAMLQR_BUILD_BENCHMARKS AND NOT BEAMLQR_SANITIZE)
  add_test(NAME report_figures_made_by_pipeline
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/papers/pipeline_figures_test.sh
            ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pipeline)
  set_tests_properties(report_figures_made_by_pipeline PROPERTIES TIMEOUT 1200)
endif()

# The CAREX table's verdicts (benchmarks/carex_table.py) under Debian's interpreter.
if(EXISTS /usr/bin/python3)
  add_test(NAME carex_table_verdicts
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/carex_table_test.py)
endif()

# The distributed solver under mpirun on 1, 2 and 4 processes (4 oversubscribed on a small
# machine): one CTest test per process count, the Catch2 cases inside it, bounded by a timeout
# so that a hang cannot stall a run. The environment lets OpenMPI run as root (containers)
# and oversubscribe, and keeps OpenBLAS to one thread per process.
if(BEAMLQR_DISTRIBUTED_ENABLED)
  add_executable(distributed_tests distributed/mpi_catch_main.cpp
                                   distributed/care_distributed_test.cpp
                                   distributed/sign_function_test.cpp
                                   distributed/distributed_balancing_test.cpp
                                   distributed/care_backend_distributed_test.cpp)
  target_link_libraries(distributed_tests PRIVATE beamlqr::distributed beamlqr::studies
                        Catch2::Catch2 beamlqr_warnings)
  # The sign iteration's and the balancing's tests reach the module's private headers.
  target_include_directories(distributed_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/src/distributed)
  if(TARGET beamlqr_carex)
    target_link_libraries(distributed_tests PRIVATE beamlqr_carex)
    target_compile_definitions(distributed_tests PRIVATE BEAMLQR_HAVE_CAREX)
  endif()
  set(BEAMLQR_MPI_TEST_ENVIRONMENT
      OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
      OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_mpi_yield_when_idle=1
      OMPI_MCA_btl_vader_single_copy_mechanism=none OPENBLAS_NUM_THREADS=1)
  foreach(processes 1 2 4)
    add_test(NAME distributed_tests_np${processes}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${processes}
                     ${MPIEXEC_PREFLAGS} $<TARGET_FILE:distributed_tests> ${MPIEXEC_POSTFLAGS})
    set_tests_properties(distributed_tests_np${processes} PROPERTIES TIMEOUT 300
                         ENVIRONMENT "${BEAMLQR_MPI_TEST_ENVIRONMENT}")
  endforeach()
  # The installed beamlqr::distributed from a consumer project (find_package(beamlqr
  # COMPONENTS distributed)), its program run under mpirun -np 1 (tests/consumer/distributed).
  if(NOT BEAMLQR_SANITIZE)
    string(REPLACE ";" " " launcher
                   "${MPIEXEC_EXECUTABLE};${MPIEXEC_NUMPROC_FLAG};1;${MPIEXEC_PREFLAGS}")
    add_test(NAME consumer_find_package_distributed
      COMMAND ${CMAKE_COMMAND}
        -DBEAMLQR_BUILD_DIR=${PROJECT_BINARY_DIR}
        -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer/distributed
        -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-distributed-work
        -DCMAKE_GENERATOR=${CMAKE_GENERATOR}
        -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
        -DCONSUMER_PROGRAM=distributed_consumer
        "-DMPI_LAUNCHER=${launcher}"
        -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
    set_tests_properties(consumer_find_package_distributed PROPERTIES
                         RESOURCE_LOCK beamlqr_build_tree_install TIMEOUT 600
                         ENVIRONMENT "${BEAMLQR_MPI_TEST_ENVIRONMENT}")
  endif()
  # Without MPI_Init (Catch's own main): the grid refuses to start.
  add_executable(distributed_uninitialised_tests distributed/uninitialised_mpi_test.cpp)
  target_link_libraries(distributed_uninitialised_tests PRIVATE beamlqr_catch_main
                        beamlqr::distributed beamlqr_warnings)
  add_test(NAME distributed_uninitialised_tests COMMAND distributed_uninitialised_tests)
  set_tests_properties(distributed_uninitialised_tests PROPERTIES TIMEOUT 60
                       ENVIRONMENT "${BEAMLQR_MPI_TEST_ENVIRONMENT}")
endif()
