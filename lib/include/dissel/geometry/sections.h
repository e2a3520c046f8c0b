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

// Builds the closed hull surface through the stations, which must have strictly
// increasing x (at least two of them).
//
// Each half-section is first resampled to `girth_points` points (>= 2) evenly spaced in
// normalised girth, the arc length from the keel to the deck edge, so that consecutive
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
                           const std::string& source);

// The half-section resampled to `points` points evenly spaced in girth (first and last
// points kept exactly), for a section that satisfies the rules above. Throws
// std::invalid_argument (a programming error) for fewer than two points in or out.
std::vector<Eigen::Vector2d> resample_by_girth(const std::vector<Eigen::Vector2d>& half_section,
                                               int points);

}  // namespace dissel
