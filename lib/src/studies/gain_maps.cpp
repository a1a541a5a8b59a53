#include "beamlqr/studies/gain_maps.hpp"

#include <limits>
#include <utility>

#include "beamlqr/core/error.hpp"
#include "beamlqr/core/overloaded.hpp"

namespace beamlqr::studies {

LocalitySummary summarize_locality(std::string name, const analysis::GainLocality& locality,
                                   double node_spacing_m) {
  LocalitySummary summary;
  summary.name = std::move(name);
  summary.decay_rate_per_m = std::numeric_limits<double>::quiet_NaN();
  try {
    summary.decay = locality.fit_decay();
    summary.decay_rate_per_m = summary.decay->rate / node_spacing_m;
  } catch (const NumericalError&) {
    // fewer than two distance bins above the noise floor: no decay to fit
  }
  summary.band_fractions = locality.band_fractions();
  summary.bandwidth_99_nodes = locality.bandwidth(0.99);
  summary.bandwidth_99_m = summary.bandwidth_99_nodes * node_spacing_m;
  summary.distance_profile = locality.distance_profile();
  return summary;
}

namespace {

// One input per free DOF (nodal loads, a control field): the eight square gain blocks.
GainMaps block_maps(const BeamStudy& study, const NodalGains& nodal, double spacing) {
  GainMaps maps;
  const DistributedGainBlocks& blocks =
      maps.blocks.emplace(distributed_gain_blocks(nodal, study.model));
  const Eigen::VectorXd positions = blocks.nodes.cast<double>();
  for (const auto& [name, block] : blocks.named()) {
    maps.locality.push_back(
        summarize_locality(name, analysis::GainLocality(*block, positions, positions), spacing));
  }
  return maps;
}

// Point forces: the deflection gain profiles of each force along the beam.
GainMaps profile_maps(const BeamStudy& study, const NodalGains& nodal, double spacing) {
  GainMaps maps;
  const DeflectionGainProfiles& profiles =
      maps.profiles.emplace(deflection_gain_profiles(nodal, study.model));
  const Eigen::VectorXd rows = input_node_positions(study);
  const Eigen::VectorXd columns = profiles.nodes.cast<double>();
  maps.locality.push_back(summarize_locality(
      "f_1z", analysis::GainLocality(profiles.displacement, rows, columns), spacing));
  maps.locality.push_back(summarize_locality(
      "f_2z", analysis::GainLocality(profiles.velocity, rows, columns), spacing));
  return maps;
}

}  // namespace

GainMaps gain_maps(const BeamStudy& study, const NodalGains& nodal) {
  const double spacing = study.model.parameters().element_length();
  return std::visit(
      Overloaded{[&](const NodalLoads&) { return block_maps(study, nodal, spacing); },
                 [&](const ControlField&) { return block_maps(study, nodal, spacing); },
                 [&](const PointForces&) { return profile_maps(study, nodal, spacing); }},
      study.layout);
}

}  // namespace beamlqr::studies
