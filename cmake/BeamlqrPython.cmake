# Decides whether the Python module is built (BEAMLQR_PYTHON_ENABLED) and finds its
# dependencies: Debian's python3-dev, python3-numpy and pybind11-dev.
#
# The interpreter is Debian's /usr/bin/python3 unless Python3_EXECUTABLE says otherwise: the
# `python3` first on a PATH can be a separate build (pyenv, conda) that cannot import
# Debian's NumPy and SciPy, against which the module and its tests are built and run.
# A sanitized build skips the module: an AddressSanitizer-built extension cannot be loaded
# into an uninstrumented interpreter.
set(BEAMLQR_PYTHON_ENABLED OFF)
if(BEAMLQR_BUILD_PYTHON STREQUAL "OFF")
  return()
endif()
if(BEAMLQR_SANITIZE)
  if(BEAMLQR_BUILD_PYTHON STREQUAL "ON")
    message(FATAL_ERROR "BEAMLQR_BUILD_PYTHON=ON cannot be combined with BEAMLQR_SANITIZE: "
                        "a sanitized extension cannot be loaded into /usr/bin/python3")
  endif()
  message(STATUS "beamlqr: Python module skipped (BEAMLQR_SANITIZE)")
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter of the Python module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
if(Python3_FOUND)
  # With Python3 found first, pybind11 uses it (its FindPython mode) rather than searching.
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python3_FOUND AND pybind11_FOUND)
  set(BEAMLQR_PYTHON_ENABLED ON)
  message(STATUS "beamlqr: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}), "
                 "pybind11 ${pybind11_VERSION}")
elseif(BEAMLQR_BUILD_PYTHON STREQUAL "ON")
  message(FATAL_ERROR "BEAMLQR_BUILD_PYTHON=ON needs python3-dev, python3-numpy and "
                      "pybind11-dev (scripts/install-deps)")
else()
  message(STATUS "beamlqr: Python module skipped (install python3-dev, python3-numpy, "
                 "pybind11-dev)")
endif()
