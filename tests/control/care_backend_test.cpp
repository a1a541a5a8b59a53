// The Riccati driver's contract on the dense backend (care_backend_contract.hpp); the
// distributed tests run the same body on both backends.

#include <catch2/catch.hpp>

#include "care_backend_contract.hpp"

TEST_CASE("every CareResult invariant holds on the dense backend, every method and problem",
          "[care][contract]") {
  beamlqr::test::run_care_contract({beamlqr::test::dense_backend()});
}
