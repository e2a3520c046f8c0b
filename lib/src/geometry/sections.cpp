#include "dissel/geometry/sections.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <queue>
#include <stdexcept>
#include <utility>

#include "dissel/core/error.h"
#include "dissel/io/text.h"

namespace dissel {
namespace {

constexpr int kMaxGirthPoints = 100'000;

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

// Port and starboard points of a girth level. y = 0 is written as +0.0 on both sides so
// that the keel and knife-edge points of both sides are bit-identical and weld exactly.
Eigen::Vector3d port(double x, const Eigen::Vector2d& q) {
  return {x, q.x() == 0.0 ? 0.0 : q.x(), q.y()};
}
Eigen::Vector3d starboard(double x, const Eigen::Vector2d& q) {
  return {x, q.x() == 0.0 ? 0.0 : -q.x(), q.y()};
}

// The point of the centre plane at the height of girth level q (the axis of the mirror).
Eigen::Vector3d centre(double x, const Eigen::Vector2d& q) { return {x, 0.0, q.y()}; }

// The transverse cap of an end station, in horizontal strips between girth levels. Where
// the section has a flat run (several points at one z, stepping outward), the strip above
// it has the whole run as its lower side, so the run's points are fanned from the strip's
// upper corners; elsewhere a strip is the quad (or, at the keel, the triangle) between two
// levels. The part of a strip between the two innermost points is split on the centre
// plane, with its points on y = 0 at both levels, so that the starboard triangles are the
// port ones mirrored, facet for facet: a diagonal across the centre line would make a
// symmetric section give an asymmetric mesh (and an asymmetric flow). Each triangle is
// wound so that its normal points along -x (aft end) or +x.
void add_cap(const std::vector<Eigen::Vector2d>& q, double x, bool forward_end,
             TriangleSoup& soup) {
  auto emit = [&](const Eigen::Vector3d& a, Eigen::Vector3d b, Eigen::Vector3d c) {
    const double nx = (b - a).y() * (c - a).z() - (b - a).z() * (c - a).y();
    if ((nx > 0.0) != forward_end) std::swap(b, c);
    soup.push_back({a, b, c});
  };
  auto s = [&](std::size_t k) { return starboard(x, q[k]); };
  auto p = [&](std::size_t k) { return port(x, q[k]); };
  auto o = [&](std::size_t k) { return centre(x, q[k]); };
  const std::size_t m = q.size();
  std::size_t a = 0;  // first point of the current level (a run of points at one z)
  for (;;) {
    std::size_t b = a;
    while (b + 1 < m && q[b + 1].y() == q[a].y()) ++b;
    if (b + 1 >= m) break;  // the deck edge: the deck closes it
    const std::size_t c = b + 1;
    for (std::size_t j = b; j > a; --j) emit(s(c), s(j), s(j - 1));
    if (q[a].x() > 0.0) {  // at the keel s(a), o(a) and p(a) coincide
      emit(o(c), o(a), s(a));
      emit(o(c), o(a), p(a));
    }
    emit(o(c), s(a), s(c));
    emit(o(c), p(a), p(c));
    for (std::size_t j = a; j < b; ++j) emit(p(c), p(j), p(j + 1));
    a = c;
  }
}

// ---- The smooth half-section (SectionCurve::kSmooth) ----

using Point = Eigen::Vector2d;

// Slopes of the monotone piecewise cubic through (t[j], v[j]), t strictly increasing
// (Fritsch-Carlson in the form of Fritsch-Butland / Brodlie, as PCHIP): zero where the
// data turn (a local extremum stays where the points put it), otherwise the weighted
// harmonic mean of the neighbouring secants, so that each cubic stays between the values
// at its ends. At the two ends the one-sided three-point slope, set to zero if its sign
// disagrees with the end secant and limited to three times it where the data turn next
// to the end (Moler's end conditions); two points give the straight line.
void monotone_slopes(const std::vector<double>& t, const std::vector<double>& v,
                     std::vector<double>& m) {
  const std::size_t n = t.size();
  m.assign(n, 0.0);
  if (n < 2) return;
  std::vector<double> d(n - 1);
  for (std::size_t j = 0; j + 1 < n; ++j) d[j] = (v[j + 1] - v[j]) / (t[j + 1] - t[j]);
  if (n == 2) {
    m[0] = m[1] = d[0];
    return;
  }
  for (std::size_t j = 1; j + 1 < n; ++j) {
    const bool same_sign = (d[j - 1] > 0.0 && d[j] > 0.0) || (d[j - 1] < 0.0 && d[j] < 0.0);
    if (!same_sign) continue;
    const double h0 = t[j] - t[j - 1], h1 = t[j + 1] - t[j];
    const double w1 = 2.0 * h1 + h0, w2 = h1 + 2.0 * h0;
    m[j] = (w1 + w2) / (w1 / d[j - 1] + w2 / d[j]);
  }
  auto end_slope = [](double h0, double h1, double d0, double d1) {
    const double s = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if (!(s * d0 > 0.0)) return 0.0;
    if (!(d0 * d1 > 0.0) && std::fabs(s) > 3.0 * std::fabs(d0)) return 3.0 * d0;
    return s;
  };
  m[0] = end_slope(t[1] - t[0], t[2] - t[1], d[0], d[1]);
  m[n - 1] = end_slope(t[n - 1] - t[n - 2], t[n - 2] - t[n - 3], d[n - 2], d[n - 3]);
}

double hermite(double u, double h, double a, double ma, double b, double mb) {
  const double u2 = u * u, u3 = u2 * u;
  return (2.0 * u3 - 3.0 * u2 + 1.0) * a + (u3 - 2.0 * u2 + u) * h * ma +
         (3.0 * u2 - 2.0 * u3) * b + (u3 - u2) * h * mb;
}

// One stretch of the half-section between two corners: the cubic through its points,
// parametrised by the chord length t along them.
struct Stretch {
  std::vector<double> t, y, z, my, mz;
  // The point at parameter tau = segment index + fraction (0 <= tau <= segments).
  Point at(double tau) const {
    const std::size_t segments = t.size() - 1;
    std::size_t j = static_cast<std::size_t>(std::fmax(0.0, std::floor(tau)));
    if (j >= segments) j = segments - 1;
    const double u = std::fmin(1.0, std::fmax(0.0, tau - static_cast<double>(j)));
    const double h = t[j + 1] - t[j];
    return {hermite(u, h, y[j], my[j], y[j + 1], my[j + 1]),
            hermite(u, h, z[j], mz[j], z[j + 1], mz[j + 1])};
  }
};

// The smooth half-section, with a dense polyline along it (kSubdivisions chords per
// segment between points) for its girth, for finding a girth on it and for areas.
class SmoothSection {
 public:
  explicit SmoothSection(const std::vector<Point>& p) {
    const std::size_t n = p.size();
    std::vector<bool> corner(n, false);
    corner.front() = corner.back() = true;
    for (std::size_t j = 1; j < n; ++j) {
      if (p[j].y() == p[j - 1].y()) corner[j] = corner[j - 1] = true;
    }
    add_dense(p[0], 0, 0.0);
    for (std::size_t a = 0; a + 1 < n;) {
      std::size_t b = a + 1;
      if (p[b].y() != p[a].y()) {
        while (!corner[b]) ++b;
      }
      Stretch s;
      for (std::size_t j = a; j <= b; ++j) {
        s.t.push_back(j == a ? 0.0 : s.t.back() + (p[j] - p[j - 1]).norm());
        s.y.push_back(p[j].x());
        s.z.push_back(p[j].y());
      }
      monotone_slopes(s.t, s.y, s.my);
      monotone_slopes(s.t, s.z, s.mz);
      const std::size_t index = stretches_.size();
      const int sub = b - a == 1 ? 1 : kSubdivisions;  // a lone segment is straight
      for (std::size_t j = 0; j + a < b; ++j) {
        for (int k = 1; k <= sub; ++k) {
          const double tau = static_cast<double>(j) + static_cast<double>(k) / sub;
          add_dense(k == sub ? p[a + j + 1] : s.at(tau), index, tau);
        }
      }
      stretches_.push_back(std::move(s));
      corner_girth_.push_back(girth_.back());
      corner_point_.push_back(p[b]);
      a = b;
    }
  }

  double girth() const { return girth_.back(); }
  // Girth from the keel of every corner after the keel, ending with the deck edge (the
  // ends of the stretches), and the corners themselves.
  const std::vector<double>& corner_girths() const { return corner_girth_; }
  const std::vector<Point>& corners() const { return corner_point_; }

  // The point of the curve at girth g (clamped to the curve).
  Point at_girth(double g) const {
    std::size_t i = static_cast<std::size_t>(std::lower_bound(girth_.begin(), girth_.end(), g) -
                                             girth_.begin());
    if (i == 0) return dense_.front();
    if (i >= dense_.size()) return dense_.back();
    const double len = girth_[i] - girth_[i - 1];
    const double f = len > 0.0 ? std::fmin(1.0, std::fmax(0.0, (g - girth_[i - 1]) / len)) : 1.0;
    // The dense point before i may end the previous stretch: it is then tau = 0 of this one.
    const double tau0 = stretch_[i - 1] == stretch_[i] ? tau_[i - 1] : 0.0;
    return stretches_[stretch_[i]].at(tau0 + f * (tau_[i] - tau0));
  }

  // Between the curve from girth g0 to g1 and the chord from a = at_girth(g0) to
  // b = at_girth(g1): the area, positive where the curve lies to the right of a -> b,
  // outside the hull (the half-section runs up from the keel with the hull on its left),
  // and the largest distance of the curve from the chord's line (its sagitta).
  struct Bulge {
    double area = 0.0;
    double sagitta = 0.0;
  };
  Bulge bulge(double g0, double g1, const Point& a, const Point& b) const {
    Bulge out;
    const Point chord = b - a;
    const double len = chord.norm();
    double twice = 0.0;
    Point prev = a;
    auto i = static_cast<std::size_t>(std::upper_bound(girth_.begin(), girth_.end(), g0) -
                                      girth_.begin());
    for (; i < dense_.size() && girth_[i] < g1; ++i) {
      twice += prev.x() * dense_[i].y() - dense_[i].x() * prev.y();
      prev = dense_[i];
      if (len > 0.0) {
        const Point r = dense_[i] - a;
        out.sagitta =
            std::fmax(out.sagitta, std::fabs(chord.x() * r.y() - chord.y() * r.x()) / len);
      }
    }
    twice += prev.x() * b.y() - b.x() * prev.y();
    twice += b.x() * a.y() - a.x() * b.y();
    out.area = 0.5 * twice;
    return out;
  }

 private:
  static constexpr int kSubdivisions = 16;

  void add_dense(const Point& q, std::size_t stretch, double tau) {
    girth_.push_back(dense_.empty() ? 0.0 : girth_.back() + (q - dense_.back()).norm());
    dense_.push_back(q);
    stretch_.push_back(stretch);
    tau_.push_back(tau);
  }

  std::vector<Stretch> stretches_;
  std::vector<Point> dense_;
  std::vector<double> girth_;  // along the dense polyline
  std::vector<std::size_t> stretch_;
  std::vector<double> tau_;
  std::vector<double> corner_girth_;
  std::vector<Point> corner_point_;
};

// The rules of sections.h as a test, for choosing between resamplings.
bool follows_rules(const std::vector<Point>& p) {
  bool zero_width = true;
  for (const auto& q : p) {
    if (!q.allFinite() || q.x() < 0.0) return false;
    if (q.x() != 0.0) zero_width = false;
  }
  if (p.size() < 2 || p[0].x() != 0.0) return false;
  for (std::size_t j = 1; j < p.size(); ++j) {
    const double dz = p[j].y() - p[j - 1].y();
    if (dz < 0.0 || (dz == 0.0 && (j + 1 == p.size() || !(p[j].x() > p[j - 1].x())))) {
      return false;
    }
    if (!zero_width && !(p[j].x() > 0.0)) return false;
  }
  return true;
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

std::vector<Eigen::Vector2d> resample_smooth(const std::vector<Eigen::Vector2d>& half_section,
                                             int points) {
  const auto& p = half_section;
  if (p.size() < 2 || points < 2) {
    throw std::invalid_argument("resample_smooth needs at least two points in and out");
  }
  for (const auto& q : p) {
    if (!q.allFinite()) return resample_by_girth(p, points);  // the loft reports it
  }
  const SmoothSection curve(p);
  const double total = curve.girth();
  const std::vector<double>& corners = curve.corner_girths();
  const std::size_t intervals = static_cast<std::size_t>(points) - 1;
  const std::size_t stretches = corners.size();
  if (!std::isfinite(total)) return resample_by_girth(p, points);

  // The girth of every output point, and which of them are corners (kept, never moved).
  std::vector<double> g(intervals + 1);
  std::vector<bool> fixed(intervals + 1, false);
  fixed.front() = fixed.back() = true;
  std::vector<std::size_t> corner_at;  // the output index of each stretch's end
  if (intervals >= stretches) {
    // Every stretch gets one interval, then each further one goes to the stretch whose
    // intervals are longest (the spacing is as even as the corners allow).
    std::vector<std::size_t> share(stretches, 1);
    auto length = [&](std::size_t j) { return corners[j] - (j == 0 ? 0.0 : corners[j - 1]); };
    std::priority_queue<std::pair<double, std::size_t>> longest;
    for (std::size_t j = 0; j < stretches; ++j) longest.push({length(j), j});
    for (std::size_t r = stretches; r < intervals; ++r) {
      const std::size_t j = longest.top().second;
      longest.pop();
      ++share[j];
      longest.push({length(j) / static_cast<double>(share[j]), j});
    }
    std::size_t k = 0;
    for (std::size_t j = 0; j < stretches; ++j) {
      const double g0 = j == 0 ? 0.0 : corners[j - 1];
      for (std::size_t i = 0; i < share[j]; ++i) {
        g[k++] = g0 + length(j) * static_cast<double>(i) / static_cast<double>(share[j]);
      }
      fixed[k] = true;
      corner_at.push_back(k);
    }
  } else {  // too few points to keep every corner: evenly in girth
    for (std::size_t k = 0; k <= intervals; ++k) {
      g[k] = total * static_cast<double>(k) / static_cast<double>(intervals);
    }
  }
  g.back() = total;

  std::vector<Point> on_curve(intervals + 1);
  for (std::size_t k = 0; k <= intervals; ++k) on_curve[k] = curve.at_girth(g[k]);
  on_curve.front() = p.front();
  on_curve.back() = p.back();
  // The corners exactly as given (at_girth reaches them only to rounding).
  for (std::size_t j = 0; j < corner_at.size(); ++j) on_curve[corner_at[j]] = curve.corners()[j];
  if (!follows_rules(on_curve) && follows_rules(p)) return resample_by_girth(p, points);

  // Equal area: vertex k, moved by d along the unit normal n of the chord between its
  // neighbours, adds |q[k+1] - q[k-1]| d / 2 to the polygon; it takes half of the area
  // between the curve and each of its two chords (all of it where the neighbour is a
  // corner, which does not move). On a circle d is 2/3 of a chord's sagitta; d is never
  // more than the larger sagitta of the two chords, so that where there are too few points
  // for the curve a vertex does not stand out from it further than the curve stands out
  // from its chords.
  std::vector<SmoothSection::Bulge> bulge(intervals);
  for (std::size_t k = 0; k < intervals; ++k) {
    bulge[k] = curve.bulge(g[k], g[k + 1], on_curve[k], on_curve[k + 1]);
  }
  std::vector<Point> out = on_curve;
  for (std::size_t k = 1; k < intervals; ++k) {
    if (fixed[k]) continue;
    const double area =
        (fixed[k - 1] ? 1.0 : 0.5) * bulge[k - 1].area + (fixed[k + 1] ? 1.0 : 0.5) * bulge[k].area;
    const Point across = on_curve[k + 1] - on_curve[k - 1];
    const double len = across.norm();
    if (!(len > 0.0)) continue;
    const double limit = std::fmax(bulge[k - 1].sagitta, bulge[k].sagitta);
    const double d = std::fmin(limit, std::fmax(-limit, 2.0 * area / len));
    const Point normal(across.y() / len, -across.x() / len);  // to the right: outward
    out[k] = on_curve[k] + d * normal;
  }
  return follows_rules(out) ? out : on_curve;
}

TriangleMesh loft_sections(const std::vector<Section>& sections, int girth_points,
                           const std::string& source, SectionCurve curve) {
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
    if (girth_points == kKeepSectionPoints) {
      grid[i] = sec.half_breadth_yz;
    } else if (curve == SectionCurve::kSmooth) {
      grid[i] = resample_smooth(sec.half_breadth_yz, girth_points);
    } else {
      grid[i] = resample_by_girth(sec.half_breadth_yz, girth_points);
    }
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
  soup.reserve(4 * n * m + 4 * n + 4 * m);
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
    // Split on the centre line (points at y = 0), so that starboard mirrors port; where a
    // deck edge is a knife edge its centre point is the edge itself.
    const Eigen::Vector3d c0 = centre(x0, d0), c1 = centre(x1, d1);
    if (d0.x() > 0.0) {
      soup.push_back({c0, c1, port(x0, d0)});
      soup.push_back({c0, starboard(x0, d0), c1});
    }
    if (d1.x() > 0.0) {
      soup.push_back({c1, port(x1, d1), port(x0, d0)});
      soup.push_back({c1, starboard(x0, d0), starboard(x1, d1)});
    }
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
