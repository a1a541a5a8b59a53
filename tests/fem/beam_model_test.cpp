// Assembly and boundary conditions: symmetry, definiteness, rigid-body states, total mass,
// the free DOF bookkeeping of each boundary condition.
#include "beamlqr/fem/beam_model.hpp"

#include <Eigen/Cholesky>
#include <catch2/catch.hpp>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/fem/assembly.hpp"

namespace {
using namespace beamlqr::fem;
constexpr double kEps = std::numeric_limits<double>::epsilon();

BeamParameters with_elements(int elements) {
  BeamParameters p;
  p.elements = elements;
  return p;
}
}  // namespace

TEST_CASE("Global matrices are symmetric, banded, and reproduce rigid motions", "[fem]") {
  const BeamParameters p = with_elements(7);
  const GlobalMatrices global = assemble_global_matrices(p);
  const Eigen::MatrixXd mass = Eigen::MatrixXd(global.mass);
  const Eigen::MatrixXd stiffness = Eigen::MatrixXd(global.stiffness);
  REQUIRE(mass.rows() == 16);
  CHECK(mass == mass.transpose());
  CHECK(stiffness == stiffness.transpose());
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j)
      if (std::abs(i - j) > 3) CHECK((mass(i, j) == 0.0 && stiffness(i, j) == 0.0));
  CHECK(global.mass.nonZeros() <= 16 * 7);  // sparse: at most 16 entries per element

  Eigen::VectorXd translation = Eigen::VectorXd::Zero(16), rotation = Eigen::VectorXd::Zero(16);
  for (int node = 0; node <= 7; ++node) {
    translation(2 * node) = 1.0;
    rotation(2 * node) = node * p.element_length();  // w = x, dw/dx = 1
    rotation(2 * node + 1) = 1.0;
  }
  const double scale = stiffness.cwiseAbs().maxCoeff();
  // Each entry of K u sums <= 8 products of the scale: 16 eps covers it.
  CHECK((stiffness * translation).cwiseAbs().maxCoeff() <= 16 * kEps * scale);
  CHECK((stiffness * rotation).cwiseAbs().maxCoeff() <= 16 * kEps * scale);
  // Total mass rho A L (a sum of 7 element masses).
  CHECK(translation.dot(mass * translation) ==
        Approx(p.mass_per_length() * p.length).epsilon(64 * kEps));
  // Free-free: exactly two zero modes, so K is singular but M is positive definite.
  CHECK(Eigen::LLT<Eigen::MatrixXd>(mass).info() == Eigen::Success);
}

TEST_CASE("Boundary conditions remove the right DOFs", "[fem]") {
  const BeamParameters p = with_elements(4);  // global DOFs 0..9
  const BeamModel clamped(p, BoundaryCondition::ClampedClamped);
  CHECK(clamped.free_dof_indices() == std::vector<int>{2, 3, 4, 5, 6, 7});
  const BeamModel cantilever(p, BoundaryCondition::ClampedFree);
  CHECK(cantilever.free_dof_indices() == std::vector<int>{2, 3, 4, 5, 6, 7, 8, 9});
  const BeamModel pinned(p, BoundaryCondition::PinnedPinned);
  CHECK(pinned.free_dof_indices() == std::vector<int>{1, 2, 3, 4, 5, 6, 7, 9});
  CHECK(pinned.free_index(9) == 7);
  CHECK(pinned.free_index(8) == -1);
  CHECK(pinned.free_index(0) == -1);
  CHECK(pinned.free_index(1) == 0);
  CHECK(clamped.free_dofs() == 6);
  CHECK(clamped.boundary_condition() == BoundaryCondition::ClampedClamped);
  CHECK(clamped.parameters().elements == 4);
  CHECK(clamped.node_position(0) == 0.0);
  CHECK(clamped.node_position(4) == p.length);
  CHECK(clamped.node_position(1) == 0.25);
}

TEST_CASE("Constrained matrices are the free rows and columns, symmetric positive definite",
          "[fem]") {
  const BeamParameters p = with_elements(6);
  const GlobalMatrices global = assemble_global_matrices(p);
  for (const BoundaryCondition bc :
       {BoundaryCondition::ClampedClamped, BoundaryCondition::ClampedFree,
        BoundaryCondition::PinnedPinned}) {
    const BeamModel model(p, bc);
    const Eigen::MatrixXd mass = Eigen::MatrixXd(model.mass());
    const Eigen::MatrixXd stiffness = Eigen::MatrixXd(model.stiffness());
    CHECK(mass == mass.transpose());
    CHECK(stiffness == stiffness.transpose());
    CHECK(Eigen::LLT<Eigen::MatrixXd>(mass).info() == Eigen::Success);
    CHECK(Eigen::LLT<Eigen::MatrixXd>(stiffness).info() == Eigen::Success);
    const std::vector<int>& dofs = model.free_dof_indices();
    for (std::size_t i = 0; i < dofs.size(); ++i)
      for (std::size_t j = 0; j < dofs.size(); ++j) {
        CHECK(mass(i, j) == global.mass.coeff(dofs[i], dofs[j]));
        CHECK(stiffness(i, j) == global.stiffness.coeff(dofs[i], dofs[j]));
      }
  }
}

TEST_CASE("BeamModel rejects bad input", "[fem]") {
  CHECK_THROWS_AS(BeamModel(with_elements(0)), std::invalid_argument);
  BeamParameters negative;
  negative.length = -1.0;
  CHECK_THROWS_AS(BeamModel(negative), std::invalid_argument);
  CHECK_THROWS_AS(assemble_global_matrices(negative), std::invalid_argument);
  // One clamped-clamped element has no free DOF.
  CHECK_THROWS_WITH(BeamModel(with_elements(1)), Catch::Matchers::Contains("no free DOF"));
  CHECK_NOTHROW(BeamModel(with_elements(1), BoundaryCondition::ClampedFree));
  const BeamModel model(with_elements(3));
  CHECK_THROWS_AS(model.node_position(-1), std::invalid_argument);
  CHECK_THROWS_AS(model.node_position(4), std::invalid_argument);
  CHECK_THROWS_AS(model.free_index(-1), std::invalid_argument);
  CHECK_THROWS_AS(model.free_index(8), std::invalid_argument);
}

TEST_CASE("BeamModel refuses a mesh above the allocation limit before assembling it", "[fem]") {
  // The validated maximum, 2^24 elements, against a 16 GiB machine: the estimate (about
  // 1.4 kB per element) is refused at once, nothing is assembled.
  constexpr int kMaxElements = 1 << 24;
  constexpr std::uint64_t kGib = std::uint64_t{1} << 30;
  {
    const beamlqr::ScopedAllocationLimit machine(16 * kGib);
    try {
      const BeamModel model(with_elements(kMaxElements));
      FAIL("no AllocationError, " << model.free_dofs() << " free DOFs");
    } catch (const beamlqr::AllocationError& error) {
      CHECK_THAT(error.what(), Catch::Matchers::Contains("BeamModel: 16777216 elements") &&
                                   Catch::Matchers::Contains("33554434 DOFs") &&
                                   Catch::Matchers::Contains("GiB of memory") &&
                                   Catch::Matchers::Contains("limit of 16 GiB"));
      CHECK(error.requested() == beam_model_bytes(kMaxElements));
      CHECK(error.limit_bytes() == 16 * kGib);
    }
  }
  // The check compares the estimate itself: a limit of exactly the estimate builds the model,
  // one byte less refuses it; the assembly alone checks its own, smaller, peak.
  const std::uint64_t estimate = beam_model_bytes(1000).bytes();
  {
    const beamlqr::ScopedAllocationLimit exact(estimate);
    CHECK(BeamModel(with_elements(1000)).free_dofs() == 1998);
  }
  {
    const beamlqr::ScopedAllocationLimit below(estimate - 1);
    CHECK_THROWS_AS(BeamModel(with_elements(1000)), beamlqr::AllocationError);
    CHECK_NOTHROW(assemble_global_matrices(with_elements(1000)));
  }
  {
    const beamlqr::ScopedAllocationLimit below(global_matrices_bytes(1000).bytes() - 1);
    CHECK_THROWS_WITH(assemble_global_matrices(with_elements(1000)),
                      Catch::Matchers::Contains("assemble_global_matrices: 1000 elements"));
  }
}

TEST_CASE("The memory estimates cover what the model keeps", "[fem]") {
  for (const int elements : {1, 7, 100}) {
    CAPTURE(elements);
    const BeamModel model(with_elements(elements), BoundaryCondition::ClampedFree);
    const GlobalMatrices global = assemble_global_matrices(with_elements(elements));
    const auto stored = [](const Eigen::SparseMatrix<double>& m) {
      return beamlqr::ByteCount::sparse_matrix(m.nonZeros(), m.cols());
    };
    // The formula's entry count is the assembled pattern's: 12 N_e + 4.
    CHECK(global.mass.nonZeros() == 12 * elements + 4);
    CHECK(global.stiffness.nonZeros() == 12 * elements + 4);
    CHECK(stored(global.mass) + stored(global.stiffness) <= global_matrices_bytes(elements));
    CHECK(stored(model.mass()) + stored(model.stiffness()) <= beam_model_bytes(elements));
    CHECK(global_matrices_bytes(elements) <= beam_model_bytes(elements));
  }
}
