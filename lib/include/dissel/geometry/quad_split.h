// The diagonal that splits the wet (or dry) quadrilateral of a triangle cut by the waterline.
//
// A triangle with one vertex a on one side of the waterline and b, c on the other leaves
// the quadrilateral (ab, b, c, ac) on the far side, ab and ac the crossings of edges a-b and
// a-c, wound as the triangle. Which diagonal splits it matters wherever the pieces are used
// one by one (the double-body panels, the pressure at each piece's centroid). A fixed choice
// (always ab-c) is not mirror-invariant: the mirror image of a triangle is wound the other
// way, so its b and c change places and the fixed diagonal becomes the other one (on the
// 5514 this alone gave A12 = -3016 kg and a yaw moment at zero drift). Here the diagonal
// runs through whichever of b and c comes first in hull-frame x, then z, then |y| (b and c
// on one level of a flat end cap tie in x and z: the KVLCC2's bow cap at its waterline):
// the mirror in y = 0 keeps x, z and |y|, so a mirror-symmetric mesh at a symmetric attitude gives mirror-image
// pieces. The test reads the mesh's own vertex coordinates, never computed ones, so that
// every code path (double or Jet, reference or fast) takes the same diagonal. Only a
// triangle that is its own mirror image (b and c mirror images of each other, a triangle
// across the centre plane) has no mirror-invariant split; the lofted hulls have none.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace dissel {

// True for the diagonal ab-c (pieces (ab, b, c) and (ab, c, ac)), false for b-ac (pieces
// (ab, b, ac) and (b, c, ac)); b_hull and c_hull are the mesh vertices b and c.
inline bool split_quad_along_ab_c(const Eigen::Vector3d& b_hull, const Eigen::Vector3d& c_hull) {
  if (c_hull.x() != b_hull.x()) return c_hull.x() < b_hull.x();
  if (c_hull.z() != b_hull.z()) return c_hull.z() < b_hull.z();
  return std::abs(c_hull.y()) <= std::abs(b_hull.y());
}

}  // namespace dissel
