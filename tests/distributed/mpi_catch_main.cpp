// The Catch2 main of the MPI tests: MPI_Init, the session on every rank, and one exit status
// for all ranks (non-zero if any rank failed), so that mpirun reports a failure on any rank.
#define CATCH_CONFIG_RUNNER
#include <mpi.h>

#include <catch2/catch.hpp>

int main(int argc, char* argv[]) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  Catch::Session session;
  int status = session.applyCommandLine(argc, argv);
  if (status == 0) status = session.run();
  int worst = 0;
  MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst != 0 ? 1 : 0;
}
