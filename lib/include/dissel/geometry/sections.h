// Lofting a hull surface from transverse sections, the way a lines plan describes a ship:
// each station gives its half-section (port side, y >= 0) from the keel up to the deck
// edge, and loft_sections turns the stations into a closed, outward triangle mesh that is
// symmetric about the centre plane. Offsets tables (dissel/io/offsets.h) and the analytic
// Wigley hull (dissel/geometry/wigley.h) are both built through it.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "dissel/geometry/mesh.h"

namespace dissel {

struct Section {
  double x_m = 0.0;  // station position, forward from the aft perpendicular
  // Half-section points (y >= 0 to port, z up from the baseline), from the keel point
  // (y = 0, lowest z) up to the deck edge (the last point). z never decreases; two
  // consecutive points may share a z only where the section steps outward (y increasing,
  // e.g. a flat bottom), and the last segment must rise, so that the deck edge is the
  // single highest point.
  std::vector<Eigen::Vector2d> half_breadth_yz;
  // How error messages name this station ("line 12 (x = 3.55 m)"); when empty they say
  // "station <index> (x = ... m)", counting from 0.
  std::string name;
};

// Passed as girth_points: use every section's own points as they are (all sections must
// then have the same number of points). Generators that need exact grid lines, such as
// the Wigley hull's design waterline, use it.
inline constexpr int kKeepSectionPoints = 0;

// The most grid points (stations x girth points) a loft may have: a loft this large is a
// typo or a fuzzer, not a hull (the 5415 offsets give 54 x 25), and would take gigabytes.
inline constexpr std::size_t kMaxLoftGridPoints = 1'000'000;

// How a half-section runs between its points when it is resampled by girth.
enum class SectionCurve {
  // Straight lines: the half-section is the polygon through its points, and the girth
  // points are spaced evenly along it (a corner between them is cut).
  kStraight,
  // A smooth curve through the points (what a lines plan means by its offsets), with its
  // true corners kept. Between corners (the keel point, the deck edge and both ends of
  // every run of points at one z, e.g. the flat of keel at (hb(zmin), zmin)) y and z are
  // each interpolated by a monotone piecewise cubic (Fritsch-Carlson / PCHIP slopes,
  // one-sided three-point slopes at the corners) in the chord length along the points:
  // it passes through every point, adds no wiggle (z never decreases, y does not
  // overshoot the points on either side, so a straight run stays straight) and turns
  // where the points turn. The girth points are then spread over the stretches between
  // corners in proportion to their girth (every corner is a girth point when there are
  // enough of them), evenly in girth within each stretch, and each point between corners
  // is moved off the curve, along the normal, so that the polygon holds the same area as
  // the curve on either side of it (by at most the sagitta of its chords; 2/3 of it on a
  // circle): an inscribed polygon would lose the sagitta of every chord (c^3 / 12R per
  // chord of length c on radius R), which on a round bilge at 25 points is about 0.2 % of
  // the section. A straight section (a box) is lofted exactly; kKeepSectionPoints ignores
  // the curve.
  kSmooth,
};

// Builds the closed hull surface through the stations, which must have strictly
// increasing x (at least two of them).
//
// Each half-section is first resampled to `girth_points` points (>= 2) along its girth,
// the arc length from the keel to the deck edge, by `curve` (above), so that consecutive
// stations are joined point for point even when their tables differ. The port side
// (y >= 0) and its mirror, the starboard side, are then grids of quads (two triangles
// each) between consecutive stations; the keel points are shared by both sides, and a
// flat deck spans the two deck edges between consecutive stations. An end station of
// zero width is a knife edge (its port and starboard points coincide); any other end
// station is closed by a transverse cap triangulated in horizontal strips: a triangle at
// the keel, then a quad between consecutive girth levels. Coincident points are merged
// with weld() and the result is checked with validate_and_orient().
//
// Throws InputError(source, <station name>, ...) for a section that breaks the rules
// above, for a station other than the first and last having zero width, or for a
// resampled point other than the keel lying on the centre plane (the two sides would
// touch), for more than kMaxLoftGridPoints grid points; and InputError(source, ...) from
// validate_and_orient for what these checks miss.
TriangleMesh loft_sections(const std::vector<Section>& sections, int girth_points,
                           const std::string& source, SectionCurve curve = SectionCurve::kStraight);

// The half-section resampled to `points` points evenly spaced in girth along its polygon
// (first and last points kept exactly), for a section that satisfies the rules above.
// Throws std::invalid_argument (a programming error) for fewer than two points in or out.
std::vector<Eigen::Vector2d> resample_by_girth(const std::vector<Eigen::Vector2d>& half_section,
                                               int points);

// The half-section resampled to `points` points along its smooth curve, as
// SectionCurve::kSmooth describes: the keel point, the deck edge and (given at least one
// more point than there are stretches between corners) every corner kept exactly, the
// points between them placed for equal area. Where that placement would break the rules
// above (a point pushed across its neighbour's z, or onto the centre plane), the points
// are left on the curve; where the curve itself would (rounding on a degenerate section),
// the polygon is resampled with resample_by_girth. Throws std::invalid_argument for fewer
// than two points in or out.
std::vector<Eigen::Vector2d> resample_smooth(const std::vector<Eigen::Vector2d>& half_section,
                                             int points);

}  // namespace dissel
