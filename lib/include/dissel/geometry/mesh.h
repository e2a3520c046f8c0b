// The hull surface as an indexed triangle mesh, in the hull frame: x forward from the aft
// perpendicular, y to port, z up from the baseline, metres. A valid hull mesh is closed
// (every edge shared by exactly two triangles), consistently oriented, and its normals
// point out of the hull (positive enclosed volume).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace dissel {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  // Vertex indices, counter-clockwise seen from outside, so that
  // (v1 - v0) x (v2 - v0) points out of the body.
  std::vector<std::array<int, 3>> triangles;
};

using TriangleSoup = std::vector<std::array<Eigen::Vector3d, 3>>;

// Merges vertices closer than `tolerance_m` (exactly coincident points always merge) and
// drops triangles that collapse onto fewer than three distinct vertices.
TriangleMesh weld(const TriangleSoup& soup, double tolerance_m);

// Enclosed volume by the divergence theorem; positive when the normals point outward.
double signed_volume(const TriangleMesh& mesh);

// Reverses the winding of every triangle.
void flip_orientation(TriangleMesh& mesh);

// Checks that the mesh is a valid hull surface and throws InputError naming `source` and
// the offending facet or edge otherwise: non-finite coordinates, degenerate facets (area
// below `min_area_m2`), edges not shared by exactly two facets (not closed / not
// manifold), inconsistent orientation. If the orientation is consistent but inward, the
// mesh is flipped so that it points outward (this is not an error).
void validate_and_orient(TriangleMesh& mesh, const std::string& source, double min_area_m2 = 1e-12);

struct BoundingBox {
  Eigen::Vector3d min, max;
};
BoundingBox bounding_box(const TriangleMesh& mesh);

}  // namespace dissel
