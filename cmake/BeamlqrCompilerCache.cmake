# A compiler cache for repeated builds of the same sources (CI's fresh clones, the sanitized and
# fuzz builds beside the dev one). BEAMLQR_COMPILER_CACHE=AUTO uses Debian's ccache when it is
# installed; the cache itself lives outside the source tree (ccache's default, ~/.cache/ccache).
# CCACHE_BASEDIR makes paths under the source tree relative, so two clones in different folders
# share entries; CCACHE_NOHASHDIR keeps the build folder out of the hash of -g compilations
# (the debug info then names paths relative to the build folder).
set(BEAMLQR_COMPILER_CACHE AUTO CACHE STRING "Compile through ccache: AUTO, ON or OFF")
set_property(CACHE BEAMLQR_COMPILER_CACHE PROPERTY STRINGS AUTO ON OFF)
if(NOT BEAMLQR_COMPILER_CACHE STREQUAL "OFF" AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(BEAMLQR_CCACHE_PROGRAM ccache)
  if(BEAMLQR_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER
        "${CMAKE_COMMAND}" -E env "CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}" CCACHE_NOHASHDIR=1
        CCACHE_MAXSIZE=16G "${BEAMLQR_CCACHE_PROGRAM}")
  elseif(BEAMLQR_COMPILER_CACHE STREQUAL "ON")
    message(FATAL_ERROR "BEAMLQR_COMPILER_CACHE=ON but ccache was not found (Debian: ccache)")
  endif()
endif()
