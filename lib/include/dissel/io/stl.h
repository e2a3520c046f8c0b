// Reading hull surfaces from STL files, ASCII or binary. The parser turns bytes into a
// triangle soup and reports every fault as an InputError with a line (ASCII) or facet
// (binary) number; load_stl_mesh then welds the soup and checks that it is a closed,
// outward hull surface. Facet normals stored in the file are ignored: the vertex order
// defines the orientation, and validate_and_orient fixes an inward one.
#pragma once

#include <string>
#include <string_view>

#include "dissel/geometry/mesh.h"

namespace dissel {

// Parses an STL held in memory; `source` names it in error messages. The file is binary
// when its size is exactly 84 + 50 * N bytes for the facet count N stored at byte 80 (a
// binary header may itself begin with "solid"); otherwise it is ASCII if it begins with
// "solid" (keywords are case-insensitive, several solids may follow each other), else it
// is read as a binary file of the wrong size and rejected. Coordinates must be finite.
// Throws InputError for an empty, truncated or malformed file.
TriangleSoup parse_stl(std::string_view bytes, const std::string& source);

// Reads and parses an STL file; an unreadable file throws InputError.
TriangleSoup read_stl(const std::string& path);

// read_stl, then weld(soup, weld_tolerance_m), then validate_and_orient(mesh, path): the
// result is closed and points outward, or an InputError names the facet or edge at fault.
TriangleMesh load_stl_mesh(const std::string& path, double weld_tolerance_m = 1e-6);

}  // namespace dissel
