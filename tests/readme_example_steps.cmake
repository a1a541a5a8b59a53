# Shared by the scripts that run a README example from an installed copy (tests/consumer,
# python/tests): the example must stand in the README verbatim, and each step must succeed.

# Fails unless README.md (`readme`) contains the file `example` verbatim: it cannot rot.
function(require_in_readme example readme)
  file(READ ${example} example_text)
  file(READ ${readme} readme_text)
  string(FIND "${readme_text}" "${example_text}" found)
  if(found EQUAL -1)
    message(FATAL_ERROR "README.md no longer contains ${example} verbatim")
  endif()
endfunction()

# Runs a command; fails with its output unless it succeeds, else sets step_output.
function(run_step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE output
                  ERROR_VARIABLE output)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "step failed: ${ARGN}\n${output}")
  endif()
  set(step_output "${output}" PARENT_SCOPE)
endfunction()
