// beamlqr lqr: the optimal LQR of the finite element beam (seed paper Section 3.4, eqs.
// 41-42) for an actuator scenario: the stabilizing Riccati solution, its diagnostics and the
// optimal cost J = x0^T P x0 from the paper's initial condition (first 15 modal
// displacements 1e-5). The problem set-up is studies::make_lqr_problem, shared with the
// tests and the Riccati benchmark.
#include <chrono>
#include <iostream>
#include <memory>
#include <string>

#include "beamlqr/control/care.hpp"
#include "beamlqr/control/lqr.hpp"
#include "beamlqr/io/atomic_output_directory.hpp"
#include "beamlqr/studies/lqr_scenario.hpp"
#include "cli_support.hpp"
#include "commands.hpp"

namespace beamlqr::cli {
namespace {

// Dense O(n^3) in the 4 N_e states: 400 elements take tens of seconds.
constexpr int kMaxElements = 400;

struct LqrOptions {
  std::string scenario = "distributed";
  int elements = 50;
  std::string method = "schur";
  std::string out;
};

control::CareMethod parse_method(const std::string& text) {
  if (text == "schur") return control::CareMethod::Schur;
  if (text == "sign-function") return control::CareMethod::SignFunction;
  throw std::invalid_argument("lqr: unknown --method '" + text +
                              "' (expected 'schur' or 'sign-function')");
}

void run_lqr(const LqrOptions& options) {
  const studies::LqrScenario scenario = studies::parse_lqr_scenario(options.scenario);
  control::CareOptions care_options;
  care_options.method = parse_method(options.method);
  fem::BeamParameters parameters;
  parameters.elements = options.elements;
  io::AtomicOutputDirectory out(options.out);
  const studies::LqrProblem problem = studies::make_lqr_problem(scenario, parameters);
  const auto start = std::chrono::steady_clock::now();
  const control::CareResult result =
      control::lqr(problem.A, problem.B, problem.Q, problem.R, care_options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double J = problem.x0.dot(result.P * problem.x0);
  write_summary(out, {{"study", "lqr"},
                      {"scenario", studies::to_string(scenario)},
                      {"elements", options.elements},
                      {"states", problem.A.rows()},
                      {"inputs", problem.B.cols()},
                      {"J", J},
                      {"closed_loop_max_real", result.closed_loop_poles.real().maxCoeff()},
                      {"are",
                       {{"relative_residual", result.relative_residual},
                        {"seconds", seconds},
                        {"method", control::to_string(result.method)},
                        {"iterations", result.iterations},
                        {"newton_steps", result.refinement_steps},
                        {"condition_estimate", result.condition_estimate},
                        {"forward_error_estimate", result.forward_error_estimate},
                        {"symmetry_defect", result.symmetry_defect},
                        {"info", to_string(result.info)}}}});
  out.commit();
  std::cout << studies::to_string(scenario) << ", " << options.elements << " elements: J = " << J
            << "; " << result.report() << "\n";
}

}  // namespace

void add_lqr_command(CLI::App& app) {
  auto options = std::make_shared<LqrOptions>();
  CLI::App* sub = app.add_subcommand(
      "lqr", "Optimal LQR of the finite element beam (paper Section 3.4): J and CARE diagnostics");
  sub->add_option("--scenario", options->scenario, "actuators and weights: distributed | point")
      ->capture_default_str();
  sub->add_option("--elements", options->elements, "finite elements N_e")
      ->capture_default_str()
      ->check(CLI::Range(3, kMaxElements));
  sub->add_option("--method", options->method, "CARE method: schur | sign-function")
      ->capture_default_str();
  sub->add_option("--out", options->out, "write summary.json into this folder")->required();
  sub->callback([options] { run_lqr(*options); });
}

}  // namespace beamlqr::cli
