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
// drops triangles that collapse onto fewer than three distinct vertices. A point joins the
// nearest vertex already kept within the tolerance (in soup order), so a chain of points
// each close to the next is not pulled into one; a tolerance <= 0 merges exact
// coincidences only. Expected O(N) time through a hash grid of cells of that size.
TriangleMesh weld(const TriangleSoup& soup, double tolerance_m);

// Enclosed volume by the divergence theorem; positive when the normals point outward.
double signed_volume(const TriangleMesh& mesh);

// Reverses the winding of every triangle.
void flip_orientation(TriangleMesh& mesh);

// Checks that the mesh is a valid hull surface and throws InputError naming `source` and
// the offending facet or edge otherwise: non-finite coordinates, degenerate facets (area
// below `min_area_m2`), edges not shared by exactly two facets (not closed / not
// manifold), inconsistent orientation. If the orientation is consistent but inward, the
// mesh is flipped so that it points outward (this is not an error); orientation is decided
// for each connected body separately. Messages number facets from 1 in `triangles` order
// ("facet 3") and name edges by the coordinates of their two vertices. A closed mesh that
// encloses no positive volume (two facets back to back) is an error too.
void validate_and_orient(TriangleMesh& mesh, const std::string& source, double min_area_m2 = 1e-12);

struct BoundingBox {
  Eigen::Vector3d min, max;
};
// Of all vertices; for a mesh without vertices min = +inf and max = -inf (an empty box).
BoundingBox bounding_box(const TriangleMesh& mesh);

}  // namespace dissel
