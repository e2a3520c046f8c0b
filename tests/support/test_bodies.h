// Closed, outward triangle meshes of smooth bodies whose potential flow is known in closed
// form (sphere, twice, and prolate spheroid), for the panel-method tests. Vertices lie on the exact
// surface, so the flat panels are inscribed and the mesh volume is slightly too small.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "dissel/geometry/mesh.h"

namespace dissel::test {

// Icosphere of the given radius about the origin: the regular icosahedron (20 faces) with
// each facet split into four `subdivisions` times (20 * 4^s facets) and the new vertices
// pushed out to the sphere. Its facets are nearly equilateral and of nearly equal size,
// which a latitude-longitude sphere is not near its poles.
inline TriangleMesh make_icosphere(double radius, int subdivisions) {
  const double g = 0.5 * (1.0 + std::sqrt(5.0));
  TriangleMesh mesh;
  mesh.vertices = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                   {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  for (auto& v : mesh.vertices) v.normalize();
  mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    // Midpoints are shared through the edge key, so the refined mesh stays closed.
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      mesh.vertices.push_back((mesh.vertices[a] + mesh.vertices[b]).normalized());
      const int id = int(mesh.vertices.size()) - 1;
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<std::array<int, 3>> refined;
    refined.reserve(mesh.triangles.size() * 4);
    for (const auto& t : mesh.triangles) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      refined.push_back({t[0], ab, ca});
      refined.push_back({t[1], bc, ab});
      refined.push_back({t[2], ca, bc});
      refined.push_back({ab, bc, ca});
    }
    mesh.triangles = std::move(refined);
  }
  for (auto& v : mesh.vertices) v *= radius;
  return mesh;
}

// Latitude-longitude sphere of the given radius about the origin, `bands` from pole to pole
// at equal steps of the polar angle and `sectors` around the z axis: the two polar bands are
// fans of triangles, every other cell a quadrilateral (an isosceles trapezoid, so planar)
// split into two triangles along a diagonal. 2 * sectors * (bands - 1) facets, which the
// panel method solves as sectors * bands panels when it merges the coplanar pairs. It is the
// mesh of Capytaine's mesh_sphere (bands = ntheta, sectors = nphi).
inline TriangleMesh make_uv_sphere(double radius, int bands, int sectors) {
  TriangleMesh mesh;
  mesh.vertices.push_back({0, 0, -radius});
  for (int i = 1; i < bands; ++i) {
    const double t = std::numbers::pi * i / bands;
    const double z = -radius * std::cos(t), r = radius * std::sin(t);
    for (int k = 0; k < sectors; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / sectors;
      mesh.vertices.push_back({r * std::cos(phi), r * std::sin(phi), z});
    }
  }
  mesh.vertices.push_back({0, 0, radius});
  const int top = int(mesh.vertices.size()) - 1;
  auto id = [&](int i, int k) { return 1 + (i - 1) * sectors + (k % sectors); };
  for (int k = 0; k < sectors; ++k) {
    mesh.triangles.push_back({0, id(1, k + 1), id(1, k)});
    for (int i = 1; i + 1 < bands; ++i) {
      mesh.triangles.push_back({id(i, k), id(i, k + 1), id(i + 1, k + 1)});
      mesh.triangles.push_back({id(i, k), id(i + 1, k + 1), id(i + 1, k)});
    }
    mesh.triangles.push_back({id(bands - 1, k), id(bands - 1, k + 1), top});
  }
  return mesh;
}

// Prolate spheroid x^2/a^2 + (y^2 + z^2)/b^2 = 1 about the origin, axis along x. The
// meridian is cut at equal steps of the eccentric angle t (x = -a cos t, r = b sin t),
// which is cosine spacing in x: rings crowd toward the tips, where the curvature is
// largest. Each tip is a single vertex with a fan of triangles (no zero-area facets).
// `stations` intervals along the axis, `sectors` around it: 2 * sectors * (stations - 1)
// facets.
// `cosine_weight` w < 1 blends the cosine spacing with a uniform one,
// x/a = -(w cos(pi s) + (1 - w)(1 - 2 s)) at s = i/stations: fewer rings at the tips.
inline TriangleMesh make_prolate_spheroid(double a, double b, int stations, int sectors,
                                          double cosine_weight = 1.0) {
  TriangleMesh mesh;
  mesh.vertices.push_back({-a, 0, 0});
  for (int i = 1; i < stations; ++i) {
    const double s = double(i) / stations;
    const double xi = cosine_weight == 1.0
                          ? -std::cos(std::numbers::pi * s)
                          : -(cosine_weight * std::cos(std::numbers::pi * s) + (1.0 - cosine_weight) * (1.0 - 2.0 * s));
    const double x = a * xi;
    const double r = cosine_weight == 1.0 ? b * std::sin(std::numbers::pi * s) : b * std::sqrt(std::max(0.0, 1.0 - xi * xi));
    for (int k = 0; k < sectors; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / sectors;
      mesh.vertices.push_back({x, r * std::cos(phi), r * std::sin(phi)});
    }
  }
  mesh.vertices.push_back({a, 0, 0});
  const int aft_tip = 0, fore_tip = int(mesh.vertices.size()) - 1;
  // Ring i (1 .. stations-1), sector k (mod sectors).
  auto id = [&](int i, int k) { return 1 + (i - 1) * sectors + (k % sectors); };
  // Going round in +phi then aft-to-fore in t, (d/dphi) x (d/dt) points outward.
  for (int k = 0; k < sectors; ++k) {
    mesh.triangles.push_back({aft_tip, id(1, k + 1), id(1, k)});
    for (int i = 1; i + 1 < stations; ++i) {
      mesh.triangles.push_back({id(i, k), id(i, k + 1), id(i + 1, k + 1)});
      mesh.triangles.push_back({id(i, k), id(i + 1, k + 1), id(i + 1, k)});
    }
    mesh.triangles.push_back({id(stations - 1, k), id(stations - 1, k + 1), fore_tip});
  }
  return mesh;
}

struct SpheroidCoefficients {
  double k1, k2, k_prime;
};

// Lamb's coefficients from methods.md ("Potential flow: closed forms").
inline SpheroidCoefficients lamb_coefficients(double a, double b) {
  const double e = std::sqrt(1.0 - b * b / (a * a));
  const double e2 = e * e, e3 = e2 * e;
  const double log_e = std::log((1.0 + e) / (1.0 - e));
  const double alpha0 = 2.0 * (1.0 - e2) / e3 * (0.5 * log_e - e);
  const double beta0 = 1.0 / e2 - (1.0 - e2) / (2.0 * e3) * log_e;
  const double d = beta0 - alpha0;
  return {alpha0 / (2.0 - alpha0), beta0 / (2.0 - beta0),
          e2 * e2 * d / ((2.0 - e2) * (2.0 * e2 - (2.0 - e2) * d))};
}

}  // namespace dissel::test
