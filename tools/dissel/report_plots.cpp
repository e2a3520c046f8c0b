#include "report_plots.h"

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "dissel/io/atomic_file.h"

namespace dissel::cli {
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

void plot_captive(const std::string& title, const std::vector<CaptivePlotPoint>& points, const fs::path& out) {
  static const char* names[4] = {"X, surge (kN)", "Y, sway (kN)", "N, yaw (kN m)", "K, roll (kN m)"};
  std::ostringstream s;
  s << header(out, 1400, 1000);
  for (int k = 0; k < 4; ++k) {
    s << "$pred" << k << " << EOD\n" << std::setprecision(9);
    for (const auto& p : points) s << p.beta_deg << " " << p.predicted[std::size_t(k)] << " \"" << p.run << "\"\n";
    s << "EOD\n$meas" << k << " << EOD\n";
    for (const auto& p : points)
      if (p.measured[std::size_t(k)]) s << p.beta_deg << " " << *p.measured[std::size_t(k)] << " \"" << p.run << "\"\n";
    s << "EOD\n";
  }
  s << "set multiplot layout 2,2 title '" << gp_text(title)
    << " (signs of the 5514 data file: drift + moving to starboard, roll = -M_x)'\n"
    << "set xlabel 'drift angle beta (deg)'\nset offsets 1,1,0,0\n";
  for (int k = 0; k < 4; ++k)
    s << "set title '" << names[k] << "'\nset ylabel '" << names[k] << "'\n"
      << "plot $meas" << k << " using 1:2 with points pt 7 ps 1.4 lc rgb '#1f4e79' title 'measured', "
      << "$pred" << k << " using 1:2 with points pt 4 ps 1.6 lw 2 lc rgb '#c00000' title 'predicted', "
      << "$meas" << k << " using 1:2:3 with labels offset 1.2,0.6 font ',8' notitle\n";
  s << "unset multiplot\n";
  run_gnuplot(s.str(), out);
}

void plot_manoeuvre(const std::string& title, const ManoeuvrePlotData& d, const fs::path& out) {
  std::ostringstream s;
  s << header(out, 1400, 1000);
  block(s, "ts", {d.time_s, d.x_m, d.y_m, d.heading_deg, d.rudder_deg, d.order_deg, d.roll_deg});
  block(s, "exe", {{d.execute_x_m}, {d.execute_y_m}});
  const auto [size_cmd, to_scale] = track_aspect(d.x_m, d.y_m);
  s << "set multiplot layout 2,2 title '" << gp_text(title) << "'\n"
    << "set title 'track of the centre of gravity (earth frame" << (to_scale ? "" : ", axes not to scale") << ")'\n"
    << size_cmd
    << "set xlabel 'x (m)'\nset ylabel 'y, to port (m)'\n"
    << "plot $ts using 2:3 with lines lw 2 lc rgb '#1f4e79' title 'track', "
    << "$exe using 1:2 with points pt 7 ps 1.5 lc rgb '#c00000' title 'execute'\n"
    << "set size noratio\nset xlabel 'time (s)'\n"
    << "set title 'heading (positive to port)'\nset ylabel 'heading (deg)'\n"
    << "plot $ts using 1:4 with lines lw 2 lc rgb '#1f4e79' title 'heading'\n"
    << "set title 'rudder (positive turns to starboard)'\nset ylabel 'rudder (deg)'\n"
    << "plot $ts using 1:5 with lines lw 2 lc rgb '#1f4e79' title 'actual', $ts using 1:6 with lines dt 2 lc rgb '#c00000' title 'order'\n"
    << "set title 'heel (positive starboard down)'\nset ylabel 'roll (deg)'\n"
    << "plot $ts using 1:7 with lines lw 2 lc rgb '#1f4e79' title 'heel'\n"
    << "unset multiplot\n";
  run_gnuplot(s.str(), out);
}

void plot_inverse(const std::string& title, const InversePlotData& d, const fs::path& out) {
  std::ostringstream s;
  s << header(out, 1400, 700);
  block(s, "knots", {d.knot_time_s, d.rudder_deg, d.lo_deg, d.hi_deg});
  block(s, "ref", {d.reference_time_s, d.reference_deg});
  block(s, "given", {d.track_x_m, d.track_y_m});
  block(s, "sim", {d.sim_x_m, d.sim_y_m});
  s << "set multiplot layout 1,2 title '" << gp_text(title) << "'\n"
    << "set title 'rudder: recovered, 95 % band, reference'\nset xlabel 'time (s)'\nset ylabel 'rudder (deg)'\n"
    << "plot $knots using 1:3:4 with filledcurves fc rgb '#c6dbef' title '95 % band', "
    << "$knots using 1:2 with lines lw 2 lc rgb '#1f4e79' title 'recovered'";
  if (!d.reference_time_s.empty()) s << ", $ref using 1:2 with lines dt 2 lw 2 lc rgb '#c00000' title 'reference'";
  const auto [size_cmd, to_scale] = track_aspect(d.sim_x_m.empty() ? d.track_x_m : d.sim_x_m,
                                                 d.sim_y_m.empty() ? d.track_y_m : d.sim_y_m);
  s << "\nset title 'track: given fixes and re-simulated" << (to_scale ? "" : " (axes not to scale)") << "'\n"
    << size_cmd
    << "set xlabel 'x (m)'\nset ylabel 'y (m)'\n"
    << "plot $given using 1:2 with points pt 7 ps 0.4 lc rgb '#888888' title 'given fixes', "
    << "$sim using 1:2 with lines lw 2 lc rgb '#1f4e79' title 're-simulated'\n"
    << "unset multiplot\n";
  run_gnuplot(s.str(), out);
}

}  // namespace dissel::cli
