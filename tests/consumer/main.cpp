// The paper's 50-element point-actuator LQR (Sec. 3.4.2) and the collocated controller
// that inherits its gains (Sec. 3.4.3), from research code linking the installed beamlqr.
#include <beamlqr/beamlqr.hpp>
#include <iostream>

int main() {
  namespace st = beamlqr::studies;
  // Table 1 beam, 50 elements, all modes; forces at L/3, L/2, 2L/3; Q, R of eq. 45.
  const st::BeamStudy study = st::make_beam_study(st::paper_study_options(st::PointForces{}));
  const st::LqrProblem& p = study.problem;
  const beamlqr::control::CareResult lqr = beamlqr::control::lqr(p.A, p.B, p.Q, p.R);
  const st::NodalGains nodal = st::nodal_gains(lqr.gain, study.modal, study.model.mass());
  const Eigen::VectorXd g = st::inherited_collocated_gains(nodal.velocity, study.nodal_input);
  std::cout << "CARE relative residual " << lqr.relative_residual << "\n"
            << "J_LQR = " << p.x0.dot(lqr.P * p.x0) << "\n"
            << "collocated gains (N s/m): " << g.transpose() << "\n";
  return lqr.relative_residual < 1e-14 && (g.array() > 0).all() ? 0 : 1;
}
