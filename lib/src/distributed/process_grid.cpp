#include "beamlqr/distributed/process_grid.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "scalapack.hpp"

namespace beamlqr::distributed {

void require_on_all(MPI_Comm comm, bool failed, const std::string& message) {
  int size = 0, rank = 0;
  MPI_Comm_size(comm, &size);
  MPI_Comm_rank(comm, &rank);
  const int candidate = failed ? rank : size;
  int first_failing = size;
  MPI_Allreduce(&candidate, &first_failing, 1, MPI_INT, MPI_MIN, comm);
  if (first_failing == size) return;
  int length = rank == first_failing ? static_cast<int>(message.size()) : 0;
  MPI_Bcast(&length, 1, MPI_INT, first_failing, comm);
  std::string text = rank == first_failing ? message : std::string(length, ' ');
  MPI_Bcast(text.data(), length, MPI_CHAR, first_failing, comm);
  throw std::invalid_argument(text);
}

ProcessGrid::ProcessGrid(MPI_Comm comm, int process_rows, int process_cols, int block_size) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) {
    throw std::invalid_argument("ProcessGrid: MPI is not initialised (call MPI_Init first)");
  }
  int size = 0;
  MPI_Comm_size(comm, &size);
  // The arguments are the same on every process (the class contract), so these checks agree.
  if (process_rows < 1 || process_cols < 1 || block_size < 1) {
    throw std::invalid_argument("ProcessGrid: grid " + std::to_string(process_rows) + " x " +
                                std::to_string(process_cols) + " and block size " +
                                std::to_string(block_size) + " must all be >= 1");
  }
  if (process_rows * process_cols != size) {
    throw std::invalid_argument("ProcessGrid: a " + std::to_string(process_rows) + " x " +
                                std::to_string(process_cols) + " grid does not fit the " +
                                std::to_string(size) + " processes of the communicator");
  }
  comm_ = comm;
  MPI_Comm_rank(comm, &rank_);
  block_size_ = block_size;
  system_handle_ = Csys2blacs_handle(comm);
  context_ = system_handle_;
  Cblacs_gridinit(&context_, "Row", process_rows, process_cols);
  Cblacs_gridinfo(context_, &process_rows_, &process_cols_, &my_row_, &my_col_);
}

ProcessGrid ProcessGrid::squarest(MPI_Comm comm, int block_size) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  int rows = 1;
  for (int candidate = 1; candidate * candidate <= size; ++candidate) {
    if (size % candidate == 0) rows = candidate;
  }
  return ProcessGrid(comm, rows, size / rows, block_size);
}

ProcessGrid::ProcessGrid(ProcessGrid&& other) noexcept
    : comm_(other.comm_),
      system_handle_(std::exchange(other.system_handle_, -1)),
      context_(std::exchange(other.context_, -1)),
      process_rows_(other.process_rows_),
      process_cols_(other.process_cols_),
      my_row_(other.my_row_),
      my_col_(other.my_col_),
      block_size_(other.block_size_),
      rank_(other.rank_) {}

ProcessGrid::~ProcessGrid() {
  // After MPI_Finalize nothing can be released (a grid that outlived it: the caller's error).
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized) return;
  if (context_ >= 0) Cblacs_gridexit(context_);
  if (system_handle_ >= 0) Cfree_blacs_system_handle(system_handle_);
}

}  // namespace beamlqr::distributed
