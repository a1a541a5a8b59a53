// The distributed module without MPI_Init: the grid refuses to start (this executable's main
// is Catch's own, which never initialises MPI).
#include <catch2/catch.hpp>
#include <stdexcept>

#include "beamlqr/distributed/process_grid.hpp"

TEST_CASE("ProcessGrid: MPI not initialised throws", "[distributed]") {
  CHECK_THROWS_WITH(beamlqr::distributed::ProcessGrid(MPI_COMM_WORLD, 1, 1, 16),
                    Catch::Contains("MPI is not initialised"));
}
