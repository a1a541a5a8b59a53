# Installs the build tree into a temporary prefix, configures and builds the consumer
# project CONSUMER_SOURCE_DIR against it with find_package(beamlqr CONFIG REQUIRED), and runs
# its program CONSUMER_PROGRAM; under MPI_LAUNCHER (a command line: mpiexec -n 1) if given.
file(REMOVE_RECURSE ${WORK_DIR})

include(${CMAKE_CURRENT_LIST_DIR}/../readme_example_steps.cmake)
require_in_readme(${CONSUMER_SOURCE_DIR}/main.cpp ${CMAKE_CURRENT_LIST_DIR}/../../README.md)
set(prefix ${WORK_DIR}/prefix)

run_step(${CMAKE_COMMAND} --install ${BEAMLQR_BUILD_DIR} --prefix ${prefix})
run_step(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build -G ${CMAKE_GENERATOR}
         -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE})
run_step(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
separate_arguments(launcher UNIX_COMMAND "${MPI_LAUNCHER}")
run_step(${launcher} ${WORK_DIR}/build/${CONSUMER_PROGRAM})
message(STATUS "consumer output:\n${step_output}")
