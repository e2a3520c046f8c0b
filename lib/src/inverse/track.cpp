#include "dissel/inverse/track.h"

#include <algorithm>
#include <cmath>

#include "dissel/core/error.h"
#include "dissel/core/frames.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/csv.h"
#include "dissel/io/text.h"

namespace dissel {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string where(const Track& t, std::size_t i, const char* column) {
  const std::string line = (i < t.line.size() && t.line[i] > 0) ? "line " + std::to_string(t.line[i])
                                                                : "fix " + std::to_string(i);
  return line + ", column " + column;
}

// Appends a heading [deg] to `heading_rad`, unwrapped: the heading is continuous, a file
// may wrap it into (-180, 180].
void push_unwrapped(std::vector<double>& heading_rad, double heading_deg) {
  const double h = heading_deg * kPi / 180.0;
  heading_rad.push_back(heading_rad.empty() ? h : nearest_turn(h, heading_rad.back()));
}

}  // namespace

Track make_track(std::vector<double> time_s, std::vector<double> x_m, std::vector<double> y_m,
                 const std::vector<double>& heading_deg, std::vector<double> speed_m_s, const std::string& source) {
  Track t;
  t.source = source;
  t.time_s = std::move(time_s);
  t.x_m = std::move(x_m);
  t.y_m = std::move(y_m);
  for (double h : heading_deg) push_unwrapped(t.heading_rad, h);
  t.speed_m_s = std::move(speed_m_s);
  check_track(t);
  return t;
}

void check_track(const Track& t) {
  const std::size_t n = t.time_s.size();
  if (t.x_m.size() != n || t.y_m.size() != n || (t.has_heading() && t.heading_rad.size() != n) ||
      (t.has_speed() && t.speed_m_s.size() != n))
    throw InputError(t.source, "", "columns of equal length", "columns of different lengths");
  if (n < kMinTrackFixes)
    throw InputError(t.source, "", "at least " + std::to_string(kMinTrackFixes) + " fixes",
                     std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t.time_s[i])) throw InputError(t.source, where(t, i, "time_s"), "a finite number", format_number(t.time_s[i]));
    if (!std::isfinite(t.x_m[i])) throw InputError(t.source, where(t, i, "x_m"), "a finite number", format_number(t.x_m[i]));
    if (!std::isfinite(t.y_m[i])) throw InputError(t.source, where(t, i, "y_m"), "a finite number", format_number(t.y_m[i]));
    if (t.has_heading() && !std::isfinite(t.heading_rad[i]))
      throw InputError(t.source, where(t, i, "heading_deg"), "a finite number", format_number(t.heading_rad[i]));
    if (t.has_speed() && !(std::isfinite(t.speed_m_s[i]) && t.speed_m_s[i] >= 0.0))
      throw InputError(t.source, where(t, i, "speed_m_s"), "a finite speed >= 0", format_number(t.speed_m_s[i]));
    if (i > 0 && !(t.time_s[i] > t.time_s[i - 1]))
      throw InputError(t.source, where(t, i, "time_s"),
                       "times strictly increasing (after " + format_number(t.time_s[i - 1]) + " s)",
                       format_number(t.time_s[i]) + " s");
  }
}

Track parse_track_csv(const std::string& text, const std::string& source) {
  const CsvTable table = parse_csv(text, source);
  Track t;
  t.source = source;
  const int ct = table.column("time_s"), cx = table.column("x_m"), cy = table.column("y_m");
  const int ch = table.has_column("heading_deg") ? table.column("heading_deg") : -1;
  const int cs = table.has_column("speed_m_s") ? table.column("speed_m_s") : -1;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    t.time_s.push_back(table.number(i, ct));
    t.x_m.push_back(table.number(i, cx));
    t.y_m.push_back(table.number(i, cy));
    if (ch >= 0) push_unwrapped(t.heading_rad, table.number(i, ch));
    if (cs >= 0) t.speed_m_s.push_back(table.number(i, cs));
    t.line.push_back(table.rows[i].line);
  }
  check_track(t);
  return t;
}

Track read_track_csv(const std::string& path) { return parse_track_csv(read_file(path), path); }

double estimate_position_noise(const Track& t) {
  std::vector<double> d;
  for (std::size_t i = 3; i < t.size(); ++i) {
    // Only where the rate is locally uniform, so that the third difference of a smooth
    // path stays small next to the noise.
    const double h0 = t.time_s[i - 2] - t.time_s[i - 3], h1 = t.time_s[i - 1] - t.time_s[i - 2],
                 h2 = t.time_s[i] - t.time_s[i - 1];
    if (std::abs(h1 - h0) > 1e-6 * h0 || std::abs(h2 - h0) > 1e-6 * h0) continue;
    for (const auto* v : {&t.x_m, &t.y_m}) {
      const auto& a = *v;
      d.push_back(a[i] - 3 * a[i - 1] + 3 * a[i - 2] - a[i - 3]);
    }
  }
  if (d.size() < 8) return 0.0;
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  const double m = median(d);
  for (double& x : d) x = std::abs(x - m);
  return 1.4826 * median(d) / std::sqrt(20.0);
}

}  // namespace dissel
