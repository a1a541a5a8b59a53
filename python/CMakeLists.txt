# The Python module `beamlqr` (pybind11): the library's solvers, models and studies with
# NumPy arrays in and out, for Debian's /usr/bin/python3 (README, "Using the library from
# Python"). Added by the top-level CMakeLists.txt once cmake/BeamlqrPython.cmake has found
# pybind11 and Python3 (Interpreter, Development, NumPy).

# NO_EXTRAS: no link-time optimisation of a module whose static libraries are built without
# it (it would only lengthen the link), no strip (the dev preset keeps debug info).
set(module_sources
  src/module.cpp src/array_arguments.cpp src/analytic_options.cpp src/care_bindings.cpp
  src/lyapunov_bindings.cpp src/analytic_bindings.cpp src/fem_bindings.cpp src/study_bindings.cpp
  src/damping_bindings.cpp src/locality_law_bindings.cpp src/study_options.cpp
  src/study_setup_bindings.cpp src/lqr_study_bindings.cpp src/locality_study_bindings.cpp
  src/convergence_bindings.cpp src/fem_validation_bindings.cpp src/name_table_bindings.cpp
  src/kalman_bindings.cpp)
pybind11_add_module(beamlqr_python NO_EXTRAS ${module_sources})
# The import name is `beamlqr`; the target is not, so that it cannot clash with the library's.
set_target_properties(beamlqr_python PROPERTIES OUTPUT_NAME beamlqr)
target_link_libraries(beamlqr_python PRIVATE beamlqr::beamlqr beamlqr_warnings)
target_compile_definitions(beamlqr_python PRIVATE BEAMLQR_VERSION="${PROJECT_VERSION}")
# GCC 12 at -O2 reports potential null dereferences inside pybind11's own keep-alive
# bookkeeping (detail::clear_patients, inlined std::unordered_map and std::vector code):
# false positives in a system header that our flags reach through inlining. Set on the
# sources, whose options follow beamlqr_warnings' on the command line.
set_source_files_properties(${module_sources} PROPERTIES
  COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-null-dereference>)
# The type stub sits beside the module in the build tree too, so that the tests see the
# layout of an installed copy.
add_custom_command(TARGET beamlqr_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/beamlqr.pyi
          $<TARGET_FILE_DIR:beamlqr_python>/beamlqr.pyi)

# Debian's layout: /usr/lib/python3/dist-packages is on /usr/bin/python3's path; any other
# prefix needs PYTHONPATH=<prefix>/${BEAMLQR_PYTHON_INSTALL_DIR}.
set(BEAMLQR_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Install folder of the Python module, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS beamlqr_python LIBRARY DESTINATION ${BEAMLQR_PYTHON_INSTALL_DIR})
install(FILES beamlqr.pyi DESTINATION ${BEAMLQR_PYTHON_INSTALL_DIR})

if(NOT BEAMLQR_BUILD_TESTS)
  return()
endif()

# The Python tests run under the module's interpreter (unittest, the standard library), one
# CTest test per file, against the module in the build tree.
set(module_path "PYTHONPATH=$<TARGET_FILE_DIR:beamlqr_python>")
set(test_environment "${module_path}" OPENBLAS_NUM_THREADS=1)
# test_lqr_study compares the study with the command line's summary.json when it is built.
if(TARGET beamlqr_cli)
  list(APPEND test_environment "BEAMLQR_CLI=$<TARGET_FILE:beamlqr_cli>")
endif()
foreach(test_module test_care test_errors test_scipy_agreement test_analytic test_fem
                    test_studies test_locality_law test_lqr_study test_locality_study
                    test_convergence_study test_fem_validation test_stub
                    test_kalman)
  add_test(NAME python:${test_module}
           COMMAND ${Python3_EXECUTABLE} -B -m unittest -v ${test_module}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python:${test_module} PROPERTIES
    ENVIRONMENT "${test_environment}")
endforeach()

# The README's examples, each run from an installed copy (tests/run_readme_example.cmake).
foreach(example readme_example readme_locality_example readme_study_example)
  string(REPLACE "_" "-" work_dir ${example})
  add_test(NAME python:${example}
    COMMAND ${CMAKE_COMMAND}
      -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPYTHON=${Python3_EXECUTABLE}
      -DINSTALL_DIR=${BEAMLQR_PYTHON_INSTALL_DIR}
      -DEXAMPLE=${CMAKE_CURRENT_SOURCE_DIR}/tests/${example}.py
      -DREADME=${PROJECT_SOURCE_DIR}/README.md
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${work_dir}-work
      -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/run_readme_example.cmake)
  set_tests_properties(python:${example} PROPERTIES RESOURCE_LOCK beamlqr_build_tree_install)
endforeach()

# The report's Figure 2 regenerated from Python alone (papers/lqr-decentralization/python/).
add_test(NAME python:kernel_figure2_example
  COMMAND ${Python3_EXECUTABLE} -B
          ${PROJECT_SOURCE_DIR}/papers/lqr-decentralization/python/kernel_figure2.py
          ${CMAKE_CURRENT_BINARY_DIR}/kernel-figure2-example)
set_tests_properties(python:kernel_figure2_example PROPERTIES
  ENVIRONMENT "${module_path};MPLBACKEND=Agg")
