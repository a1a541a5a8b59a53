#pragma once
/// @file
/// What a study run needs, estimated from its spec before anything is allocated or computed:
/// its peak memory and its time, one struct for every study. Each is a count of the run's
/// dominant work (dense matrices of the Riccati equation, products per response sample, steps
/// of the explicit cross-check) times a rate fitted on the reference machine (one core, x86-64
/// with AVX2, OpenBLAS); scripts/check-estimates prints the estimates beside measured runs.
/// @code
///   beamlqr::studies::LqrStudySpec spec;
///   const beamlqr::studies::StudyEstimate need = beamlqr::studies::estimate(spec);
///   if (need.bytes > budget) ...  // refuse before run_lqr_study(spec)
/// @endcode

#include "beamlqr/studies/locality_study.hpp"
#include "beamlqr/studies/lqr_study.hpp"

namespace beamlqr::studies {

/// A run's estimated peak memory and time.
struct StudyEstimate {
  double bytes = 0.0;  ///< peak memory of the run's largest allocations, bytes (an upper estimate)
  double seconds = 0.0;  ///< time on one core of the reference machine, s
};

/// The dense LQR study of the finite element beam (lqr_study.hpp), n = 4 (N_e + 1) states at
/// most: memory of 12 dense matrices of order 2n (the Hamiltonian, its Schur form, basis,
/// reordering and refinement workspaces) and the closed, open and saturated responses (2n + N_e
/// + 1 doubles per sample each); time of ~n^3 flops for the Riccati equation, banded gains and
/// responses (x 1.4 for point forces' gain profiles, x 2.2 for the collocated controller's
/// scale sweep), n^2 per response sample, n^2 per step of the GSL rk8pd cross-check (steps ~
/// periods of the highest mode in the window), and for a finite saturation limit the rk8pd
/// integration over the horizon (~N_e^4 per second of simulated time).
[[nodiscard]] StudyEstimate estimate(const LqrStudySpec& spec);

/// The locality sweep (locality_study.hpp): memory of the dense LQR of its largest mesh (the
/// runs come one after another, only their rows are kept); time of every case x mesh run, each
/// its Riccati equation and the three Lyapunov solves of each band, and the responses of the
/// LQR and of u = -c w_t counted as one more band (~n^3 flops per solve).
[[nodiscard]] StudyEstimate estimate(const LocalityStudySpec& spec);

/// Peak memory of a dense LQR of the finite element beam on `elements` elements, bytes: 12
/// dense matrices of order 2n, n = 4 (N_e + 1) states at most.
[[nodiscard]] double dense_lqr_bytes(double elements);

/// Time of `solves` dense Riccati or Lyapunov solves on 4 N_e states (~n^3 flops each), s.
[[nodiscard]] double dense_lqr_solves_seconds(double elements, double solves);

/// The highest natural frequency of the Hermite mesh of `parameters`, rad/s, from above:
/// omega_max = sqrt(2520) sqrt(EI / rho A) / h^2, the limit of the clamped-clamped mesh's
/// highest frequency as N_e grows (approached from below; the single element's own bound,
/// sqrt(8400), is 1.8 times larger).
[[nodiscard]] double highest_mode_frequency(const fem::BeamParameters& parameters);

}  // namespace beamlqr::studies
