// beamlqr kernel: the LQR feedback kernels of the normalised clamped-clamped beam for
// increasing truncation N_tr (seed paper Section 2, eqs. 26-30, Figure 2), the paper's and
// the exact ones, with their localization quantified.
//
// For each x0 the profiles xi -> K(x0, xi) of the paper's kernel (eq. 30), the exact velocity
// kernel K_v and the exact position kernel K_p are assembled from one mode table (grid x
// max N_tr) as matrix products, together with their regular parts K_reg = K - w_inf delta,
// and measured by analysis::measure_kernel_profile.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "beamlqr/analysis/kernel_profile_metrics.hpp"
#include "beamlqr/analytic/feedback_kernel.hpp"
#include "beamlqr/analytic/green_function.hpp"
#include "beamlqr/analytic/spectrum.hpp"
#include "beamlqr/core/error.hpp"
#include "beamlqr/io/atomic_output_directory.hpp"
#include "beamlqr/io/csv_table.hpp"
#include "beamlqr/io/number_format.hpp"
#include "cli_support.hpp"
#include "commands.hpp"

namespace beamlqr::cli {
namespace {

using analytic::CostWeighting;
using analytic::FeedbackKernel;

constexpr double kPi = 3.14159265358979323846;
constexpr double kMassRadius = 0.05;      // window of mass_fraction_005 and far_ratio_005
constexpr double kFarDistance = 0.25;     // second distance for the decay of K_reg
constexpr double kMaxTableEntries = 5e7;  // grid x max N_tr doubles (400 MB) at most
constexpr int kMaxNtr = 1'000'000;        // the modes are validated up to n = 10^6
const FeedbackKernel kKernels[] = {FeedbackKernel::Paper, FeedbackKernel::Velocity,
                                   FeedbackKernel::Position};

struct KernelOptions {
  std::string ntr = "5,10,20,40,80,160";
  std::string x0 = "0.1,0.25,0.5";
  int grid = 1001;
  std::string cost = "state";
  std::string out;
};

struct ValidatedOptions {
  std::vector<int> ntr;
  std::vector<double> x0;
  int grid = 0;
  CostWeighting cost = CostWeighting::State;
};

ValidatedOptions validate(const KernelOptions& options) {
  ValidatedOptions valid;
  valid.ntr = parse_positive_int_list(options.ntr, "kernel --ntr");
  for (const int ntr : valid.ntr)
    require(ntr <= kMaxNtr, "kernel --ntr: N_tr = " + std::to_string(ntr) +
                                " exceeds 10^6, the range in which the modes are validated");
  valid.x0 = parse_number_list(options.x0, "kernel --x0");
  for (const double x0 : valid.x0)
    require(x0 > 0.0 && x0 < 1.0,
            "kernel --x0: every x0 must lie in (0, 1), got " + io::format_double(x0));
  require(options.grid >= 3,
          "kernel --grid: need at least 3 grid points, got " + std::to_string(options.grid));
  valid.grid = options.grid;
  const int max_ntr = *std::max_element(valid.ntr.begin(), valid.ntr.end());
  require(static_cast<double>(valid.grid) * max_ntr <= kMaxTableEntries,
          "kernel: --grid x max --ntr = " + std::to_string(valid.grid) + " x " +
              std::to_string(max_ntr) + " exceeds the mode table limit of 5e7 entries");
  require(options.cost == "state" || options.cost == "energy",
          "kernel --cost: expected 'state' or 'energy', got '" + options.cost + "'");
  valid.cost = options.cost == "state" ? CostWeighting::State : CostWeighting::Energy;
  return valid;
}

// The uniform grid i / (grid - 1) with x0 inserted when it is not a node.
Eigen::VectorXd grid_with_point(int grid, double x0) {
  std::vector<double> points;
  for (int i = 0; i < grid; ++i) points.push_back(static_cast<double>(i) / (grid - 1));
  if (std::find(points.begin(), points.end(), x0) == points.end())
    points.insert(std::upper_bound(points.begin(), points.end(), x0), x0);
  return Eigen::Map<const Eigen::VectorXd>(points.data(), static_cast<Eigen::Index>(points.size()));
}

double max_abs_beyond(const Eigen::VectorXd& points, const Eigen::VectorXd& values, double x0,
                      double distance) {
  double largest = 0.0;
  for (Eigen::Index i = 0; i < points.size(); ++i)
    if (std::abs(points(i) - x0) > distance) largest = std::max(largest, std::abs(values(i)));
  return largest;
}

nlohmann::json metrics_json(const analysis::KernelProfileMetrics& m) {
  return {{"peak", m.peak},
          {"peak_offset", m.peak_offset},
          {"fwhm", m.fwhm},
          {"main_lobe_width", m.main_lobe_width},
          {"mass_fraction_005", m.mass_fraction},
          {"side_lobe_ratio", m.side_lobe_ratio},
          {"far_ratio_005", m.far_ratio}};
}

void run_kernel(const KernelOptions& options) {
  const ValidatedOptions valid = validate(options);
  const int max_ntr = *std::max_element(valid.ntr.begin(), valid.ntr.end());
  const char* cost_name = analytic::to_string(valid.cost);

  io::CsvTable metrics_table({"kernel",
                              "cost",
                              "ntr",
                              "x0",
                              "peak",
                              "peak_offset",
                              "fwhm",
                              "main_lobe_width",
                              "mass_fraction_005",
                              "side_lobe_ratio",
                              "far_ratio_005",
                              "delta_weight",
                              "regular_max",
                              "regular_max_beyond_005",
                              "regular_max_beyond_025",
                              "green_coefficient",
                              "regular_green_distance",
                              "green_scale",
                              "shortest_half_wavelength",
                              "grid_spacing"});
  io::CsvTable stdout_table(
      {"ntr", "x0", "peak_paper", "peak_velocity", "peak_position", "fwhm", "mass_fraction_005"});
  nlohmann::json kernels = nlohmann::json::array();
  std::vector<std::pair<std::string, std::string>> files;
  std::vector<std::string> profile_files;

  std::vector<analytic::ModalKernelWeights> weights;
  for (const FeedbackKernel kernel : kKernels)
    weights.push_back(analytic::feedback_kernel_weights(kernel, max_ntr, valid.cost));
  const double grid_spacing = 1.0 / (valid.grid - 1);

  for (const double x0 : valid.x0) {
    const Eigen::VectorXd points = grid_with_point(valid.grid, x0);
    const Eigen::Index centre =
        std::find(points.data(), points.data() + points.size(), x0) - points.data();
    const Eigen::MatrixXd table = analytic::clamped_clamped_mode_table(points, max_ntr);
    Eigen::VectorXd green(points.size());
    for (Eigen::Index i = 0; i < points.size(); ++i)
      green(i) = analytic::clamped_clamped_green_function(x0, points(i));

    std::vector<std::string> header{"xi"};
    std::vector<Eigen::VectorXd> columns{points};
    for (const int ntr : valid.ntr) {
      nlohmann::json entry{{"ntr", ntr}, {"x0", x0}};
      nlohmann::json by_kernel = nlohmann::json::object();
      std::vector<double> peaks;
      analysis::KernelProfileMetrics velocity_metrics;
      for (std::size_t k = 0; k < std::size(kKernels); ++k) {
        const FeedbackKernel kernel = kKernels[k];
        const std::string name = analytic::to_string(kernel);
        const Eigen::MatrixXd row = table.row(centre).head(ntr);
        const Eigen::VectorXd profile =
            analytic::modal_kernel_matrix(row, table.leftCols(ntr), weights[k].weights.head(ntr))
                .transpose();
        const Eigen::VectorXd regular =
            analytic::modal_kernel_matrix(row, table.leftCols(ntr),
                                          weights[k].regular_weights.head(ntr))
                .transpose();
        const analysis::KernelProfileMetrics m =
            analysis::measure_kernel_profile(points, profile, x0, kMassRadius);
        const double coefficient = weights[k].green_coefficient;
        const double green_distance = (regular - coefficient * green).cwiseAbs().maxCoeff();
        const double green_scale = std::abs(coefficient) * green.cwiseAbs().maxCoeff();
        const double regular_max = regular.cwiseAbs().maxCoeff();
        const double regular_005 = max_abs_beyond(points, regular, x0, kMassRadius);
        const double regular_025 = max_abs_beyond(points, regular, x0, kFarDistance);
        const double half_wavelength = kPi / analytic::clamped_clamped_root(ntr);
        metrics_table.add_row({name,
                               std::string(cost_name),
                               static_cast<double>(ntr),
                               x0,
                               m.peak,
                               m.peak_offset,
                               m.fwhm,
                               m.main_lobe_width,
                               m.mass_fraction,
                               m.side_lobe_ratio,
                               m.far_ratio,
                               weights[k].delta_weight,
                               regular_max,
                               regular_005,
                               regular_025,
                               coefficient,
                               green_distance,
                               green_scale,
                               half_wavelength,
                               grid_spacing});
        nlohmann::json details = metrics_json(m);
        details["delta_weight"] = weights[k].delta_weight;
        details["regular_max"] = regular_max;
        details["regular_max_beyond_005"] = regular_005;
        details["regular_max_beyond_025"] = regular_025;
        details["green_coefficient"] = coefficient;
        details["regular_green_distance"] = green_distance;
        by_kernel[name] = details;
        peaks.push_back(m.peak);
        if (kernel == FeedbackKernel::Velocity) velocity_metrics = m;
        header.push_back(name + "_N" + std::to_string(ntr));
        columns.push_back(profile);
        header.push_back(name + "_regular_N" + std::to_string(ntr));
        columns.push_back(regular);
      }
      entry["peak_paper"] = peaks[0];
      entry["peak_velocity"] = peaks[1];
      entry["peak_position"] = peaks[2];
      entry["fwhm"] = velocity_metrics.fwhm;
      entry["mass_fraction_005"] = velocity_metrics.mass_fraction;
      entry["side_lobe_ratio"] = velocity_metrics.side_lobe_ratio;
      entry["far_ratio_005"] = velocity_metrics.far_ratio;
      entry["position_green_distance"] = by_kernel["position"]["regular_green_distance"];
      entry["metrics"] = by_kernel;
      kernels.push_back(entry);
      stdout_table.add_row({static_cast<double>(ntr), x0, peaks[0], peaks[1], peaks[2],
                            velocity_metrics.fwhm, velocity_metrics.mass_fraction});
    }
    header.push_back("green");
    columns.push_back(green);
    io::CsvTable profiles(header);
    for (Eigen::Index i = 0; i < points.size(); ++i) {
      std::vector<io::CsvCell> cells;
      for (const Eigen::VectorXd& column : columns) cells.emplace_back(column(i));
      profiles.add_row(std::move(cells));
    }
    const std::string file = "profiles_x0_" + io::format_double(x0) + ".csv";
    files.emplace_back(file, profiles.to_string());
    profile_files.push_back(file);
  }

  io::AtomicOutputDirectory out(options.out);
  for (const auto& [name, contents] : files) out.write(name, contents);
  out.write("metrics.csv", metrics_table.to_string());
  write_summary(
      out,
      {{"study", "kernel"},
       {"units", "normalised beam: unit length, EI = rho A = 1; kernels per unit length squared"},
       {"cost", cost_name},
       {"grid", valid.grid},
       {"ntr", valid.ntr},
       {"x0", valid.x0},
       {"mass_radius", kMassRadius},
       {"beta_inf", 1.0},
       {"definitions",
        {{"fwhm", "of the exact velocity kernel K_v; every kernel's in metrics"},
         {"mass_fraction_005", "of K_v: int_{|xi-x0|<=0.05} |K| / int_0^1 |K|"},
         {"regular_green_distance",
          "max_xi |K_reg(x0, xi) - green_coefficient G(x0, xi)|; for position with state "
          "cost this is |K_p - G/2|"}}},
       {"profile_files", profile_files},
       {"kernels", kernels}});
  out.commit();
  std::cout << stdout_table.to_string();
}

}  // namespace

void add_kernel_command(CLI::App& app) {
  auto options = std::make_shared<KernelOptions>();
  CLI::App* sub = app.add_subcommand(
      "kernel",
      "LQR feedback kernels K(x0, xi) of the normalised beam for increasing N_tr (paper eq. 30, "
      "Figure 2) and the exact velocity and position kernels, with localization metrics");
  sub->add_option("--ntr", options->ntr, "comma-separated truncation orders N_tr >= 1")
      ->capture_default_str();
  sub->add_option("--x0", options->x0, "comma-separated points x0 in (0, 1) (p/q allowed)")
      ->capture_default_str();
  sub->add_option("--grid", options->grid, "number of uniform grid points on [0, 1], >= 3")
      ->capture_default_str();
  sub->add_option("--cost", options->cost,
                  "state: int |w|^2 + |w_t|^2 + |u|^2 (paper); energy: int |w_xx|^2 + |w_t|^2 + "
                  "|u|^2")
      ->capture_default_str();
  sub->add_option("--out", options->out,
                  "write profiles_x0_*.csv, metrics.csv and summary.json into this folder")
      ->required();
  sub->callback([options] { run_kernel(*options); });
}

}  // namespace beamlqr::cli
