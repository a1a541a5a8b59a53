# Fails, naming them, when a public header under HEADER_ROOT/beamlqr/ (detail/ folders aside) is
# missing from the umbrella header UMBRELLA, or when the umbrella includes a header that does not
# exist or one of the optional distributed module (which must stay out: the umbrella compiles
# without MPI).
#   cmake -DHEADER_ROOT=lib/include -DUMBRELLA=lib/include/beamlqr/beamlqr.hpp -P <this file>
# The glob is the point of the test and runs when the test runs, not at configure time, so a
# header added after configuring is still seen; the build itself never globs.
cmake_minimum_required(VERSION 3.21)
foreach(var HEADER_ROOT UMBRELLA)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "umbrella_header_test: -D${var}=... is required")
  endif()
  get_filename_component(${var} ${${var}} ABSOLUTE)
endforeach()

file(GLOB_RECURSE headers RELATIVE ${HEADER_ROOT} ${HEADER_ROOT}/beamlqr/*.hpp)
file(RELATIVE_PATH umbrella_name ${HEADER_ROOT} ${UMBRELLA})
list(REMOVE_ITEM headers ${umbrella_name})
list(FILTER headers EXCLUDE REGEX "^beamlqr/distributed/")
# Detail headers (beamlqr/<module>/detail/) are the modules' shared internals, not the API.
list(FILTER headers EXCLUDE REGEX "/detail/")
list(SORT headers)

file(STRINGS ${UMBRELLA} include_lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]beamlqr/")
set(included "")
foreach(line IN LISTS include_lines)
  string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*$" "\\1" header "${line}")
  list(APPEND included ${header})
endforeach()

set(missing ${headers})
if(included)
  list(REMOVE_ITEM missing ${included})
endif()
set(stale "")
set(distributed "")
foreach(header IN LISTS included)
  if(header MATCHES "^beamlqr/distributed/")
    list(APPEND distributed ${header})
  elseif(NOT EXISTS ${HEADER_ROOT}/${header})
    list(APPEND stale ${header})
  endif()
endforeach()

set(report "")
function(append_section title list_var)
  if(${list_var})
    string(APPEND report "\n${title}")
    foreach(header IN LISTS ${list_var})
      string(APPEND report "\n  ${header}")
    endforeach()
    set(report "${report}" PARENT_SCOPE)
  endif()
endfunction()
append_section("public headers the umbrella does not include (add them):" missing)
append_section("included by the umbrella but not found under ${HEADER_ROOT}:" stale)
append_section("distributed headers, which stay out of the umbrella (optional, MPI):" distributed)
if(report)
  message(FATAL_ERROR "umbrella_header_test: ${UMBRELLA}${report}")
endif()
list(LENGTH headers count)
message(STATUS "umbrella_header_test: ${umbrella_name} includes all ${count} public headers "
               "outside beamlqr/distributed/")
