include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# One static library per module, so that the dependency rule of the README is
# enforced by the linker: a module can only use what its DEPENDS list names.
set(BEAMLQR_MODULE_TARGETS "")
function(beamlqr_add_module name)
  cmake_parse_arguments(MOD "" "" "SOURCES;DEPENDS;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  set(target beamlqr_${name})
  add_library(${target} STATIC ${MOD_SOURCES})
  add_library(beamlqr::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  foreach(dep IN LISTS MOD_DEPENDS)
    target_link_libraries(${target} PUBLIC beamlqr_${dep})
  endforeach()
  target_link_libraries(${target} PUBLIC ${MOD_PUBLIC_LIBS}
                        PRIVATE ${MOD_PRIVATE_LIBS} $<BUILD_INTERFACE:beamlqr_warnings>)
  set(BEAMLQR_MODULE_TARGETS ${BEAMLQR_MODULE_TARGETS} ${target} PARENT_SCOPE)
endfunction()

beamlqr_add_module(core
  SOURCES src/core/error.cpp src/core/damping_model.cpp src/core/allocation_budget.cpp
          src/core/mode_normalization.cpp
  PUBLIC_LIBS Eigen3::Eigen LAPACK::LAPACK)
# Eigen's dense products, triangular solves and the blocked parts of its LU hand their work
# to BLAS (OpenBLAS on Debian), the machine's optimized kernels (bench_eigen_kernels against
# bench_eigen_kernels_blas measures the difference). PUBLIC, so that every
# translation unit - library, tests, apps, a consumer's - instantiates Eigen the same way.
target_compile_definitions(beamlqr_core PUBLIC EIGEN_USE_BLAS)

# io reads and writes summary.json with nlohmann-json (header-only). PRIVATE, but a static
# library's consumers see its PRIVATE targets too: the package config finds it.
beamlqr_require(nlohmann_json nlohmann-json3-dev 3.10 CONFIG)
beamlqr_add_module(io
  SOURCES src/io/number_format.cpp src/io/csv_table.cpp src/io/atomic_output_directory.cpp
  DEPENDS core
  PRIVATE_LIBS nlohmann_json::nlohmann_json)

beamlqr_add_module(analytic
  SOURCES src/analytic/asymptotic_offset_root.cpp src/analytic/spectrum.cpp src/analytic/modes.cpp
          src/analytic/beam_spectra.cpp
          src/analytic/modal_riccati_gains.cpp src/analytic/green_function.cpp
          src/analytic/feedback_kernel.cpp src/analytic/feedback_kernel_limit.cpp
          src/analytic/infinite_beam_kernel.cpp src/analytic/damped_mode_lqr.cpp
          src/analytic/decoupled_modes.cpp src/analytic/locality_law.cpp
          src/analytic/decoupled_response.cpp src/analytic/damped_feedback_kernel.cpp
  DEPENDS core
  PRIVATE_LIBS Boost::headers GSL::gsl)

beamlqr_add_module(analysis
  SOURCES src/analysis/kernel_profile_metrics.cpp src/analysis/gain_locality.cpp
          src/analysis/kernel_tail.cpp
  DEPENDS core)

beamlqr_add_module(fem
  SOURCES src/fem/beam_parameters.cpp src/fem/boundary_condition.cpp src/fem/hermite_element.cpp
          src/fem/assembly.cpp src/fem/beam_model.cpp src/fem/modal_model.cpp src/fem/loads.cpp
          src/fem/modal_state_space.cpp src/fem/convergence.cpp src/fem/consistent_cost.cpp
          src/fem/feedback_kernel.cpp src/fem/stiffness_factor.cpp
          src/fem/sensors.cpp
  DEPENDS core)

beamlqr_add_module(control
  SOURCES src/control/state_space.cpp src/control/real_schur.cpp src/control/lyapunov.cpp
          src/control/hamiltonian_balancing.cpp src/control/lapack_inverse.cpp
          src/control/care.cpp src/control/care_equation.cpp src/control/initial_solution.cpp
          src/control/schur_strategy.cpp src/control/sign_function_strategy.cpp
          src/control/doubling_strategy.cpp src/control/eigenvalue_condition.cpp
          src/control/closed_loop_lyapunov.cpp src/control/lqr.cpp
          src/control/riccati_scaling.cpp
          src/control/structural_lqr.cpp
          src/control/kalman_filter.cpp
          src/control/lqg.cpp
  DEPENDS core
  PRIVATE_LIBS LAPACK::LAPACK)

# The studies the subcommands report, as values for the apps, tests and benchmarks: the
# kernel and FEM validation studies and the Section 3.4 control studies (composes analytic,
# fem, control, sim and analysis).
beamlqr_add_module(studies
  SOURCES src/studies/actuator_layout.cpp src/studies/study_cost.cpp
          src/studies/beam_study.cpp src/studies/nodal_gains.cpp
          src/studies/collocated_controller.cpp src/studies/closed_loop_study.cpp
          src/studies/gain_maps.cpp src/studies/lqr_study.cpp src/studies/locality_study.cpp
          src/studies/kernel_study.cpp src/studies/fem_validation_study.cpp
          src/studies/gauss_legendre.cpp src/studies/kernel_study_support.cpp
          src/studies/kernel_convergence_study.cpp src/studies/kernel_width_study.cpp
          src/studies/locality_law_study.cpp src/studies/decay_rate_calibration.cpp
          src/studies/locality_law_coupled.cpp src/studies/study_estimate.cpp
  DEPENDS core analytic fem control sim analysis
  PRIVATE_LIBS Boost::headers)

beamlqr_add_module(sim
  SOURCES src/sim/linear_propagation.cpp src/sim/control_law.cpp src/sim/ode_integration.cpp
          src/sim/response_metrics.cpp
  DEPENDS core
  PRIVATE_LIBS GSL::gsl)

# The optional distributed Riccati solver (MPI + ScaLAPACK): beside the modules, outside the
# umbrella target, depending on control and never the reverse. It reuses control's Riccati
# driver, balancing and input checks through their detail headers (beamlqr/control/detail/).
if(BEAMLQR_DISTRIBUTED_ENABLED)
  add_library(beamlqr_distributed STATIC
    src/distributed/process_grid.cpp src/distributed/distributed_matrix.cpp
    src/distributed/dense_operations.cpp src/distributed/sign_function.cpp
    src/distributed/distributed_balancing.cpp
    src/distributed/care_distributed.cpp)
  add_library(beamlqr::distributed ALIAS beamlqr_distributed)
  target_compile_features(beamlqr_distributed PUBLIC cxx_std_17)
  set_target_properties(beamlqr_distributed PROPERTIES EXPORT_NAME distributed
                                                       POSITION_INDEPENDENT_CODE ON)
  target_include_directories(beamlqr_distributed
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # ScaLAPACK is PRIVATE, but a static library's consumers still link it: the installed
  # config recreates BeamlqrScaLAPACK::ScaLAPACK (cmake/BeamlqrScaLAPACK.cmake).
  target_link_libraries(beamlqr_distributed PUBLIC beamlqr_control MPI::MPI_CXX
                        PRIVATE BeamlqrScaLAPACK::ScaLAPACK $<BUILD_INTERFACE:beamlqr_warnings>)
endif()

# The umbrella target research code links: beamlqr::beamlqr.
add_library(beamlqr INTERFACE)
add_library(beamlqr::beamlqr ALIAS beamlqr)
target_link_libraries(beamlqr INTERFACE ${BEAMLQR_MODULE_TARGETS})

install(TARGETS ${BEAMLQR_MODULE_TARGETS} beamlqr EXPORT beamlqrTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(BEAMLQR_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/beamlqr)
install(EXPORT beamlqrTargets NAMESPACE beamlqr:: DESTINATION ${BEAMLQR_CMAKE_DIR})
# The distributed module, when built, as its own export set: the package config loads it
# (component `distributed`) only if the consumer finds MPI and ScaLAPACK too.
if(BEAMLQR_DISTRIBUTED_ENABLED)
  install(TARGETS beamlqr_distributed EXPORT beamlqrDistributedTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT beamlqrDistributedTargets NAMESPACE beamlqr:: DESTINATION ${BEAMLQR_CMAKE_DIR})
  install(FILES ${PROJECT_SOURCE_DIR}/cmake/BeamlqrScaLAPACK.cmake
          DESTINATION ${BEAMLQR_CMAKE_DIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
else()
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          PATTERN distributed EXCLUDE)
endif()
# Read by beamlqrConfig.cmake.in: whether the distributed component was installed.
set(BEAMLQR_INSTALLED_DISTRIBUTED ${BEAMLQR_DISTRIBUTED_ENABLED})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/beamlqrConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/beamlqrConfig.cmake INSTALL_DESTINATION ${BEAMLQR_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/beamlqrConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/beamlqrConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/beamlqrConfigVersion.cmake
        DESTINATION ${BEAMLQR_CMAKE_DIR})
# The license (GPL-3.0-or-later) with the package: share/doc/beamlqr/LICENSE.
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
