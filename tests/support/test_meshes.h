// Small meshes with exactly known properties, built in code for the tests.
#pragma once

#include "dissel/geometry/mesh.h"

namespace dissel::test {

// A box [0, L] x [-B/2, B/2] x [0, D] (hull frame: AP at x = 0, keel at z = 0), each face
// split into n x n quads, outward winding.
inline TriangleMesh make_box(double length, double beam, double depth, int n = 1) {
  TriangleMesh mesh;
  auto add_face = [&](const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                      const Eigen::Vector3d& v) {
    // (u x v) is the outward normal.
    const int base = int(mesh.vertices.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) mesh.vertices.push_back(origin + u * (double(i) / n) + v * (double(j) / n));
    auto id = [&](int i, int j) { return base + j * (n + 1) + i; };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
  };
  const double y0 = -0.5 * beam;
  const Eigen::Vector3d ex(length, 0, 0), ey(0, beam, 0), ez(0, 0, depth);
  const Eigen::Vector3d o(0, y0, 0);
  add_face(o, ey, ex);            // bottom, normal -z
  add_face(o + ez, ex, ey);       // deck, normal +z
  add_face(o, ex, ez);            // starboard side y = -B/2, normal -y
  add_face(o + ey, ez, ex);       // port side, normal +y
  add_face(o, ez, ey);            // aft end x = 0, normal -x
  add_face(o + ex, ey, ez);       // forward end, normal +x
  // Shared edges between faces carry duplicate vertices; weld them so the mesh is closed.
  TriangleSoup soup;
  for (const auto& t : mesh.triangles)
    soup.push_back({mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]});
  return weld(soup, 1e-9);
}

}  // namespace dissel::test
