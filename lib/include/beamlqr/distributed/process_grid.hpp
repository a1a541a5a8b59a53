#pragma once
/// @file
/// A BLACS process grid over an MPI communicator, with the block size of the matrices
/// distributed on it (Blackford et al. 1997, ScaLAPACK Users' Guide, ch. 4).

#include <mpi.h>

#include <string>

namespace beamlqr::distributed {

/// An nprow x npcol BLACS grid (row-major) over every process of `comm`, and the square block
/// size of the block-cyclic matrices on it (any size >= 1; solve_care_distributed clamps a
/// block larger than its largest matrix). Rank 0 of `comm` is process (0, 0), the root of
/// scatters and gathers. Owns its BLACS context (released on destruction); not copyable.
/// Collective: every process of `comm` constructs and destroys it with the same arguments.
/// Example: `ProcessGrid grid(MPI_COMM_WORLD, 2, 2, 64);` on 4 ranks.
class ProcessGrid {
 public:
  /// @throws std::invalid_argument if MPI is not initialised, process_rows * process_cols
  ///         differs from the size of `comm`, or a size is < 1; the same on every process.
  ProcessGrid(MPI_Comm comm, int process_rows, int process_cols, int block_size);
  /// The squarest grid over every process of `comm` (nprow <= npcol).
  [[nodiscard]] static ProcessGrid squarest(MPI_Comm comm, int block_size);
  ~ProcessGrid();
  ProcessGrid(const ProcessGrid&) = delete;
  ProcessGrid& operator=(const ProcessGrid&) = delete;
  ProcessGrid(ProcessGrid&& other) noexcept;
  ProcessGrid& operator=(ProcessGrid&&) = delete;

  [[nodiscard]] MPI_Comm communicator() const noexcept { return comm_; }
  [[nodiscard]] int context() const noexcept { return context_; }
  [[nodiscard]] int process_rows() const noexcept { return process_rows_; }
  [[nodiscard]] int process_cols() const noexcept { return process_cols_; }
  [[nodiscard]] int my_row() const noexcept { return my_row_; }
  [[nodiscard]] int my_col() const noexcept { return my_col_; }
  [[nodiscard]] int block_size() const noexcept { return block_size_; }
  [[nodiscard]] int rank() const noexcept { return rank_; }
  [[nodiscard]] int size() const noexcept { return process_rows_ * process_cols_; }
  [[nodiscard]] bool is_root() const noexcept { return rank_ == 0; }

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int system_handle_ = -1;
  int context_ = -1;
  int process_rows_ = 0, process_cols_ = 0, my_row_ = -1, my_col_ = -1;
  int block_size_ = 0;
  int rank_ = -1;
};

/// Throws the same std::invalid_argument on every process of `comm` if `failed` is true on
/// any of them (an MPI_Allreduce of the verdict; the message is that of the lowest failing
/// rank, broadcast), so that a check failing on one process never leaves the others waiting
/// in a collective. Collective.
void require_on_all(MPI_Comm comm, bool failed, const std::string& message);

}  // namespace beamlqr::distributed
