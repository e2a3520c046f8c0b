// What `dissel captive` and `dissel report` share about a captive-test table in the format of
// ../shared/data/5514_captive.csv: its four components, the reading and checking of its rows
// (file units and signs; the conversion is dissel/manoeuvres/captive_signs.h), the rudder
// limit the rows may ask for, and E% = (D - S) / D x 100.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dissel/core/ship.h"
#include "dissel/io/captive_table.h"

namespace dissel {

// The four components the captive data give, in the order of the file's columns.
struct CaptiveComponent {
  const char* name;      // in the text table
  const char* column;    // computed value, and the measured value in the input file
  const char* measured;  // measured value in the output
  const char* error;     // E% in the output
};
inline constexpr std::array<CaptiveComponent, 4> kCaptiveComponents = {{
    {"surge", "surge_kN", "surge_measured_kN", "surge_error_pct"},
    {"sway", "sway_kN", "sway_measured_kN", "sway_error_pct"},
    {"yaw", "yaw_kNm", "yaw_measured_kNm", "yaw_error_pct"},
    {"roll", "roll_kNm", "roll_measured_kNm", "roll_error_pct"},
}};
using CaptiveComponents = std::array<double, kCaptiveComponents.size()>;
using MaybeCaptiveComponents = std::array<std::optional<double>, kCaptiveComponents.size()>;

// One row of the cases file, in the file's units and signs (dissel/io/captive_table.h), with
// the measured components: empty where the file has no such column or an empty cell.
struct CaptiveCase : CaptiveRow {
  MaybeCaptiveComponents measured;
};

// The rudder angle [deg] the cases may ask for: `max_rudder_deg` when given (InputError at
// `source`, `location` unless in (0, 90) deg), else the tightest stop of the ship's rudders
// (they all take the same prescribed angle).
double captive_rudder_limit_deg(const Ship& ship, const std::optional<double>& max_rudder_deg,
                                const std::string& source, const std::string& location);

// Reads and checks the rows with dissel::read_captive_table (docs/captive.md), and the
// measured components where the file has their columns. `widen_hint` names the option that
// widens the rudder limit, for the message.
std::vector<CaptiveCase> read_captive_cases(const std::string& path, double rudder_limit_deg,
                                            double length_pp_m,
                                            const std::string& widen_hint = "--max-rudder-deg");

// E% = (D - S) / D x 100 with D the measurement: undefined for a missing or zero measurement.
std::optional<double> captive_error_pct(const std::optional<double>& measured, double computed);

}  // namespace dissel
