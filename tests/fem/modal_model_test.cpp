// Modal model of the finite element beam against the analytic spectra and modes.
//
// Expected values are independent of the code under test: the analytic roots (spectrum.hpp,
// beam_spectra.hpp) and modes (modes.hpp), and the Bloch-wave dispersion of the uniform
// Hermite mesh, omega_h / omega - 1 = q^4 / 1440 - q^6 / 50400 + O(q^8), q = k h, derived
// symbolically in papers/lqr-decentralization/derivations/fem_dispersion.py. The leading
// term holds for every boundary condition; the q^6 term is changed by the boundary layers
// of clamped and free ends, so the tests use the leading term with an O(q^2) relative
// remainder.
#include "beamlqr/fem/modal_model.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "beamlqr/analytic/beam_spectra.hpp"
#include "beamlqr/analytic/modes.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/allocation_budget.hpp"
#include "beamlqr/fem/convergence.hpp"
#include "beamlqr/fem/loads.hpp"
#include "fem/modal_rounding.hpp"

namespace {
using namespace beamlqr::fem;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kPi = 3.141592653589793;

BeamParameters with_elements(int elements) {
  BeamParameters p;
  p.elements = elements;
  return p;
}

// Normalised root k_n of the boundary condition.
double analytic_root(BoundaryCondition bc, int n) {
  switch (bc) {
    case BoundaryCondition::ClampedFree:
      return beamlqr::analytic::clamped_free_root(n);
    case BoundaryCondition::PinnedPinned:
      return beamlqr::analytic::pinned_pinned_root(n);
    case BoundaryCondition::ClampedClamped:
      break;
  }
  return beamlqr::analytic::clamped_clamped_root(n);
}

// omega_n = k_n^2 sqrt(EI / (rho A)) / L^2.
double analytic_frequency(const BeamParameters& p, BoundaryCondition bc, int n) {
  const double k = analytic_root(bc, n);
  return k * k * std::sqrt(p.bending_stiffness() / p.mass_per_length()) / (p.length * p.length);
}

// The analytic clamped-clamped mode sampled on the free DOFs: w = h(x/L), slope h'(x/L)/L.
Eigen::VectorXd analytic_clamped_shape(const BeamModel& model, int n) {
  const beamlqr::analytic::ClampedClampedMode mode(n);
  const double length = model.parameters().length;
  Eigen::VectorXd shape(model.free_dofs());
  for (Eigen::Index i = 0; i < shape.size(); ++i) {
    const int dof = model.free_dof_indices()[static_cast<std::size_t>(i)];
    const beamlqr::analytic::ModeDerivatives d =
        mode.derivatives(std::min(1.0, model.node_position(dof / 2) / length));
    shape(i) = dof % 2 == 0 ? d.value : d.first / length;
  }
  return shape;
}

const BoundaryCondition kAllConditions[] = {BoundaryCondition::ClampedClamped,
                                            BoundaryCondition::ClampedFree,
                                            BoundaryCondition::PinnedPinned};
}  // namespace

TEST_CASE("Default beam: first frequency as measured for the validation", "[fem]") {
  const BeamParameters p;
  const ModalModel modal = compute_modal_model(BeamModel(p));
  const double exact = analytic_frequency(p, BoundaryCondition::ClampedClamped, 1);
  const double q = analytic_root(BoundaryCondition::ClampedClamped, 1) / p.elements;
  const double expected_error = std::pow(q, 4) / 1440;  // 5.56e-8
  CHECK(modal.frequencies(0) ==
        Approx(20.423923).margin(5e-7));  // the validation's 20.423923 rad/s
  CHECK(exact == Approx(20.423922).margin(5e-7));
  // Relative remainder below q^2 / 4 (see the next test): 1.4e-2 here.
  CHECK((modal.frequencies(0) / exact - 1) == Approx(expected_error).epsilon(q * q / 4));
  CHECK(modal.frequencies.size() == 98);
  CHECK(modal.damping_ratios.size() == 98);
  CHECK((modal.damping_ratios.array() == p.damping_ratio).all());
  CHECK((modal.modal_mass.array() == 1.0).all());
  for (Eigen::Index i = 1; i < modal.frequencies.size(); ++i)
    CHECK(modal.frequencies(i) > modal.frequencies(i - 1));
}

TEST_CASE("Frequencies of all three boundary conditions follow the dispersion of the mesh",
          "[fem]") {
  for (const BoundaryCondition bc : kAllConditions) {
    for (const int elements : {20, 40}) {
      CAPTURE(to_string(bc), elements);
      const BeamParameters p = with_elements(elements);
      const BeamModel model(p, bc);
      const ModalModel modal = compute_modal_model(model);
      const Eigen::VectorXd rounding = frequency_rounding_bound(model, modal);
      for (int n = 1; n <= modal.frequencies.size(); ++n) {
        const double exact = analytic_frequency(p, bc, n);
        const double error = modal.frequencies(n - 1) / exact - 1;
        CAPTURE(n, error);
        // Rayleigh-Ritz with consistent mass: every discrete frequency is an upper bound
        // (up to rounding).
        CHECK(error >= -rounding(n - 1));
        const double q = analytic_root(bc, n) / elements;
        if (q > 1.0) continue;  // outside the range of the expansion
        const double leading = std::pow(q, 4) / 1440;
        // Relative remainder O(q^2): its coefficient is 1/35 in the interior (the Bloch
        // expansion) and up to 0.12 for the cantilever's first mode; q^2 / 4 bounds both,
        // plus the rounding of the frequency.
        CHECK(std::abs(error - leading) <= leading * q * q / 4 + 2 * rounding(n - 1));
      }
    }
  }
}

TEST_CASE("Frequency errors converge at order 4 in the element size", "[fem]") {
  const std::vector<int> meshes = {5, 10, 20, 40, 80, 160};
  for (const BoundaryCondition bc : kAllConditions) {
    CAPTURE(to_string(bc));
    std::vector<std::vector<double>> lengths(5), errors(5);
    for (const int elements : meshes) {
      const BeamParameters p = with_elements(elements);
      const BeamModel model(p, bc);
      const ModalModel modal = compute_modal_model(model, {5});
      const Eigen::VectorXd rounding = frequency_rounding_bound(model, modal);
      for (int n = 1; n <= 5; ++n) {
        const double error = std::abs(modal.frequencies(n - 1) / analytic_frequency(p, bc, n) - 1);
        // Only in the asymptotic range q = k h <= 1 (as in the previous test) and where
        // rounding (worst case) is below a tenth of the error.
        if (analytic_root(bc, n) / elements > 1.0 || error < 10 * rounding(n - 1)) continue;
        lengths[n - 1].push_back(p.element_length());
        errors[n - 1].push_back(error);
      }
    }
    for (int n = 1; n <= 5; ++n) {
      CAPTURE(n);
      REQUIRE(lengths[n - 1].size() >= 3);  // the cantilever's k_1 = 1.875 leaves 3
      const double order = fitted_convergence_order(lengths[n - 1], errors[n - 1]);
      CHECK(order >= 3.8);
      CHECK(order <= 4.2);
    }
  }
}

TEST_CASE("Mode shapes match the analytic modes (MAC) at 50 elements", "[fem]") {
  const BeamModel model;
  const ModalModel modal = compute_modal_model(model, {10});
  for (int n = 1; n <= 10; ++n) {
    CAPTURE(n);
    const double mac =
        modal_assurance_criterion(modal.shapes.col(n - 1), analytic_clamped_shape(model, n));
    CHECK(mac >= 1 - 1e-9);  // the FEM validation's acceptance level
  }
  // Pinned-pinned: h_n = sin(n pi x / L), slope (n pi / L) cos(n pi x / L).
  const BeamModel pinned(BeamParameters{}, BoundaryCondition::PinnedPinned);
  const ModalModel pinned_modal = compute_modal_model(pinned, {10});
  for (int n = 1; n <= 10; ++n) {
    Eigen::VectorXd shape(pinned.free_dofs());
    for (Eigen::Index i = 0; i < shape.size(); ++i) {
      const int dof = pinned.free_dof_indices()[static_cast<std::size_t>(i)];
      const double x = pinned.node_position(dof / 2);
      shape(i) = dof % 2 == 0 ? std::sin(n * kPi * x) : n * kPi * std::cos(n * kPi * x);
    }
    CHECK(modal_assurance_criterion(pinned_modal.shapes.col(n - 1), shape) >= 1 - 1e-9);
  }
}

TEST_CASE("Hermite-interpolated modes stay within the interpolation error of the analytic ones",
          "[fem]") {
  const BeamModel model;
  const BeamParameters& p = model.parameters();
  const ModalModel modal = compute_modal_model(model, {10});
  std::vector<double> positions;
  for (int i = 0; i <= 200; ++i) positions.push_back(p.length * i / 200);
  for (int n = 1; n <= 10; ++n) {
    CAPTURE(n);
    const beamlqr::analytic::ClampedClampedMode mode(n);
    // Mass-normalised analytic mode of the physical beam: h(x/L) / sqrt(rho A L).
    const double scale = 1.0 / std::sqrt(p.mass_per_length() * p.length);
    const Eigen::VectorXd fem = interpolate_deflection(model, modal.shapes.col(n - 1), positions);
    Eigen::VectorXd exact(fem.size());
    for (Eigen::Index i = 0; i < exact.size(); ++i)
      exact(i) = scale * mode.value(positions[static_cast<std::size_t>(i)] / p.length);
    const double sign = fem.dot(exact) < 0 ? -1.0 : 1.0;
    // Cubic Hermite interpolation error <= h^4 max|w''''| / 384 = (k h / L)^4 max|w| / 384,
    // |h| <= 2 (cos, sin and two decaying exponentials); the nodal error is smaller.
    const double q = mode.wavenumber() / p.elements;
    const double tolerance = std::pow(q, 4) / 384 * 2 * scale * 2;
    CHECK((sign * fem - exact).cwiseAbs().maxCoeff() <= tolerance);
  }
}

TEST_CASE("Mass-normalised modes are M- and K-orthogonal", "[fem]") {
  for (const BoundaryCondition bc : kAllConditions) {
    CAPTURE(to_string(bc));
    const BeamModel model(BeamParameters{}, bc);
    const ModalModel modal = compute_modal_model(model);
    const Eigen::MatrixXd& phi = modal.shapes;
    const Eigen::MatrixXd modal_mass = phi.transpose() * (model.mass() * phi);
    const Eigen::MatrixXd modal_stiffness = phi.transpose() * (model.stiffness() * phi);
    const double n = static_cast<double>(model.free_dofs());
    const Eigen::MatrixXd magnitude = phi.cwiseAbs();
    const Eigen::MatrixXd product_bound =
        magnitude.transpose() * (model.stiffness().cwiseAbs() * magnitude);
    for (Eigen::Index i = 0; i < phi.cols(); ++i)
      for (Eigen::Index j = 0; j < phi.cols(); ++j) {
        const double wi = modal.frequencies(i), wj = modal.frequencies(j);
        // Both products are off by the same relative amount (modal_rounding.hpp).
        const double relative = beamlqr::test::mass_orthogonality_tolerance(modal, i, j);
        const double mass_tolerance = relative;
        // Forming phi_i^T K phi_j itself rounds by (n + 8) eps |phi_i|^T |K| |phi_j|, far
        // above omega_i omega_j eps for the smooth low modes (K phi cancels).
        const double stiffness_tolerance =
            relative * wi * wj + (n + 8) * kEps * product_bound(i, j);
        CHECK(std::abs(modal_mass(i, j) - (i == j ? 1.0 : 0.0)) <= mass_tolerance);
        CHECK(std::abs(modal_stiffness(i, j) - (i == j ? wi * wi : 0.0)) <= stiffness_tolerance);
      }
  }
}

TEST_CASE("Unit-maximum normalisation scales the same shapes", "[fem]") {
  const BeamModel model(with_elements(12), BoundaryCondition::ClampedFree);
  const ModalModel mass_normalized = compute_modal_model(model);
  const ModalModel unit = compute_modal_model(model, {-1, ModeNormalization::UnitMaximum});
  CHECK(unit.frequencies == mass_normalized.frequencies);
  for (Eigen::Index i = 0; i < unit.shapes.cols(); ++i) {
    CAPTURE(i);
    double largest = 0.0;
    for (Eigen::Index r = 0; r < unit.shapes.rows(); ++r)
      if (model.free_dof_indices()[static_cast<std::size_t>(r)] % 2 == 0)
        largest = std::max(largest, std::abs(unit.shapes(r, i)));
    CHECK(largest == 1.0);  // divided by its own largest entry: exact
    const Eigen::VectorXd shape = unit.shapes.col(i);
    CHECK(unit.modal_mass(i) == Approx(shape.dot(model.mass() * shape)).epsilon(8 * kEps));
    // Same direction and the same sign convention: phi_unit = phi_mass sqrt(modal mass).
    const Eigen::VectorXd rescaled = mass_normalized.shapes.col(i) * std::sqrt(unit.modal_mass(i));
    CHECK((rescaled - shape).cwiseAbs().maxCoeff() <=
          64 * static_cast<double>(model.free_dofs()) * kEps);
  }
}

TEST_CASE("Mirror-symmetric modes take the sign of their leftmost peak", "[fem]") {
  // Clamped-clamped modes are symmetric or antisymmetric about mid-span: the largest |w|
  // sits at mirror nodes, equal to rounding. The convention (the leftmost peak is positive)
  // must decide, not the rounding, or the paper's modal initial condition changes with the
  // BLAS.
  const BeamModel model(with_elements(50));
  const ModalModel modal = compute_modal_model(model);
  const std::vector<int>& global = model.free_dof_indices();
  for (Eigen::Index mode = 0; mode < 15; ++mode) {
    CAPTURE(mode);
    double largest = 0.0;
    for (Eigen::Index r = 0; r < modal.shapes.rows(); ++r)
      if (global[static_cast<std::size_t>(r)] % 2 == 0)
        largest = std::max(largest, std::abs(modal.shapes(r, mode)));
    // The first deflection entry at the largest magnitude (to 1e-9: the mirror entries
    // agree to ~1e-12 here, distinct peaks differ by far more) is positive; its mirror
    // partner has the sign of the mode's symmetry, or the peak is the mid-span node of a
    // symmetric mode.
    Eigen::Index first = -1, mirror = -1;
    for (Eigen::Index r = 0; r < modal.shapes.rows(); ++r) {
      if (global[static_cast<std::size_t>(r)] % 2 != 0) continue;
      if (std::abs(modal.shapes(r, mode)) < (1 - 1e-9) * largest) continue;
      (first < 0 ? first : mirror) = r;
    }
    REQUIRE(first >= 0);
    CHECK(modal.shapes(first, mode) > 0.0);
    const double symmetry = (mode % 2 == 0) ? 1.0 : -1.0;  // modes 1, 3, ... symmetric
    if (mirror < 0) {
      CHECK(symmetry == 1.0);
      CHECK(global[static_cast<std::size_t>(first)] == 50);  // w at node 25 of 0..50
    } else {
      CHECK(modal.shapes(mirror, mode) ==
            Approx(symmetry * modal.shapes(first, mode)).epsilon(1e-9));
    }
  }
}

TEST_CASE("Keeping the first m modes returns the lowest m", "[fem]") {
  const BeamModel model(with_elements(10));
  const ModalModel all = compute_modal_model(model);
  const ModalModel three = compute_modal_model(model, {3});
  REQUIRE(three.frequencies.size() == 3);
  CHECK(three.shapes.cols() == 3);
  CHECK(three.frequencies == all.frequencies.head(3));
  CHECK(three.shapes == all.shapes.leftCols(3));
}

TEST_CASE("compute_modal_model and the helpers reject bad input", "[fem]") {
  const BeamModel model(with_elements(4));  // 6 free DOFs
  for (const int modes : {0, -2, 7})
    CHECK_THROWS_AS(compute_modal_model(model, {modes}), std::invalid_argument);
  CHECK_NOTHROW(compute_modal_model(model, {6}));
  // One pinned-pinned element keeps only the two end slopes: no deflection to scale by.
  const BeamModel slopes_only(with_elements(1), BoundaryCondition::PinnedPinned);
  CHECK_THROWS_WITH(compute_modal_model(slopes_only),
                    Catch::Matchers::Contains("no nodal deflection"));
  ModalModel other = compute_modal_model(BeamModel(with_elements(5)));
  CHECK_THROWS_AS(frequency_rounding_bound(model, other), std::invalid_argument);
}

TEST_CASE("modal_assurance_criterion closed forms", "[fem]") {
  const Eigen::Vector3d a(1, 2, 3);
  CHECK(modal_assurance_criterion(a, -2.5 * a) == Approx(1.0).epsilon(4 * kEps));
  // Orthogonal: the normalised cosine rounds to a few eps, its square to ~eps^2.
  CHECK(modal_assurance_criterion(a, Eigen::Vector3d(3, 0, -1)) <= 16 * kEps * kEps);
  // cos^2 of 45 degrees.
  CHECK(modal_assurance_criterion(Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1)) ==
        Approx(0.5).epsilon(4 * kEps));
  // No overflow for huge or tiny entries.
  CHECK(modal_assurance_criterion(1e200 * a, 1e-200 * a) == Approx(1.0).epsilon(8 * kEps));
  CHECK_THROWS_AS(modal_assurance_criterion(a, Eigen::Vector2d(1, 1)), std::invalid_argument);
  CHECK_THROWS_AS(modal_assurance_criterion(Eigen::VectorXd(), Eigen::VectorXd()),
                  std::invalid_argument);
  CHECK_THROWS_AS(modal_assurance_criterion(a, Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST_CASE("compute_modal_model refuses a dense eigenproblem above the allocation limit", "[fem]") {
  // 100 000 elements: 199 998 free DOFs, five dense matrices of 320 GB each. The sparse model
  // itself is small (about 0.14 GB) and is built; the modal solve is refused before any of
  // its matrices exists.
  constexpr std::uint64_t kGib = std::uint64_t{1} << 30;
  const BeamModel large(with_elements(100'000));
  {
    const beamlqr::ScopedAllocationLimit machine(64 * kGib);
    try {
      const ModalModel modal = compute_modal_model(large);
      FAIL("no AllocationError, " << modal.frequencies.size() << " modes");
    } catch (const beamlqr::AllocationError& error) {
      CHECK_THAT(error.what(), Catch::Matchers::Contains("compute_modal_model: 199998 modes of "
                                                         "199998 DOFs (100000 elements") &&
                                   Catch::Matchers::Contains("GiB of memory") &&
                                   Catch::Matchers::Contains("limit of 64 GiB"));
      CHECK(error.requested() == modal_model_bytes(199'998, 199'998));
    }
    // Five modes still need the four square matrices of the reduction.
    CHECK_THROWS_AS(compute_modal_model(large, {5}), beamlqr::AllocationError);
  }
  // 4 n^2 + n m + 4 n + 3 m doubles; the limit decides to the byte.
  CHECK(modal_model_bytes(18, 3).bytes() == 8 * (4 * 18 * 18 + 18 * 3 + 4 * 18 + 3 * 3));
  const BeamModel small(with_elements(10));  // 18 free DOFs
  {
    const beamlqr::ScopedAllocationLimit exact(modal_model_bytes(18, 3).bytes());
    CHECK(compute_modal_model(small, {3}).frequencies.size() == 3);
  }
  {
    const beamlqr::ScopedAllocationLimit below(modal_model_bytes(18, 3).bytes() - 1);
    CHECK_THROWS_AS(compute_modal_model(small, {3}), beamlqr::AllocationError);
  }
}
