#include "dissel/report/plots.h"

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <cmath>
#include <iomanip>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "dissel/core/interpolation.h"
#include "dissel/io/atomic_file.h"

namespace dissel::report {
namespace {

namespace fs = std::filesystem;

// Text safe inside a single-quoted gnuplot string (no enhanced-text markup: noenhanced).
std::string gp_text(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out;
}

std::string header(const fs::path& out, int w, int h) {
  std::ostringstream s;
  s << "set terminal pngcairo size " << w << "," << h << " font 'DejaVu Sans,11' noenhanced\n"
    << "set output '" << gp_text(out.string()) << "'\n"
    << "set grid lc rgb '#dddddd'\nset key top left box opaque\n";
  return s.str();
}

void block(std::ostringstream& s, const std::string& name, const std::vector<std::vector<double>>& columns) {
  s << "$" << name << " << EOD\n" << std::setprecision(9);
  const std::size_t n = columns.empty() ? 0 : columns.front().size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t c = 0; c < columns.size(); ++c) s << (c ? " " : "") << columns[c][i];
    s << "\n";
  }
  s << "EOD\n";
}

// A track plot to scale (equal axes) unless the track is more than kMaxAspect times longer one
// way than the other (a zigzag: 2300 m by 170 m), where equal axes would squeeze it into a
// strip with unreadable ticks; then the axes fill the panel and the title says they are not
// to scale. Returns the gnuplot size command and whether the axes are to scale.
std::pair<std::string, bool> track_aspect(const std::vector<double>& x, const std::vector<double>& y) {
  constexpr double kMaxAspect = 4.0;
  if (x.empty() || y.empty()) return {"set size ratio -1\n", true};
  const auto [x0, x1] = std::minmax_element(x.begin(), x.end());
  const auto [y0, y1] = std::minmax_element(y.begin(), y.end());
  const double dx = *x1 - *x0, dy = *y1 - *y0;
  const double lo = std::min(dx, dy), hi = std::max(dx, dy);
  if (hi <= kMaxAspect * lo) return {"set size ratio -1\n", true};
  return {"set size noratio\n", false};
}

}  // namespace

void require_gnuplot() {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    throw std::runtime_error("gnuplot not found: dissel report draws its plots with gnuplot (Debian package "
                             "gnuplot-nox; scripts/install-deps.sh installs it)");
  if (std::system("echo 'set terminal' | gnuplot 2>&1 | grep -q pngcairo") != 0)
    throw std::runtime_error("gnuplot has no pngcairo terminal: install Debian's gnuplot-nox");
}

std::string gnuplot_version() {
  FILE* p = ::popen("gnuplot --version 2>/dev/null", "r");
  if (!p) return "";
  char buf[256] = {0};
  std::string v;
  if (std::fgets(buf, sizeof buf, p)) v = buf;
  ::pclose(p);
  while (!v.empty() && (v.back() == '\n' || v.back() == '\r')) v.pop_back();
  return v;
}

void run_gnuplot(const std::string& script, const fs::path& out) {
  const fs::path err = out.string() + ".gnuplot-stderr";
  const std::string cmd = "gnuplot 2>'" + err.string() + "'";
  FILE* p = ::popen(cmd.c_str(), "w");
  if (!p) throw std::runtime_error("cannot start gnuplot");
  const std::size_t written = std::fwrite(script.data(), 1, script.size(), p);
  const int status = ::pclose(p);
  std::string message;
  {
    std::ifstream in(err);
    std::ostringstream s;
    s << in.rdbuf();
    message = s.str();
  }
  std::error_code ec;
  fs::remove(err, ec);
  if (written != script.size() || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || !fs::exists(out))
    throw std::runtime_error("gnuplot failed on " + out.filename().string() + ": " + message);
}

void plot_hull(const Ship& ship, const fs::path& out) {
  std::ostringstream s;
  s << header(out, 1400, 900) << std::setprecision(7);
  s << "$mesh << EOD\n";
  for (const auto& t : ship.hull.triangles) {
    for (int k = 0; k < 4; ++k) {
      const auto& v = ship.hull.vertices[std::size_t(t[std::size_t(k % 3)])];
      s << v.x() << " " << v.y() << " " << v.z() << "\n";
    }
    s << "\n\n";
  }
  s << "EOD\n";
  const double draft = ship.particulars.draft_m;
  s << "set multiplot layout 2,2 title '" << gp_text(ship.name) << ": hull mesh, "
    << ship.hull.triangles.size() << " triangles (hull frame: x from AP, y to port, z from baseline; m)'\n"
    << "unset key\nset view 58,28,2.2,1.2\nset view equal xyz\nset xyplane 0\nunset grid\nset border 0\nunset xtics\nunset ytics\nunset ztics\nset lmargin 0\nset rmargin 0\n"
    << "unset xlabel\nset title '3-D view'\n"
    << "splot $mesh with lines lc rgb '#1f4e79' lw 0.4\n"
    << "set border\nset grid\nset xtics\nset ytics\nset lmargin -1\nset rmargin -1\nset size ratio -1\n"
    << "set title 'profile (seen from port), rest draft dashed'\nset xlabel 'x (m)'\nset ylabel 'z (m)'\nset ytics 8\n"
    << "plot $mesh using 1:3 with lines lc rgb '#1f4e79' lw 0.3, " << draft << " with lines dt 2 lc rgb '#c00000'\n"
    << "set title 'plan (seen from above)'\nset ylabel 'y (m)'\nset ytics 10\n"
    << "plot $mesh using 1:2 with lines lc rgb '#1f4e79' lw 0.3\n"
    << "set title 'body plan (seen from ahead)'\nset xlabel 'y (m)'\nset ylabel 'z (m)'\nset ytics autofreq\n"
    << "plot $mesh using 2:3 with lines lc rgb '#1f4e79' lw 0.3, " << draft << " with lines dt 2 lc rgb '#c00000'\n"
    << "unset multiplot\n";
  run_gnuplot(s.str(), out);
}

namespace {

constexpr double kPlotDeg = 3.14159265358979323846 / 180.0;

// X', Y' on 1/2 rho U^2 L T and N', K' on 1/2 rho U^2 L^2 T, from the data file's kN and kN m.
double nondimensional(double value_k, int component, double speed_kn, const CaptivePlotScale& sc) {
  const double u = speed_kn * 1852.0 / 3600.0;
  const double q = 0.5 * sc.density_kg_m3 * u * u * sc.length_m * sc.draft_m;
  return value_k * 1000.0 / (component < 2 ? q : q * sc.length_m);
}

const char* kCaptiveNames[4] = {"X' (surge)", "Y' (sway)", "N' (yaw)", "K' (roll)"};
const char* kSeriesColours[6] = {"#1f4e79", "#c00000", "#2e7d32", "#e08000", "#6a1b9a", "#00838f"};

std::string fixed(double v, int decimals) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << v;
  return s.str();
}

// The track at time t, linear between its samples (core/interpolation.h's segment), held at
// its ends.
TrackSample sample_at(const std::vector<TrackSample>& s, double t) {
  if (t <= s.front().time_s) return s.front();
  if (t >= s.back().time_s) return s.back();
  std::vector<double> times;
  for (const TrackSample& x : s) times.push_back(x.time_s);
  const std::size_t i = table_segment(times, t);
  const TrackSample &a = s[i - 1], &b = s[i];
  const double f = (t - a.time_s) / (b.time_s - a.time_s);
  TrackSample r = a;
  r.time_s = t;
  r.x_m += f * (b.x_m - a.x_m);
  r.y_m += f * (b.y_m - a.y_m);
  r.heading_rad += f * (b.heading_rad - a.heading_rad);
  r.roll_rad += f * (b.roll_rad - a.roll_rad);
  return r;
}

}  // namespace

void plot_captive_parity(const std::string& title, const std::vector<CaptivePlotPoint>& points,
                         const CaptivePlotScale& scale, const fs::path& out) {
  std::ostringstream s;
  s << header(out, 1400, 1150);
  for (int k = 0; k < 4; ++k) {
    s << "$p" << k << " << EOD\n" << std::setprecision(9);
    for (const auto& p : points)
      if (p.measured[std::size_t(k)])
        s << nondimensional(*p.measured[std::size_t(k)], k, p.speed_kn, scale) << " "
          << nondimensional(p.predicted[std::size_t(k)], k, p.speed_kn, scale) << " \"" << p.run << "\"\n";
    s << "EOD\n";
  }
  s << "set multiplot layout 2,2 title '" << gp_text(title)
    << ": measured against predicted, non-dimensional (X'', Y'' on 1/2 rho U^2 L T; N'', K'' on 1/2 rho U^2 L^2 T)'\n"
    << "set size ratio -1\nset xlabel 'measured'\nset ylabel 'predicted'\nset key bottom right box opaque\n";
  for (int k = 0; k < 4; ++k) {
    double lo = 0, hi = 0;
    for (const auto& p : points)
      if (p.measured[std::size_t(k)]) {
        for (double v : {nondimensional(*p.measured[std::size_t(k)], k, p.speed_kn, scale),
                         nondimensional(p.predicted[std::size_t(k)], k, p.speed_kn, scale)}) {
          lo = std::min(lo, v);
          hi = std::max(hi, v);
        }
      }
    const double pad = 0.08 * std::max(hi - lo, 1e-9);
    lo -= pad;
    hi += pad;
    const bool cmp = scale.comparable[std::size_t(k)];
    s << "set xrange [" << lo << ":" << hi << "]\nset yrange [" << lo << ":" << hi << "]\n"
      << "set title '" << gp_text(kCaptiveNames[k]) << (cmp ? "" : ": not compared (see the table)") << "'\n"
      << "plot x with lines lc rgb '#555555' title 'agreement', 1.05*x with lines dt 2 lc rgb '#999999' title '+-5 %', "
      << "0.95*x with lines dt 2 lc rgb '#999999' notitle, "
      << "$p" << k << " using 1:2 with points pt 7 ps 1.4 lc rgb '" << (cmp ? "#1f4e79" : "#aaaaaa") << "' title 'runs', "
      << "$p" << k << " using 1:2:3 with labels offset 1.6,0.6 font ',8' notitle\n";
  }
  s << "unset multiplot\n";
  run_gnuplot(s.str(), out);
}

bool plot_captive_sweep(const std::string& title, const std::vector<CaptivePlotPoint>& points,
                        const CaptivePlotScale& scale, bool against_rudder, const fs::path& out) {
  std::map<double, std::vector<const CaptivePlotPoint*>> by_speed;  // rounded to 0.5 kn
  for (const auto& p : points) {
    const double other = against_rudder ? p.beta_deg : p.delta_deg;
    if (std::abs(other) <= 1.0) by_speed[std::round(p.speed_kn * 2.0) / 2.0].push_back(&p);
  }
  if (by_speed.empty()) return false;
  std::ostringstream s;
  s << header(out, 1400, 1000) << std::setprecision(9);
  int series = 0;
  for (const auto& [speed, list] : by_speed) {
    s << "$s" << series << " << EOD\n";
    for (const CaptivePlotPoint* p : list) {
      s << (against_rudder ? p->delta_deg : p->beta_deg);
      for (int k = 0; k < 4; ++k) s << " " << nondimensional(p->predicted[std::size_t(k)], k, p->speed_kn, scale);
      for (int k = 0; k < 4; ++k)
        s << " " << (p->measured[std::size_t(k)] ? nondimensional(*p->measured[std::size_t(k)], k, p->speed_kn, scale) : NAN);
      s << " \"" << p->run << "\"\n";
    }
    s << "EOD\n";
    ++series;
  }
  s << "set datafile missing 'nan'\nset multiplot layout 2,2 title '" << gp_text(title) << ": against "
    << (against_rudder ? "rudder (runs at |beta| <= 1 deg)" : "drift (runs at |delta| <= 1 deg)")
    << ", non-dimensional; filled: measured, open: predicted'\n"
    << "set xlabel '" << (against_rudder ? "rudder delta (deg, + to starboard)" : "drift beta (deg, + moving to starboard)")
    << "'\nset offsets 1,1,graph 0.1,graph 0.1\nset key top left box opaque font ',9'\n";
  for (int k = 0; k < 4; ++k) {
    s << "set title '" << gp_text(kCaptiveNames[k]) << (scale.comparable[std::size_t(k)] ? "" : ": not compared (see the table)")
      << "'\nset ylabel '" << gp_text(kCaptiveNames[k]) << "'\nplot ";
    int i = 0;
    for (const auto& [speed, list] : by_speed) {
      const std::string c = kSeriesColours[i % 6];
      s << (i ? ", " : "") << "$s" << i << " using 1:" << (6 + k) << " with points pt 7 ps 1.5 lc rgb '" << c << "' title '"
        << fixed(speed, 1) << " kn measured', $s" << i << " using 1:" << (2 + k) << " with points pt 6 ps 1.8 lw 2 lc rgb '"
        << c << "' title '" << fixed(speed, 1) << " kn predicted', $s" << i << " using 1:" << (6 + k)
        << ":10 with labels offset 1.4,0.6 font ',8' notitle";
      ++i;
    }
    s << "\n";
  }
  s << "unset multiplot\n";
  run_gnuplot(s.str(), out);
  return true;
}

void plot_turning(const std::string& title, const ManoeuvrePlotData& d, const TurningMeasures* t, double lpp,
                  bool imo_limits, const fs::path& out) {
  const TrackSample exe = sample_at(d.track, d.execute_time_s);
  const double c = std::cos(exe.heading_rad), sn = std::sin(exe.heading_rad);
  auto along = [&](double x, double y) { return (x - exe.x_m) * c + (y - exe.y_m) * sn; };
  auto across = [&](double x, double y) { return -(x - exe.x_m) * sn + (y - exe.y_m) * c; };
  const int dir = t && t->direction != 0 ? t->direction : 1;  // +1 port turn: the turn side is +across
  std::vector<double> xi, eta, time, dpsi, rudder, order, speed, heel;
  for (std::size_t i = 0; i < d.track.size(); ++i) {
    const TrackSample& p = d.track[i];
    xi.push_back(along(p.x_m, p.y_m));
    eta.push_back(across(p.x_m, p.y_m));
    time.push_back(p.time_s);
    dpsi.push_back(-(p.heading_rad - exe.heading_rad) / kPlotDeg);  // to starboard +
    rudder.push_back(p.rudder_rad / kPlotDeg);
    order.push_back(i < d.order_deg.size() ? d.order_deg[i] : NAN);
    speed.push_back(std::hypot(p.u_m_s, p.v_m_s));
    heel.push_back(dir * p.roll_rad / kPlotDeg);  // outward + (roll is starboard down +)
  }
  std::ostringstream s;
  s << header(out, 1400, 1100);
  block(s, "trk", {xi, eta});
  block(s, "ts", {time, dpsi, rudder, order, speed, heel});
  s << "set multiplot title '" << gp_text(title) << "'\n"
    << "set size 0.56,0.96\nset origin 0,0\nset size ratio -1\n"
    << "set title 'track of the centre of gravity from the execute'\n"
    << "set xlabel 'along the approach heading (m)'\nset ylabel 'across it, to port (m)'\nset key bottom right box opaque\n";
  auto lpp_text = [&](double m) { return fixed(m, 0) + " m (" + fixed(m / lpp, 2) + " L)"; };
  const std::string red = "lc rgb '#c00000'";
  if (t && t->advance_m && t->transfer_m) {
    const double a = *t->advance_m, tr = dir * *t->transfer_m;
    s << "set arrow 1 from 0,0 to " << a << ",0 heads size screen 0.008,90 lw 1.5 " << red << "\n"
      << "set label 1 'advance " << lpp_text(a) << "' at " << 0.5 * a << ",0 center offset 0," << (dir > 0 ? -1 : 1)
      << " font ',9' tc rgb '#c00000'\n"
      << "set arrow 2 from " << a << ",0 to " << a << "," << tr << " heads size screen 0.008,90 lw 1.5 " << red << "\n"
      << "set label 2 'transfer " << lpp_text(*t->transfer_m) << "' at " << a << "," << 0.5 * tr << " left offset 1,0 font ',9' tc rgb '#c00000'\n";
  }
  if (t && t->tactical_diameter_m && t->time_to_180_s) {
    const TrackSample p = sample_at(d.track, d.execute_time_s + *t->time_to_180_s);
    const double x = along(p.x_m, p.y_m), td = dir * *t->tactical_diameter_m;
    s << "set arrow 3 from " << x << ",0 to " << x << "," << td << " heads size screen 0.008,90 lw 1.5 lc rgb '#2e7d32'\n"
      << "set label 3 'tactical diameter " << lpp_text(*t->tactical_diameter_m) << "' at " << x << "," << 0.75 * td
      << " left offset 1,0 font ',9' tc rgb '#2e7d32'\n";
  }
  if (t && t->steady_diameter_m && t->steady_centre_x_m && t->steady_centre_y_m) {
    const double cx = along(*t->steady_centre_x_m, *t->steady_centre_y_m), cy = across(*t->steady_centre_x_m, *t->steady_centre_y_m);
    const double r = 0.5 * *t->steady_diameter_m;
    s << "set object 1 circle at " << cx << "," << cy << " size " << r << " fs empty border lc rgb '#e08000' dt 2 lw 1.5\n"
      << "set arrow 4 from " << cx - r << "," << cy << " to " << cx + r << "," << cy << " heads size screen 0.008,90 lw 1.5 lc rgb '#e08000'\n"
      << "set label 4 'steady diameter " << lpp_text(*t->steady_diameter_m) << "' at " << cx << "," << cy
      << " center offset 0,0.8 font ',9' tc rgb '#e08000'\n";
  }
  // Measured values of the case, as dashed green lines beside the predicted measures.
  const auto measured = [&](const char* key) -> std::optional<double> {
    const auto it = d.measured.find(key);
    return it == d.measured.end() ? std::nullopt : std::optional<double>(it->second);
  };
  if (const auto a = measured("advance_m"))
    s << "set arrow 7 from " << *a << ",graph 0 to " << *a << ",graph 1 nohead dt 2 lw 1.5 lc rgb '#2e7d32'\n"
      << "set label 7 'measured advance " << lpp_text(*a) << "' at " << *a << ",graph 0.5 rotate by 90 center offset -1,0 font ',9' tc rgb '#2e7d32'\n";
  if (const auto td = measured("tactical_diameter_m"))
    s << "set arrow 8 from graph 0,first " << dir * *td << " to graph 1,first " << dir * *td << " nohead dt 2 lw 1.5 lc rgb '#2e7d32'\n"
      << "set label 8 'measured tactical diameter " << lpp_text(*td) << "' at graph 0.98,first " << dir * *td
      << " right offset 0," << (dir > 0 ? 1 : -1) << " font ',9' tc rgb '#2e7d32'\n";
  if (imo_limits) {
    s << "set arrow 5 from " << 4.5 * lpp << ",graph 0 to " << 4.5 * lpp << ",graph 1 nohead dt 3 lw 1.5 " << red << "\n"
      << "set label 5 'IMO advance limit 4.5 L' at " << 4.5 * lpp << ",graph 0.5 rotate by 90 center offset -1,0 font ',9' tc rgb '#c00000'\n"
      << "set arrow 6 from graph 0,first " << dir * 5.0 * lpp << " to graph 1,first " << dir * 5.0 * lpp << " nohead dt 3 lw 1.5 " << red << "\n"
      << "set label 6 'IMO tactical diameter limit 5 L' at graph 0.02,first " << dir * 5.0 * lpp << " left offset 0," << (dir > 0 ? -1 : 1)
      << " font ',9' tc rgb '#c00000'\n";
  }
  // The ranges hold the track and every line drawn beside it (arrows do not autoscale).
  double xmin = *std::min_element(xi.begin(), xi.end()), xmax = *std::max_element(xi.begin(), xi.end());
  double ymin = std::min(0.0, *std::min_element(eta.begin(), eta.end())), ymax = std::max(0.0, *std::max_element(eta.begin(), eta.end()));
  std::vector<double> xs, ys;
  if (imo_limits) xs.push_back(4.5 * lpp), ys.push_back(dir * 5.0 * lpp);
  if (const auto a = measured("advance_m")) xs.push_back(*a);
  if (const auto td = measured("tactical_diameter_m")) ys.push_back(dir * *td);
  for (double v : xs) xmin = std::min(xmin, v), xmax = std::max(xmax, v);
  for (double v : ys) ymin = std::min(ymin, v), ymax = std::max(ymax, v);
  const double px = 0.05 * (xmax - xmin), py = 0.05 * (ymax - ymin);
  s << "set xrange [" << xmin - px << ":" << xmax + px << "]\nset yrange [" << ymin - py << ":" << ymax + py << "]\n";
  s << "$exe << EOD\n0 0\nEOD\n"
    << "plot $trk using 1:2 with lines lw 2 lc rgb '#1f4e79' title 'track', $exe using 1:2 with points pt 7 ps 1.5 "
    << red << " title 'execute'\n"
    << "unset arrow\nunset label\nunset object\nset autoscale xy\nset size noratio\nset key top right box opaque font ',9'\n"
    << "set xlabel 'time (s)'\n"
    << "set size 0.44,0.32\nset origin 0.56,0.64\nset title 'heading change and rudder (positive to starboard)'\n"
    << "set ylabel 'heading change (deg)'\nset y2label 'rudder (deg)'\nset y2tics\nset ytics nomirror\n"
    << "plot $ts using 1:2 with lines lw 2 lc rgb '#1f4e79' title 'heading change', "
    << "$ts using 1:3 axes x1y2 with lines lw 2 lc rgb '#c00000' title 'rudder'\n"
    << "unset y2tics\nunset y2label\nset ytics mirror\n"
    << "set origin 0.56,0.32\nset title 'speed'\nset ylabel 'speed (m/s)'\n"
    << "plot $ts using 1:5 with lines lw 2 lc rgb '#1f4e79' title 'speed of the CG'\n"
    << "set origin 0.56,0.0\nset title 'heel (positive outward, as in the tables)'\nset ylabel 'heel (deg)'\n";
  if (t && t->steady_heel_rad && t->steady_fit_start_time_s)
    s << "set arrow 1 from " << *t->steady_fit_start_time_s << "," << *t->steady_heel_rad / kPlotDeg << " to "
      << d.track.back().time_s << "," << *t->steady_heel_rad / kPlotDeg << " nohead dt 2 lw 1.5 lc rgb '#e08000'\n"
      << "set label 1 'steady heel " << fixed(*t->steady_heel_rad / kPlotDeg, 2) << " deg' at " << *t->steady_fit_start_time_s << ","
      << *t->steady_heel_rad / kPlotDeg << " left offset 0,0.8 font ',9' tc rgb '#e08000'\n";
  s << "plot $ts using 1:6 with lines lw 2 lc rgb '#1f4e79' title 'heel'\n"
    << "unset multiplot\n";
  run_gnuplot(s.str(), out);
}

void plot_zigzag(const std::string& title, const ManoeuvrePlotData& d, const ZigzagMeasures* z, double check_deg,
                 const fs::path& out) {
  const TrackSample exe = sample_at(d.track, d.execute_time_s);
  std::vector<double> time, dpsi, rudder, order, x, y, heel;
  for (std::size_t i = 0; i < d.track.size(); ++i) {
    const TrackSample& p = d.track[i];
    time.push_back(p.time_s);
    dpsi.push_back(-(p.heading_rad - exe.heading_rad) / kPlotDeg);
    rudder.push_back(p.rudder_rad / kPlotDeg);
    order.push_back(i < d.order_deg.size() ? d.order_deg[i] : NAN);
    x.push_back(p.x_m);
    y.push_back(p.y_m);
    heel.push_back(p.roll_rad / kPlotDeg);
  }
  std::ostringstream s;
  s << header(out, 1400, 1050);
  block(s, "ts", {time, dpsi, rudder, order, heel});
  block(s, "trk", {x, y});
  std::vector<double> et, ev;
  if (z)
    for (std::size_t i = 0; i < z->extremum_times_s.size(); ++i) {
      et.push_back(z->extremum_times_s[i]);
      ev.push_back(-z->extremum_heading_change_rad[i] / kPlotDeg);
    }
  block(s, "ext", {et, ev});
  s << "set multiplot title '" << gp_text(title) << "'\n"
    << "set size 1,0.56\nset origin 0,0.42\nset title 'heading change and rudder against time (both positive to starboard); "
    << "dashed: the check angles'\nset xlabel 'time (s)'\nset ylabel 'angle (deg)'\nset key top right box opaque font ',9'\n"
    << "set offsets 0,0,graph 0.12,graph 0.12\n"
    << "set arrow 1 from graph 0,first " << check_deg << " to graph 1,first " << check_deg << " nohead dt 2 lc rgb '#777777'\n"
    << "set arrow 2 from graph 0,first " << -check_deg << " to graph 1,first " << -check_deg << " nohead dt 2 lc rgb '#777777'\n";
  static const char* ordinal[] = {"first", "second", "third", "fourth", "fifth", "sixth"};
  if (z)
    for (std::size_t i = 0; i < z->overshoots_rad.size() && i < et.size() && i < 6; ++i)
      s << "set label " << 10 + i << " '" << ordinal[i] << " overshoot " << fixed(z->overshoots_rad[i] / kPlotDeg, 2) << " deg' at "
        << et[i] << "," << ev[i] << " center offset 0," << (ev[i] >= 0 ? 1.0 : -1.0) << " font ',9' tc rgb '#1f4e79'\n";
  // Measured overshoots: the heading change they mean at the first and second extremum.
  const char* measured_keys[2] = {"first_overshoot_deg", "second_overshoot_deg"};
  for (int i = 0; i < 2; ++i) {
    const auto it = d.measured.find(measured_keys[i]);
    if (it == d.measured.end() || std::size_t(i) >= et.size()) continue;
    const double level = (ev[std::size_t(i)] >= 0 ? 1.0 : -1.0) * (check_deg + it->second);
    s << "set arrow " << 3 + i << " from " << et[std::size_t(i)] - 15 << "," << level << " to " << et[std::size_t(i)] + 15 << ","
      << level << " nohead lw 2.5 lc rgb '#2e7d32'\n"
      << "set label " << 20 + i << " 'measured " << fixed(it->second, 2) << " deg' at " << et[std::size_t(i)] + 16 << "," << level
      << " left font ',9' tc rgb '#2e7d32'\n";
  }
  s << "plot $ts using 1:2 with lines lw 2 lc rgb '#1f4e79' title 'heading change', "
    << "$ts using 1:3 with lines lw 2 lc rgb '#c00000' title 'rudder', "
    << "$ts using 1:4 with lines dt 3 lc rgb '#c00000' title 'rudder order', "
    << "$ext using 1:2 with points pt 7 ps 1.3 lc rgb '#1f4e79' title 'heading extrema'\n"
    << "unset arrow\nunset label\nset offsets 0,0,0,0\n";
  const auto [size_cmd, to_scale] = track_aspect(x, y);
  s << "set size 0.5,0.42\nset origin 0,0\n" << size_cmd
    << "set title 'track of the centre of gravity (earth frame" << (to_scale ? "" : ", axes not to scale") << ")'\n"
    << "set xlabel 'x (m)'\nset ylabel 'y, to port (m)'\n"
    << "plot $trk using 1:2 with lines lw 2 lc rgb '#1f4e79' title 'track'\n"
    << "set size noratio\nset size 0.5,0.42\nset origin 0.5,0\nset title 'heel (positive starboard down)'\n"
    << "set xlabel 'time (s)'\nset ylabel 'heel (deg)'\n"
    << "plot $ts using 1:5 with lines lw 2 lc rgb '#1f4e79' title 'heel'\n"
    << "unset multiplot\n";
  run_gnuplot(s.str(), out);
}

void plot_timeseries(const std::string& title, const ManoeuvrePlotData& d, const fs::path& out) {
  std::vector<double> time, heading, rudder, order, x, y, speed, heel;
  for (std::size_t i = 0; i < d.track.size(); ++i) {
    const TrackSample& p = d.track[i];
    time.push_back(p.time_s);
    heading.push_back(p.heading_rad / kPlotDeg);
    rudder.push_back(p.rudder_rad / kPlotDeg);
    order.push_back(i < d.order_deg.size() ? d.order_deg[i] : NAN);
    x.push_back(p.x_m);
    y.push_back(p.y_m);
    speed.push_back(std::hypot(p.u_m_s, p.v_m_s));
    heel.push_back(p.roll_rad / kPlotDeg);
  }
  std::ostringstream s;
  s << header(out, 1400, 1000);
  block(s, "ts", {time, heading, rudder, order, speed, heel});
  block(s, "trk", {x, y});
  const auto [size_cmd, to_scale] = track_aspect(x, y);
  s << "set multiplot layout 2,2 title '" << gp_text(title) << "'\n" << size_cmd
    << "set title 'track of the centre of gravity (earth frame" << (to_scale ? "" : ", axes not to scale") << ")'\n"
    << "set xlabel 'x (m)'\nset ylabel 'y, to port (m)'\n"
    << "plot $trk using 1:2 with lines lw 2 lc rgb '#1f4e79' title 'track'\n"
    << "set size noratio\nset xlabel 'time (s)'\nset title 'heading (positive to port) and rudder (positive to starboard)'\n"
    << "set ylabel 'heading (deg)'\nset y2label 'rudder (deg)'\nset y2tics\nset ytics nomirror\n"
    << "plot $ts using 1:2 with lines lw 2 lc rgb '#1f4e79' title 'heading', "
    << "$ts using 1:3 axes x1y2 with lines lw 2 lc rgb '#c00000' title 'rudder', "
    << "$ts using 1:4 axes x1y2 with lines dt 3 lc rgb '#c00000' title 'rudder order'\n"
    << "unset y2tics\nunset y2label\nset ytics mirror\n"
    << "set title 'speed'\nset ylabel 'speed (m/s)'\nplot $ts using 1:5 with lines lw 2 lc rgb '#1f4e79' title 'speed of the CG'\n"
    << "set title 'heel (positive starboard down)'\nset ylabel 'heel (deg)'\n"
    << "plot $ts using 1:6 with lines lw 2 lc rgb '#1f4e79' title 'heel'\n"
    << "unset multiplot\n";
  run_gnuplot(s.str(), out);
}

void plot_inverse(const std::string& title, const InversePlotData& d, const fs::path& out) {
  std::ostringstream s;
  s << header(out, 1500, 1000);
  block(s, "knots", {d.knot_time_s, d.rudder_deg, d.lo_deg, d.hi_deg});
  block(s, "ref", {d.reference_time_s, d.reference_deg});
  block(s, "given", {d.track_x_m, d.track_y_m});
  block(s, "sim", {d.sim_x_m, d.sim_y_m});
  block(s, "res", {d.residual_time_s, d.residual_m});
  s << "set multiplot title '" << gp_text(title) << "'\n"
    << "set size 1,0.45\nset origin 0,0.5\n"
    << "set title 'rudder: recovered with its 95 % band" << (d.reference_time_s.empty() ? "" : ", and the reference") << "'\n"
    << "set xlabel 'time (s)'\nset ylabel 'rudder (deg, + to starboard)'\n"
    << "plot $knots using 1:3:4 with filledcurves fc rgb '#c6dbef' title '95 % band (noise and smoothing bias, no model error)', "
    << "$knots using 1:2 with lines lw 2 lc rgb '#1f4e79' title 'recovered'";
  if (!d.reference_time_s.empty()) s << ", $ref using 1:2 with lines dt 2 lw 2 lc rgb '#c00000' title 'reference'";
  const auto [size_cmd, to_scale] = track_aspect(d.sim_x_m.empty() ? d.track_x_m : d.sim_x_m,
                                                 d.sim_y_m.empty() ? d.track_y_m : d.sim_y_m);
  s << "\nset size 0.5,0.48\nset origin 0,0\nset title 'track: given fixes and re-simulated" << (to_scale ? "" : " (axes not to scale)") << "'\n"
    << size_cmd
    << "set xlabel 'x (m)'\nset ylabel 'y (m)'\n"
    << "plot $given using 1:2 with points pt 7 ps 0.4 lc rgb '#888888' title 'given fixes', "
    << "$sim using 1:2 with lines lw 2 lc rgb '#1f4e79' title 're-simulated'\n"
    << "set size noratio\nset size 0.5,0.48\nset origin 0.5,0\nset title 'track residual: re-simulated minus given'\n"
    << "set xlabel 'time (s)'\nset ylabel 'distance (m)'\n";
  if (d.residual_time_s.empty())
    s << "set label 1 'no residuals' at graph 0.5,0.5 center\nplot NaN notitle\n";
  else
    s << "plot $res using 1:2 with points pt 7 ps 0.5 lc rgb '#1f4e79' title '|residual| at each fix'\n";
  s << "unset multiplot\n";
  run_gnuplot(s.str(), out);
}

void plot_series_fit(const std::string& title, const SeriesFitPlotData& d, const fs::path& out) {
  std::ostringstream s;
  s << header(out, 1500, 1100);
  // One plot command of the series that have points (gnuplot refuses an empty data block).
  struct Series {
    std::string name;
    const std::vector<double>& a;
    const std::vector<double>& b;
    std::string style;
  };
  auto plot = [&s](const std::vector<Series>& list) {
    std::string cmd;
    for (const Series& e : list) {
      if (e.a.empty()) continue;
      block(s, e.name, {e.a, e.b});
      cmd += (cmd.empty() ? "plot " : ", ") + ("$" + e.name + " using 1:2 " + e.style);
    }
    s << (cmd.empty() ? "plot NaN notitle" : cmd) << "\n";
  };
  s << "set multiplot title '" << gp_text(title) << "'\n"
    << "set size 1,0.32\nset origin 0,0.66\n"
    << "set title 'heading: measured, and predicted from the first state under the measured rudder'\n"
    << "set xlabel 'time (s)'\nset ylabel 'heading (deg, + to port)'\n";
  // The measurement drawn last, as open circles, so that a prediction on it does not hide it.
  plot({{"bh", d.before_time_s, d.before_heading_deg, "with lines dt 2 lw 2 lc rgb '#c00000' title 'predicted, constants at their start'"},
        {"ah", d.after_time_s, d.after_heading_deg, "with lines lw 2 lc rgb '#1f4e79' title 'predicted, fitted constants'"},
        {"heading", d.heading_time_s, d.heading_deg, "with points pt 6 ps 0.5 lc rgb '#333333' title 'measured'"}});
  s << "set size 1,0.3\nset origin 0,0.35\nset title 'rudder: measured (+ to starboard), the input of both runs'\n"
    << "set ylabel 'rudder (deg)'\n";
  plot({{"rudder", d.time_s, d.rudder_deg, "with lines lw 1.5 lc rgb '#444444' title 'measured rudder'"}});
  std::vector<double> all_x = d.track_x_m, all_y = d.track_y_m;
  all_x.insert(all_x.end(), d.after_x_m.begin(), d.after_x_m.end());
  all_y.insert(all_y.end(), d.after_y_m.begin(), d.after_y_m.end());
  const auto [size_cmd, to_scale] = track_aspect(all_x, all_y);
  s << "set size 1,0.34\nset origin 0,0\nset title 'track" << (to_scale ? "" : " (axes not to scale)") << "'\n"
    << size_cmd << "set xlabel 'x (m)'\nset ylabel 'y (m)'\n";
  if (d.track_x_m.empty()) s << "set label 1 'no measured track (x_m, y_m)' at graph 0.5,0.5 center\n";
  plot({{"bt", d.before_x_m, d.before_y_m, "with lines dt 2 lw 2 lc rgb '#c00000' title 'constants at their start'"},
        {"at", d.after_x_m, d.after_y_m, "with lines lw 2 lc rgb '#1f4e79' title 'fitted constants'"},
        {"track", d.track_x_m, d.track_y_m, "with points pt 6 ps 0.5 lc rgb '#333333' title 'measured'"}});
  s << "unset multiplot\n";
  run_gnuplot(s.str(), out);
}

}  // namespace dissel::report
