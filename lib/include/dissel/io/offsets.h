// Hull offsets tables: the naval architect's table of half-breadths at stations and
// waterlines, read from CSV and lofted into a closed hull mesh. The format (see
// data/hulls/dtmb5415_offsets.csv) is one row per station with its x, the lowest and
// highest z of its section, then the half-breadth at every waterline named in the header.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dissel/geometry/mesh.h"
#include "dissel/geometry/sections.h"

namespace dissel {

struct OffsetsTable {
  std::string source;                  // file path (or description) used in messages
  std::vector<std::string> comments;   // the '#' lines (source, units), '#' and one space dropped
  std::vector<double> waterlines_z_m;  // from the header, strictly increasing
  struct Station {
    double x_m = 0.0;     // forward from the aft perpendicular
    double zmin_m = 0.0;  // the keel point of the section (y = 0)
    double zmax_m = 0.0;  // the deck edge
    // One entry per waterline; empty where the section has no hull at that height.
    std::vector<std::optional<double>> half_breadth_m;
    int line = 0;  // 1-based line in the source, for messages
  };
  std::vector<Station> stations;  // strictly increasing x
};

// Parses an offsets table. The header must be `x_m,zmin_m,zmax_m,hb_z<z>,...` (at least one
// waterline column, z strictly increasing; `<z>` in metres, e.g. hb_z6.15); '#' lines are
// comments and blank lines are skipped (see dissel/io/csv.h for the cell rules). Every row
// needs x, zmin and zmax; a half-breadth cell is empty or a number >= 0 whose waterline
// lies in [zmin, zmax]. There must be at least two stations, with x strictly increasing.
// Every fault throws InputError(source, "line L, column NAME", expected, found).
OffsetsTable parse_offsets_csv(std::string_view text, const std::string& source);

// Reads and parses an offsets file; an unreadable file throws InputError.
OffsetsTable read_offsets_csv(const std::string& path);

// The half-section of every station: the keel point (0, zmin); then (hb, z) for every
// waterline zmin < z < zmax that has a value (and for a waterline at exactly zmin with a
// value > 0: a flat bottom); then the deck edge (hb_top, zmax), where hb_top is the last
// half-breadth given, so the side is held vertical from the highest waterline to the deck.
// A station with no value at all has zero width (a knife edge at an end of the hull).
// Sections are named "line L (x = X m)" for messages.
std::vector<Section> sections_from_offsets(const OffsetsTable& table);

// loft_sections(sections_from_offsets(table), girth_points, table.source, curve): a
// closed, outward hull mesh, or an InputError naming the station (by its line) or the
// mesh fault. The offsets are points on the smooth lines of the hull, so by default the
// sections are lofted as smooth curves through them (SectionCurve::kSmooth: a round
// bilge sampled at waterlines 0.25-0.5 m apart is not cut by chords), keeping the flat of
// keel, steps and deck edge as corners; SectionCurve::kStraight lofts the polygons.
TriangleMesh mesh_from_offsets(const OffsetsTable& table, int girth_points,
                               SectionCurve curve = SectionCurve::kSmooth);

}  // namespace dissel
