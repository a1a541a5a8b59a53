// Paper eq. 44 on the finite element beam: Phi^-1 = M_m^-1 Phi^T M is a left inverse for
// both normalisations, nodal gains times Phi give back the modal gains, and the eight
// distributed blocks and the point profiles are a permutation of F_1, F_2 by DOF kind.
#include "beamlqr/studies/nodal_gains.hpp"

#include <catch2/catch.hpp>
#include <limits>

#include "beamlqr/control/lqr.hpp"
#include "beamlqr/studies/beam_study.hpp"
#include "studies/small_beam_study.hpp"

namespace {

using beamlqr::fem::ModeNormalization;
using beamlqr::studies::ActuatorLayout;
using beamlqr::studies::BeamStudy;
using beamlqr::studies::NodalLoads;
using beamlqr::studies::PointForces;
using beamlqr::test::small_study;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

}  // namespace

TEST_CASE("Phi^-1 = M_m^-1 Phi^T M is a left inverse of the shapes", "[studies][eq44]") {
  const ModeNormalization normalization =
      GENERATE(ModeNormalization::MassNormalized, ModeNormalization::UnitMaximum);
  const BeamStudy study = small_study(NodalLoads{}, 6, normalization);
  const MatrixXd inverse = beamlqr::studies::modal_coordinate_map(study.modal, study.model.mass());
  const MatrixXd& shapes = study.modal.shapes;
  const auto n = static_cast<double>(shapes.rows());
  // Phi^T M Phi = M_m holds to the M-orthogonality of the computed shapes: the K-Cholesky
  // eigensolve keeps it to ~ n eps omega_i omega_j / omega_1^2 for modes i, j
  // (modal_model.hpp), largest for the top pair.
  const double ratio = study.modal.frequencies.maxCoeff() / study.modal.frequencies(0);
  const MatrixXd product = inverse * shapes;
  const double defect =
      (product - MatrixXd::Identity(shapes.cols(), shapes.cols())).cwiseAbs().maxCoeff();
  CAPTURE(normalization == ModeNormalization::MassNormalized, defect / kEpsilon, ratio);
  CHECK(defect <= n * kEpsilon * ratio * ratio);
  if (normalization == ModeNormalization::MassNormalized) {
    // No division at all: the map is exactly (M Phi)^T.
    const MatrixXd transpose = (study.model.mass() * shapes).transpose();
    CHECK(inverse == transpose);
  }
}

TEST_CASE("eq. 44 round trip: nodal gains times Phi give the modal gains", "[studies][eq44]") {
  const ModeNormalization normalization =
      GENERATE(ModeNormalization::MassNormalized, ModeNormalization::UnitMaximum);
  const ActuatorLayout scenario =
      GENERATE(ActuatorLayout{NodalLoads{}}, ActuatorLayout{PointForces{}});
  const BeamStudy study = small_study(scenario, 6, normalization);
  const auto& problem = study.problem;
  const beamlqr::control::CareResult lqr = beamlqr::test::lqr_of(study);
  const beamlqr::studies::NodalGains nodal =
      beamlqr::studies::nodal_gains(lqr.gain, study.modal, study.model.mass());
  CHECK(nodal.displacement.rows() == problem.B.cols());
  CHECK(nodal.displacement.cols() == study.model.free_dofs());
  const MatrixXd back = beamlqr::studies::modal_gain_from_nodal(nodal, study.modal);
  // F Phi^-1 Phi - F = F (Phi^-1 Phi - I): row sums of |F| times the left-inverse defect
  // bounded above, n eps (omega_max / omega_1)^2, plus the two products' rounding.
  const auto n = static_cast<double>(study.modal.shapes.rows());
  const double ratio = study.modal.frequencies.maxCoeff() / study.modal.frequencies(0);
  const Eigen::VectorXd row_sums = lqr.gain.cwiseAbs().rowwise().sum();
  const MatrixXd error = (back - lqr.gain).cwiseAbs();
  for (Eigen::Index i = 0; i < error.rows(); ++i) {
    CAPTURE(i, error.row(i).maxCoeff() / (kEpsilon * row_sums(i)));
    CHECK(error.row(i).maxCoeff() <= (n * ratio * ratio + 2 * n) * kEpsilon * row_sums(i));
  }
}

TEST_CASE("distributed gain blocks reassemble the nodal feedback", "[studies][eq44]") {
  const BeamStudy study = small_study(NodalLoads{}, 6, ModeNormalization::MassNormalized);
  const int dofs = static_cast<int>(study.model.free_dofs());
  const beamlqr::studies::NodalGains nodal{MatrixXd::Random(dofs, dofs),
                                           MatrixXd::Random(dofs, dofs)};
  const beamlqr::studies::DistributedGainBlocks blocks =
      beamlqr::studies::distributed_gain_blocks(nodal, study.model);
  // Clamped-clamped: the interior nodes 1..N_e - 1 carry both DOFs.
  REQUIRE(blocks.nodes.size() == 5);
  CHECK(blocks.nodes(0) == 1);
  CHECK(blocks.nodes(4) == 5);
  // A random nodal state (w_j, theta_j, their rates): u = -(F_1 q + F_2 q') computed from the
  // full matrices and from the blocks must agree entry by entry.
  const VectorXd w = VectorXd::Random(5), theta = VectorXd::Random(5);
  const VectorXd w_rate = VectorXd::Random(5), theta_rate = VectorXd::Random(5);
  VectorXd q(dofs), q_rate(dofs);
  for (int i = 0; i < 5; ++i) {
    const int node = blocks.nodes(i);
    q(study.model.free_index(2 * node)) = w(i);
    q(study.model.free_index(2 * node + 1)) = theta(i);
    q_rate(study.model.free_index(2 * node)) = w_rate(i);
    q_rate(study.model.free_index(2 * node + 1)) = theta_rate(i);
  }
  const VectorXd full = nodal.displacement * q + nodal.velocity * q_rate;
  const VectorXd force = blocks.f_1z * w + blocks.f_1theta * theta + blocks.f_2z * w_rate +
                         blocks.f_2theta * theta_rate;
  const VectorXd torque = blocks.tau_1z * w + blocks.tau_1theta * theta + blocks.tau_2z * w_rate +
                          blocks.tau_2theta * theta_rate;
  // Same products summed in a different order: 4 n eps of the absolute sums.
  const double tolerance = 4 * dofs * kEpsilon * 4 * dofs;
  for (int i = 0; i < 5; ++i) {
    const int node = blocks.nodes(i);
    CHECK(std::abs(force(i) - full(study.model.free_index(2 * node))) <= tolerance);
    CHECK(std::abs(torque(i) - full(study.model.free_index(2 * node + 1))) <= tolerance);
  }
  const beamlqr::studies::DeflectionGainProfiles profiles =
      beamlqr::studies::deflection_gain_profiles(nodal, study.model);
  // Profile row i is input i: free DOF 0 is w of node 1 (block row 0), free DOF 2 is w of
  // node 2 (block row 1).
  CHECK(profiles.displacement.row(0) == blocks.f_1z.row(0));
  CHECK(profiles.velocity.row(2) == blocks.f_2z.row(1));
  const VectorXd positions = beamlqr::studies::free_dof_node_positions(study.model);
  CHECK(positions(0) == 1.0);
  CHECK(positions(dofs - 1) == 5.0);
}

TEST_CASE("nodal gain functions reject non-conforming sizes", "[studies][eq44]") {
  const BeamStudy study = small_study(PointForces{}, 6, ModeNormalization::MassNormalized);
  const auto dofs = study.model.free_dofs();
  CHECK_THROWS_AS(
      beamlqr::studies::nodal_gains(MatrixXd::Zero(3, 5), study.modal, study.model.mass()),
      std::invalid_argument);
  const Eigen::SparseMatrix<double> wrong_mass(3, 3);
  CHECK_THROWS_AS(beamlqr::studies::modal_coordinate_map(study.modal, wrong_mass),
                  std::invalid_argument);
  const beamlqr::studies::NodalGains bad{MatrixXd::Zero(3, dofs), MatrixXd::Zero(3, dofs - 1)};
  CHECK_THROWS_AS(beamlqr::studies::modal_gain_from_nodal(bad, study.modal), std::invalid_argument);
  const beamlqr::studies::NodalGains point{MatrixXd::Zero(3, dofs), MatrixXd::Zero(3, dofs)};
  CHECK_THROWS_AS(beamlqr::studies::distributed_gain_blocks(point, study.model),
                  std::invalid_argument);
  CHECK_THROWS_AS(beamlqr::studies::deflection_gain_profiles(bad, study.model),
                  std::invalid_argument);
}
