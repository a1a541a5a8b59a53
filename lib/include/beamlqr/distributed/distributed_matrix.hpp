#pragma once
/// @file
/// A dense matrix distributed block-cyclically over a ProcessGrid, with its ScaLAPACK array
/// descriptor (Blackford et al. 1997, ScaLAPACK Users' Guide, sec. 4.3).

#include <Eigen/Dense>
#include <array>

#include "beamlqr/distributed/process_grid.hpp"

namespace beamlqr::distributed {

/// The ScaLAPACK array descriptor (DTYPE = 1, CTXT, M, N, MB, NB, RSRC, CSRC, LLD) of a
/// matrix stored block-cyclically: global entry (i, j) (0-based) lives on process
/// ((i / MB) mod nprow, (j / NB) mod npcol), counted from (RSRC, CSRC).
using Descriptor = std::array<int, 9>;

/// A rows x cols matrix on `grid` in square blocks of grid.block_size(), distributed from
/// process (0, 0); each process stores its local part column-major (leading dimension
/// >= 1). The grid must outlive the matrix. Construction is local (no communication).
class DistributedMatrix {
 public:
  /// Zero-initialised. @throws std::invalid_argument if rows or cols < 1.
  DistributedMatrix(const ProcessGrid& grid, int rows, int cols);

  /// The matrix `on_root` of the root process distributed over `grid` (pdgemr2d); its value
  /// on other processes is ignored. Collective. @throws std::invalid_argument on every
  /// process if the root's matrix is empty.
  [[nodiscard]] static DistributedMatrix scatter(const ProcessGrid& grid,
                                                 const Eigen::Ref<const Eigen::MatrixXd>& on_root);
  /// The whole matrix on the root process (pdgemr2d), an empty matrix elsewhere. Collective.
  [[nodiscard]] Eigen::MatrixXd gather() const;

  [[nodiscard]] const ProcessGrid& grid() const noexcept { return *grid_; }
  [[nodiscard]] int rows() const noexcept { return descriptor_[2]; }
  [[nodiscard]] int cols() const noexcept { return descriptor_[3]; }
  [[nodiscard]] const Descriptor& descriptor() const noexcept { return descriptor_; }
  [[nodiscard]] const int* descriptor_data() const noexcept { return descriptor_.data(); }
  /// This process's part, local_rows() x local_cols(), column-major with leading dimension
  /// leading_dimension().
  [[nodiscard]] double* local_data() noexcept { return local_.data(); }
  [[nodiscard]] const double* local_data() const noexcept { return local_.data(); }
  [[nodiscard]] int local_rows() const noexcept { return local_rows_; }
  [[nodiscard]] int local_cols() const noexcept { return local_cols_; }
  [[nodiscard]] int leading_dimension() const noexcept { return descriptor_[8]; }
  /// The local part as an Eigen map.
  [[nodiscard]] Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> local();
  [[nodiscard]] Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> local() const;
  /// Global (0-based) index of a local row or column (ScaLAPACK's INDXL2G).
  [[nodiscard]] int global_row(int local_row) const noexcept;
  [[nodiscard]] int global_col(int local_col) const noexcept;

 private:
  const ProcessGrid* grid_;
  Descriptor descriptor_{};
  int local_rows_ = 0, local_cols_ = 0;
  Eigen::VectorXd local_;
};

}  // namespace beamlqr::distributed
