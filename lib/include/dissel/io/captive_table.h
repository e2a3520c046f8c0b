// A table of captive (towed) test conditions in the format of ../shared/data/5514_captive.csv
// (docs/captive.md): one row per run, in the file's units and signs. Read and checked here
// once, for `dissel captive`, `dissel report` and the calibration's captive data sets; the
// conversion to dissel's frame is dissel/manoeuvres/captive_signs.h.
#pragma once

#include <string>
#include <vector>

#include "dissel/io/csv.h"

namespace dissel {

struct CaptiveRow {
  std::size_t index = 0;  // row index in CaptiveTable::csv, for the caller's own columns
  int line = 0;           // 1-based line in the file
  std::string run;
  double beta_deg = 0, delta_deg = 0, heel_deg = 0, speed_kn = 0;
  // Optional column yaw_rate_deg_s (positive bow to port, as the file's yaw moment; an empty
  // cell or no column: 0, a straight tow). Non-zero: a circular-motion test.
  double yaw_rate_deg_s = 0;
};

struct CaptiveTable {
  CsvTable csv;
  std::vector<CaptiveRow> rows;
};

// Reads and checks the rows: InputError naming the file, the line and the column for a
// missing column, a non-finite cell, an empty or repeated run name, a speed <= 0,
// |beta| >= 90 deg (astern is outside the models), |delta| above `rudder_limit_deg`
// (`widen_hint` names what widens it, for the message), |heel| >= 60 deg, a yaw rate that
// would put the centre of the circle inside the ship (|r| L / V > 2), or no rows at all.
// `length_pp_m` is the ship's, for that last check.
CaptiveTable read_captive_table(const std::string& path, double rudder_limit_deg,
                                double length_pp_m, const std::string& widen_hint);

}  // namespace dissel
