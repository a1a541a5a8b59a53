# Decides whether the distributed Riccati solver (lib/src/distributed) is built
# (BEAMLQR_DISTRIBUTED_ENABLED) and finds its dependencies: MPI (Debian's libopenmpi-dev) and
# ScaLAPACK with its BLACS (libscalapack-openmpi-dev: libscalapack-openmpi.so).
# A sanitized build skips it: OpenMPI reports leaks of its own under AddressSanitizer.
set(BEAMLQR_DISTRIBUTED_ENABLED OFF)
if(BEAMLQR_BUILD_DISTRIBUTED STREQUAL "OFF")
  return()
endif()
if(BEAMLQR_SANITIZE)
  if(BEAMLQR_BUILD_DISTRIBUTED STREQUAL "ON")
    message(FATAL_ERROR "BEAMLQR_BUILD_DISTRIBUTED=ON cannot be combined with BEAMLQR_SANITIZE: "
                        "OpenMPI reports leaks of its own under AddressSanitizer")
  endif()
  message(STATUS "beamlqr: distributed solver skipped (BEAMLQR_SANITIZE)")
  return()
endif()
# FindMPI's C component needs the C language (the project itself is C++ only).
enable_language(C)
find_package(MPI COMPONENTS C CXX QUIET)
include(BeamlqrScaLAPACK)
if(MPI_FOUND AND TARGET BeamlqrScaLAPACK::ScaLAPACK)
  set(BEAMLQR_DISTRIBUTED_ENABLED ON)
  message(STATUS "beamlqr: distributed solver with MPI ${MPI_CXX_VERSION} and "
                 "${BEAMLQR_SCALAPACK_LIBRARY}")
elseif(BEAMLQR_BUILD_DISTRIBUTED STREQUAL "ON")
  message(FATAL_ERROR "BEAMLQR_BUILD_DISTRIBUTED=ON needs libopenmpi-dev, openmpi-bin and "
                      "libscalapack-openmpi-dev (scripts/install-deps)")
else()
  message(STATUS "beamlqr: distributed solver skipped (install libopenmpi-dev, openmpi-bin, "
                 "libscalapack-openmpi-dev)")
endif()
