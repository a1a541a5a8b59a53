# Finds ScaLAPACK with its BLACS (Debian's libscalapack-openmpi-dev: libscalapack-openmpi.so)
# as the imported target BeamlqrScaLAPACK::ScaLAPACK. Used by the build
# (BeamlqrDistributed.cmake) and installed beside beamlqrConfig.cmake, so that a consumer of
# beamlqr::distributed finds the same library without the source tree.
if(NOT TARGET BeamlqrScaLAPACK::ScaLAPACK)
  find_library(BEAMLQR_SCALAPACK_LIBRARY NAMES scalapack-openmpi scalapack)
  if(BEAMLQR_SCALAPACK_LIBRARY)
    add_library(BeamlqrScaLAPACK::ScaLAPACK UNKNOWN IMPORTED)
    set_target_properties(BeamlqrScaLAPACK::ScaLAPACK PROPERTIES
      IMPORTED_LOCATION ${BEAMLQR_SCALAPACK_LIBRARY})
  endif()
endif()
