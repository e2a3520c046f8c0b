// A finished run's time series as CSV text (the file `dissel turning|zigzag|simulate --out`
// and `dissel report` write as timeseries.csv), and the number format of every CSV the
// toolkit writes.
#pragma once

#include <string>

#include "dissel/dynamics/simulation.h"

namespace dissel {

// A number for CSV output, 9 significant digits (enough to round-trip a float-accurate value).
std::string csv_number(double v);

// The time series as CSV text: the kinematics, then the forces in kN and kN m. Throws
// std::runtime_error on a non-finite value (a completed run has none).
std::string timeseries_csv(const SimulationModel& model, const SimulationResult& r);

}  // namespace dissel
