#include "beamlqr/distributed/distributed_matrix.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "scalapack.hpp"

namespace beamlqr::distributed {
namespace {

constexpr int kSource = 0;  // every matrix is distributed from process (0, 0)

// A descriptor of the whole matrix held by process (0, 0) alone: one block of rows x cols.
Descriptor root_descriptor(const ProcessGrid& grid, int rows, int cols) {
  Descriptor descriptor{};
  // DESCINIT wants LLD >= LOCr(M): all rows on grid row 0 (the root's), none elsewhere.
  const int lld = grid.my_row() == kSource ? std::max(1, rows) : 1;
  const int context = grid.context();
  int info = 0;
  descinit_(descriptor.data(), &rows, &cols, &rows, &cols, &kSource, &kSource, &context, &lld,
            &info);
  return descriptor;
}

}  // namespace

DistributedMatrix::DistributedMatrix(const ProcessGrid& grid, int rows, int cols) : grid_(&grid) {
  if (rows < 1 || cols < 1) {
    throw std::invalid_argument("DistributedMatrix: size " + std::to_string(rows) + " x " +
                                std::to_string(cols) + " must be at least 1 x 1");
  }
  const int block = grid.block_size();
  const int my_row = grid.my_row(), my_col = grid.my_col();
  const int nprow = grid.process_rows(), npcol = grid.process_cols();
  local_rows_ = numroc_(&rows, &block, &my_row, &kSource, &nprow);
  local_cols_ = numroc_(&cols, &block, &my_col, &kSource, &npcol);
  const int lld = std::max(1, local_rows_);
  int info = 0;
  const int context = grid.context();
  descinit_(descriptor_.data(), &rows, &cols, &block, &block, &kSource, &kSource, &context, &lld,
            &info);
  if (info != 0) {
    throw std::invalid_argument("DistributedMatrix: descinit rejected the descriptor (info " +
                                std::to_string(info) + ")");
  }
  local_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(lld) * std::max(1, local_cols_));
}

DistributedMatrix DistributedMatrix::scatter(const ProcessGrid& grid,
                                             const Eigen::Ref<const Eigen::MatrixXd>& on_root) {
  int size[2] = {static_cast<int>(on_root.rows()), static_cast<int>(on_root.cols())};
  MPI_Bcast(size, 2, MPI_INT, 0, grid.communicator());
  require_on_all(grid.communicator(), size[0] < 1 || size[1] < 1,
                 "DistributedMatrix::scatter: the root's matrix is empty (" +
                     std::to_string(size[0]) + " x " + std::to_string(size[1]) + ")");
  DistributedMatrix matrix(grid, size[0], size[1]);
  const Descriptor source = root_descriptor(grid, size[0], size[1]);
  // A contiguous copy: `on_root` may be a strided block.
  const Eigen::MatrixXd dense = grid.is_root() ? Eigen::MatrixXd(on_root) : Eigen::MatrixXd(1, 1);
  const int one = 1, context = grid.context();
  pdgemr2d_(&size[0], &size[1], dense.data(), &one, &one, source.data(), matrix.local_data(), &one,
            &one, matrix.descriptor_data(), &context);
  return matrix;
}

Eigen::MatrixXd DistributedMatrix::gather() const {
  const int m = rows(), n = cols();
  const Descriptor target = root_descriptor(*grid_, m, n);
  Eigen::MatrixXd dense = grid_->is_root() ? Eigen::MatrixXd(m, n) : Eigen::MatrixXd(1, 1);
  const int one = 1, context = grid_->context();
  pdgemr2d_(&m, &n, local_data(), &one, &one, descriptor_data(), dense.data(), &one, &one,
            target.data(), &context);
  return grid_->is_root() ? dense : Eigen::MatrixXd();
}

Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> DistributedMatrix::local() {
  return {local_.data(), local_rows_, local_cols_, Eigen::OuterStride<>(leading_dimension())};
}

Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>> DistributedMatrix::local() const {
  return {local_.data(), local_rows_, local_cols_, Eigen::OuterStride<>(leading_dimension())};
}

// INDXL2G with source process 0: block l / nb of this process is global block
// (l / nb) * nprocs + coordinate.
int DistributedMatrix::global_row(int local_row) const noexcept {
  const int block = grid_->block_size();
  return ((local_row / block) * grid_->process_rows() + grid_->my_row()) * block +
         local_row % block;
}

int DistributedMatrix::global_col(int local_col) const noexcept {
  const int block = grid_->block_size();
  return ((local_col / block) * grid_->process_cols() + grid_->my_col()) * block +
         local_col % block;
}

}  // namespace beamlqr::distributed
