#include "dissel/manoeuvres/captive_cases.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dissel/core/error.h"
#include "dissel/io/captive_table.h"
#include "dissel/core/units.h"

namespace dissel {
namespace {

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

double captive_rudder_limit_deg(const Ship& ship, const std::optional<double>& max_rudder_deg,
                                const std::string& source, const std::string& location) {
  if (max_rudder_deg) {
    if (!(*max_rudder_deg > 0.0 && *max_rudder_deg < 90.0))
      throw InputError(source, location, "an angle in (0, 90) deg", number_text(*max_rudder_deg));
    return *max_rudder_deg;
  }
  double limit = 0.0;  // no rudder: only delta = 0 means anything
  for (std::size_t i = 0; i < ship.rudders.size(); ++i)
    limit = i == 0 ? ship.rudders[i].max_angle_rad : std::min(limit, ship.rudders[i].max_angle_rad);
  return limit / kDeg;
}

std::vector<CaptiveCase> read_captive_cases(const std::string& path, double rudder_limit_deg,
                                            double length_pp_m, const std::string& widen_hint) {
  const CaptiveTable table = read_captive_table(path, rudder_limit_deg, length_pp_m, widen_hint);
  std::array<std::optional<int>, kCaptiveComponents.size()> measured_col;
  for (std::size_t k = 0; k < kCaptiveComponents.size(); ++k)
    if (table.csv.has_column(kCaptiveComponents[k].column))
      measured_col[k] = table.csv.column(kCaptiveComponents[k].column);
  std::vector<CaptiveCase> cases;
  for (const CaptiveRow& row : table.rows) {
    CaptiveCase c{row, {}};
    for (std::size_t k = 0; k < kCaptiveComponents.size(); ++k)
      if (measured_col[k]) c.measured[k] = table.csv.optional_number(row.index, *measured_col[k]);
    cases.push_back(std::move(c));
  }
  return cases;
}

std::optional<double> captive_error_pct(const std::optional<double>& measured, double computed) {
  if (!measured || *measured == 0.0) return std::nullopt;
  return (*measured - computed) / *measured * 100.0;
}

}  // namespace dissel
