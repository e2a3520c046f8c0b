#include "dissel/io/captive_table.h"

#include <cmath>
#include <set>

#include "dissel/core/error.h"
#include "dissel/io/text.h"

namespace dissel {

CaptiveTable read_captive_table(const std::string& path, double rudder_limit_deg,
                                double length_pp_m, const std::string& widen_hint) {
  CaptiveTable out;
  out.csv = read_csv(path);
  const CsvTable& t = out.csv;
  const int run_col = t.column("run"), beta_col = t.column("beta_deg"),
            delta_col = t.column("delta_deg"), heel_col = t.column("heel_deg"),
            speed_col = t.column("speed_kn");
  const int yaw_col = t.has_column("yaw_rate_deg_s") ? t.column("yaw_rate_deg_s") : -1;
  if (t.rows.empty()) throw InputError(path, "", "at least one captive run", "no rows");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const CsvTable::Row& row = t.rows[i];
    const std::string where = "line " + std::to_string(row.line) + ", column ";
    auto fail = [&](int col, const std::string& expected, double found) {
      throw InputError(path, where + t.columns[std::size_t(col)], expected, format_number(found));
    };
    CaptiveRow c;
    c.index = i;
    c.line = row.line;
    c.run = row.cells[std::size_t(run_col)];
    if (c.run.empty()) throw InputError(path, where + "run", "a run name", "an empty cell");
    if (!seen.insert(c.run).second)
      throw InputError(path, where + "run", "each run once", "run \"" + c.run + "\" again");
    c.beta_deg = t.number(i, beta_col);
    c.delta_deg = t.number(i, delta_col);
    c.heel_deg = t.number(i, heel_col);
    c.speed_kn = t.number(i, speed_col);
    if (!(c.speed_kn > 0.0)) fail(speed_col, "a positive towing speed in kn", c.speed_kn);
    if (!(std::abs(c.beta_deg) < 90.0))
      fail(beta_col, "a drift angle with |beta| < 90 deg", c.beta_deg);
    if (!(std::abs(c.delta_deg) <= rudder_limit_deg + 1e-9))
      fail(delta_col,
           "a rudder angle with |delta| <= " + format_number(rudder_limit_deg) +
               " deg (the rudder's stop; " + widen_hint + " tests beyond it)",
           c.delta_deg);
    // The heel is set by the rig; 60 deg is past deck-edge immersion of any ship we model.
    if (!(std::abs(c.heel_deg) < 60.0)) fail(heel_col, "a heel with |heel| < 60 deg", c.heel_deg);
    if (yaw_col >= 0) {
      if (const auto r = t.optional_number(i, yaw_col)) c.yaw_rate_deg_s = *r;
      // r' = r L / V: beyond 2 the turning centre lies within half a length of G, where
      // no rotating arm runs and the strip and blade models do not hold.
      const double v = c.speed_kn * 1852.0 / 3600.0;
      const double r_nd = std::abs(c.yaw_rate_deg_s) * M_PI / 180.0 * length_pp_m / v;
      if (!(r_nd <= 2.0))
        fail(yaw_col,
             "a yaw rate with |r| L / V <= 2 (here |r| <= " +
                 format_number(2.0 * v / length_pp_m * 180.0 / M_PI) + " deg/s)",
             c.yaw_rate_deg_s);
    }
    out.rows.push_back(std::move(c));
  }
  return out;
}

}  // namespace dissel
