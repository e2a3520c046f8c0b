// A local polynomial (LOESS-type) fit of a sampled signal: the value and its first two time
// derivatives at one sample from a weighted least-squares cubic over a window around it.
// Used to take a state (position, heading, velocities) from a measured, noisy track: by the
// inverse's quasi-steady method, and by the calibration's time-series segments.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace dissel {

// Derivatives 0..2 at t[i] of a weighted polynomial of `degree` (1..3) fitted to v over the
// samples with |t - t[i]| <= half_window_s, with tricube weights (1 - (|dt|/span)^3)^3. Where
// the window holds fewer than degree + 3 samples it widens on the side that has them (at the
// ends of the record the fit is one-sided). t strictly increasing, t and v of one length.
Eigen::Vector3d local_fit(const std::vector<double>& t, const std::vector<double>& v, std::size_t i,
                          double half_window_s, int degree = 3);

}  // namespace dissel
