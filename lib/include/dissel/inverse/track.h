// A measured or planned track for the inverse (issue 5): fixes of the centre of gravity in
// the earth frame, the same frame and signs that `dissel simulate` writes (docs/frames.md),
// with the heading and the speed over ground when they are known. Reading checks every
// field: times strictly increasing, every number finite, enough fixes to fit.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace dissel {

struct Track {
  std::string source;                 // the file (or a description) for messages
  std::vector<double> time_s, x_m, y_m;
  std::vector<double> heading_rad;    // empty unless the file has heading_deg (unwrapped)
  std::vector<double> speed_m_s;      // empty unless the file has speed_m_s
  std::vector<int> line;              // source line of each fix (0 when built in code)

  std::size_t size() const { return time_s.size(); }
  bool has_heading() const { return !heading_rad.empty(); }
  bool has_speed() const { return !speed_m_s.empty(); }
};

// The fewest fixes the inverse accepts.
inline constexpr std::size_t kMinTrackFixes = 10;

// Reads a track CSV with columns time_s, x_m, y_m and optionally heading_deg, speed_m_s
// (other columns are ignored). Throws InputError naming the file and the line for a
// missing column, a non-finite number, times that do not increase strictly, a negative
// speed, or fewer than kMinTrackFixes fixes.
Track read_track_csv(const std::string& path);
Track parse_track_csv(const std::string& text, const std::string& source);

// Checks a track built in code the same way as the reader does (InputError on failure).
void check_track(const Track& track);

// A track from columns, as the Python module takes it: the heading in degrees (unwrapped as
// the reader does; empty: none), the speed over ground (empty: none). Checked as the reader
// checks a file; a message names the fix ("fix 3, column x_m").
Track make_track(std::vector<double> time_s, std::vector<double> x_m, std::vector<double> y_m,
                 const std::vector<double>& heading_deg, std::vector<double> speed_m_s, const std::string& source);

// The position noise (standard deviation per axis, m) estimated from the track itself: the
// third differences of a smooth track at a steady rate are dominated by white noise, whose
// third difference has variance 20 sigma^2; a median absolute deviation keeps outliers out.
double estimate_position_noise(const Track& track);

}  // namespace dissel
