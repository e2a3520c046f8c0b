#include "dissel/geometry/sections.h"

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "dissel/core/error.h"

namespace dissel {
namespace {

constexpr int kMaxGirthPoints = 100'000;

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string point_text(const std::vector<Eigen::Vector2d>& points, std::size_t j) {
  return "point " + std::to_string(j) + " (y = " + format_number(points[j].x()) +
         ", z = " + format_number(points[j].y()) + ")";
}

std::string station_name(const Section& section, std::size_t index) {
  if (!section.name.empty()) return section.name;
  return "station " + std::to_string(index) + " (x = " + format_number(section.x_m) + " m)";
}

// The rules of sections.h for one half-section; `what` says whether these are the points
// given or the resampled ones, so that a fault created by resampling is named as such.
void check_half_section(const std::vector<Eigen::Vector2d>& p, const std::string& source,
                        const std::string& where, const std::string& what) {
  if (p.size() < 2) {
    throw InputError(source, where,
                     "at least two half-section points (the keel point and the deck edge)",
                     std::to_string(p.size()) + " " + what);
  }
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (!p[j].allFinite()) {
      throw InputError(source, where, "finite coordinates", point_text(p, j) + " of the " + what);
    }
    if (p[j].x() < 0.0) {
      throw InputError(source, where, "half-breadths y >= 0 (the port half-section)",
                       point_text(p, j) + " of the " + what);
    }
  }
  if (p[0].x() != 0.0) {
    throw InputError(source, where, "the first point (the keel) on the centre plane, y = 0",
                     point_text(p, 0) + " of the " + what);
  }
  for (std::size_t j = 1; j < p.size(); ++j) {
    const double dz = p[j].y() - p[j - 1].y();
    if (dz < 0.0) {
      throw InputError(source, where, "z increasing from the keel to the deck edge",
                       point_text(p, j - 1) + " then " + point_text(p, j) + " of the " + what);
    }
    if (dz == 0.0 && j + 1 == p.size()) {
      throw InputError(source, where, "a deck edge (the last point) higher than the point below it",
                       point_text(p, j - 1) + " then " + point_text(p, j) + " of the " + what);
    }
    if (dz == 0.0 && !(p[j].x() > p[j - 1].x())) {
      throw InputError(source, where,
                       "points at equal z only where the section steps outward (y increasing)",
                       point_text(p, j - 1) + " then " + point_text(p, j) + " of the " + what);
    }
  }
}

bool has_zero_width(const Section& section) {
  for (const auto& p : section.half_breadth_yz) {
    if (p.x() != 0.0) return false;
  }
  return true;
}

// Port and starboard points of a girth level. The mirror of y = 0 is written as +0.0 so
// that the keel and knife-edge points of both sides are bit-identical and weld exactly.
Eigen::Vector3d port(double x, const Eigen::Vector2d& q) { return {x, q.x(), q.y()}; }
Eigen::Vector3d starboard(double x, const Eigen::Vector2d& q) {
  return {x, q.x() == 0.0 ? 0.0 : -q.x(), q.y()};
}

// The transverse cap of an end station, in horizontal strips between girth levels. Where
// the section has a flat run (several points at one z, stepping outward), the strip above
// it has the whole run as its lower side, so the run's points are fanned from the strip's
// upper corners; elsewhere a strip is the quad (or, at the keel, the triangle) between two
// levels. Each triangle is wound so that its normal points along -x (aft end) or +x.
void add_cap(const std::vector<Eigen::Vector2d>& q, double x, bool forward_end,
             TriangleSoup& soup) {
  auto emit = [&](const Eigen::Vector3d& a, Eigen::Vector3d b, Eigen::Vector3d c) {
    const double nx = (b - a).y() * (c - a).z() - (b - a).z() * (c - a).y();
    if ((nx > 0.0) != forward_end) std::swap(b, c);
    soup.push_back({a, b, c});
  };
  auto s = [&](std::size_t k) { return starboard(x, q[k]); };
  auto p = [&](std::size_t k) { return port(x, q[k]); };
  const std::size_t m = q.size();
  std::size_t a = 0;  // first point of the current level (a run of points at one z)
  for (;;) {
    std::size_t b = a;
    while (b + 1 < m && q[b + 1].y() == q[a].y()) ++b;
    if (b + 1 >= m) break;  // the deck edge: the deck closes it
    const std::size_t c = b + 1;
    for (std::size_t j = b; j > a; --j) emit(s(c), s(j), s(j - 1));
    if (q[a].x() > 0.0) emit(s(c), s(a), p(a));  // at the keel s(0) and p(0) coincide
    emit(s(c), p(a), p(c));
    for (std::size_t j = a; j < b; ++j) emit(p(c), p(j), p(j + 1));
    a = c;
  }
}

}  // namespace

std::vector<Eigen::Vector2d> resample_by_girth(const std::vector<Eigen::Vector2d>& half_section,
                                               int points) {
  const auto& p = half_section;
  if (p.size() < 2 || points < 2) {
    throw std::invalid_argument("resample_by_girth needs at least two points in and out");
  }
  std::vector<double> girth(p.size(), 0.0);
  for (std::size_t j = 1; j < p.size(); ++j) girth[j] = girth[j - 1] + (p[j] - p[j - 1]).norm();
  const double total = girth.back();

  std::vector<Eigen::Vector2d> out(static_cast<std::size_t>(points));
  out.front() = p.front();
  out.back() = p.back();
  std::size_t seg = 1;  // the segment [seg - 1, seg] holding the current target
  for (int k = 1; k + 1 < points; ++k) {
    const double target = total * k / (points - 1);
    while (seg + 1 < p.size() && girth[seg] < target) ++seg;
    const double length = girth[seg] - girth[seg - 1];
    double t = length > 0.0 ? (target - girth[seg - 1]) / length : 0.0;
    t = std::fmin(1.0, std::fmax(0.0, t));
    out[static_cast<std::size_t>(k)] = p[seg - 1] + t * (p[seg] - p[seg - 1]);
  }
  return out;
}

TriangleMesh loft_sections(const std::vector<Section>& sections, int girth_points,
                           const std::string& source) {
  const std::size_t n = sections.size();
  if (n < 2) {
    throw InputError(source, "", "at least two stations", std::to_string(n) + " station(s)");
  }
  if (girth_points != kKeepSectionPoints && (girth_points < 2 || girth_points > kMaxGirthPoints)) {
    throw InputError(source, "girth_points",
                     "between 2 and " + std::to_string(kMaxGirthPoints) +
                         " (or 0 to keep the sections' own points)",
                     std::to_string(girth_points));
  }

  std::vector<bool> zero_width(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Section& sec = sections[i];
    const std::string where = station_name(sec, i);
    if (!std::isfinite(sec.x_m)) {
      throw InputError(source, where, "a finite station position x", format_number(sec.x_m));
    }
    if (i > 0 && !(sec.x_m > sections[i - 1].x_m)) {
      throw InputError(source, where,
                       "x greater than that of the previous station (" +
                           format_number(sections[i - 1].x_m) + " m)",
                       "x = " + format_number(sec.x_m) + " m");
    }
    check_half_section(sec.half_breadth_yz, source, where, "point(s) given");
    zero_width[i] = has_zero_width(sec);
    if (zero_width[i] && i > 0 && i + 1 < n) {
      throw InputError(source, where,
                       "some width at every station but the first and last (only an end can "
                       "be a knife edge)",
                       "a section of zero width");
    }
    if (girth_points == kKeepSectionPoints &&
        sec.half_breadth_yz.size() != sections[0].half_breadth_yz.size()) {
      throw InputError(source, where,
                       std::to_string(sections[0].half_breadth_yz.size()) +
                           " points, as the first station (girth_points = 0 keeps the points)",
                       std::to_string(sec.half_breadth_yz.size()) + " points");
    }
  }
  if (zero_width[0] && zero_width[n - 1] && n == 2) {
    throw InputError(source, "", "a hull with some width (a station between two knife edges)",
                     "two stations of zero width");
  }

  const std::size_t m = girth_points == kKeepSectionPoints ? sections[0].half_breadth_yz.size()
                                                           : static_cast<std::size_t>(girth_points);
  if (m > kMaxLoftGridPoints / n) {
    throw InputError(
        source, "",
        "at most " + std::to_string(kMaxLoftGridPoints) + " grid points (stations x girth points)",
        std::to_string(n) + " stations x " + std::to_string(m) + " girth points");
  }

  std::vector<std::vector<Eigen::Vector2d>> grid(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Section& sec = sections[i];
    grid[i] = girth_points == kKeepSectionPoints
                  ? sec.half_breadth_yz
                  : resample_by_girth(sec.half_breadth_yz, girth_points);
    const std::string where = station_name(sec, i);
    if (girth_points != kKeepSectionPoints) {
      check_half_section(grid[i], source, where,
                         "point(s) resampled to " + std::to_string(m) + " girth points");
    }
    if (zero_width[i]) continue;
    // Two sides meeting above the keel would pinch the surface into a non-manifold one.
    for (std::size_t k = 1; k < m; ++k) {
      if (!(grid[i][k].x() > 0.0)) {
        throw InputError(source, where,
                         "a half-breadth above zero at every girth point above the keel (the "
                         "two sides must not touch)",
                         "y = 0 at girth point " + std::to_string(k) +
                             " (z = " + format_number(grid[i][k].y()) + ")");
      }
    }
  }

  TriangleSoup soup;
  soup.reserve(4 * n * m + 2 * m);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double x0 = sections[i].x_m, x1 = sections[i + 1].x_m;
    const auto& q0 = grid[i];
    const auto& q1 = grid[i + 1];
    for (std::size_t k = 0; k + 1 < m; ++k) {
      // The quad a = (i, k), b = (i, k + 1), c = (i + 1, k + 1), d = (i + 1, k). Next to a
      // knife edge three of its corners lie on the centre plane (two keel points and a
      // knife-edge point); the diagonal is then taken through the fourth corner, since a
      // triangle lying in the centre plane would be shared with its own mirror image.
      const Eigen::Vector2d &a = q0[k], &b = q0[k + 1], &c = q1[k + 1], &d = q1[k];
      const bool diagonal_ac = !(a.x() == 0.0 && c.x() == 0.0 && (b.x() == 0.0 || d.x() == 0.0));
      // Port: girth runs up, x runs forward; up x forward = +y, outward. Starboard is the
      // mirror image, wound the other way.
      if (diagonal_ac) {
        soup.push_back({port(x0, a), port(x0, b), port(x1, c)});
        soup.push_back({port(x0, a), port(x1, c), port(x1, d)});
        soup.push_back({starboard(x0, a), starboard(x1, c), starboard(x0, b)});
        soup.push_back({starboard(x0, a), starboard(x1, d), starboard(x1, c)});
      } else {
        soup.push_back({port(x0, a), port(x0, b), port(x1, d)});
        soup.push_back({port(x0, b), port(x1, c), port(x1, d)});
        soup.push_back({starboard(x0, a), starboard(x1, d), starboard(x0, b)});
        soup.push_back({starboard(x0, b), starboard(x1, d), starboard(x1, c)});
      }
    }
    // Deck between the deck edges, normal up. At a knife edge one of them collapses.
    const auto& d0 = q0[m - 1];
    const auto& d1 = q1[m - 1];
    soup.push_back({starboard(x0, d0), starboard(x1, d1), port(x1, d1)});
    soup.push_back({starboard(x0, d0), port(x1, d1), port(x0, d0)});
  }
  if (!zero_width[0]) add_cap(grid[0], sections[0].x_m, false, soup);
  if (!zero_width[n - 1]) add_cap(grid[n - 1], sections[n - 1].x_m, true, soup);

  // The construction places shared points bit-identically, so only exact duplicates are
  // merged: a tolerance could fuse distinct points of a fine grid.
  TriangleMesh mesh = weld(soup, 0.0);
  validate_and_orient(mesh, source);
  return mesh;
}

}  // namespace dissel
