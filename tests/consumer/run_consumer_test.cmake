# Installs the build tree into a temporary prefix, configures and builds the consumer
# project against it with find_package(beamlqr CONFIG REQUIRED), and runs the program.
file(REMOVE_RECURSE ${WORK_DIR})

include(${CMAKE_CURRENT_LIST_DIR}/../readme_example_steps.cmake)
require_in_readme(${CONSUMER_SOURCE_DIR}/main.cpp ${CONSUMER_SOURCE_DIR}/../../README.md)
set(prefix ${WORK_DIR}/prefix)

run_step(${CMAKE_COMMAND} --install ${BEAMLQR_BUILD_DIR} --prefix ${prefix})
run_step(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build -G ${CMAKE_GENERATOR}
         -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE})
run_step(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run_step(${WORK_DIR}/build/consumer)
message(STATUS "consumer output:\n${step_output}")
