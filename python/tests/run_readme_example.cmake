# Installs the build tree into a temporary prefix and runs the README's Python example with
# only that prefix on PYTHONPATH, under the interpreter the module was built for: the
# example, the install layout and the README's PYTHONPATH line are tested together.
file(REMOVE_RECURSE ${WORK_DIR})

include(${CMAKE_CURRENT_LIST_DIR}/../../tests/readme_example_steps.cmake)
require_in_readme(${EXAMPLE} ${README})
set(prefix ${WORK_DIR}/prefix)

run_step(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
set(ENV{PYTHONPATH} ${prefix}/${INSTALL_DIR})
set(ENV{PYTHONDONTWRITEBYTECODE} 1)
# The module that runs is the installed one, with its stub beside it.
run_step(${PYTHON} -c "import beamlqr, pathlib, sys; f = pathlib.Path(beamlqr.__file__); \
sys.exit(0 if f.is_relative_to('${prefix}') and f.with_name('beamlqr.pyi').is_file() else \
'beamlqr imported from ' + str(f))")
run_step(${PYTHON} ${EXAMPLE})
message(STATUS "example output:\n${step_output}")
