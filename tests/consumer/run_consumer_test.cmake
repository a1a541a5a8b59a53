# Installs the build tree into a temporary prefix, configures and builds the consumer
# project against it with find_package(beamlqr CONFIG REQUIRED), and runs the program.
file(REMOVE_RECURSE ${WORK_DIR})

# The README's example is this program, verbatim: it cannot rot.
file(READ ${CONSUMER_SOURCE_DIR}/main.cpp example)
file(READ ${CONSUMER_SOURCE_DIR}/../../README.md readme)
string(FIND "${readme}" "${example}" found)
if(found EQUAL -1)
  message(FATAL_ERROR "README.md no longer contains tests/consumer/main.cpp verbatim")
endif()
set(prefix ${WORK_DIR}/prefix)

function(run_step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE output
                  ERROR_VARIABLE output)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "consumer test step failed: ${ARGN}\n${output}")
  endif()
  set(step_output "${output}" PARENT_SCOPE)
endfunction()

run_step(${CMAKE_COMMAND} --install ${BEAMLQR_BUILD_DIR} --prefix ${prefix})
run_step(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build -G ${CMAKE_GENERATOR}
         -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE})
run_step(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run_step(${WORK_DIR}/build/consumer)
message(STATUS "consumer output:\n${step_output}")
