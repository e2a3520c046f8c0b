// Exact integrals over the part of a closed hull mesh that lies below the calm free
// surface z_earth = 0, for any placement of the hull. This is the hot path of every
// simulation step, so it is templated on the scalar (double or ceres::Jet) and allocates
// nothing once its workspace has grown.
//
// How: each facet is clipped along the waterline (a facet cut by the plane contributes its
// submerged triangle or quadrilateral, never all or nothing). Volume integrals are turned
// into surface integrals by the divergence theorem with fields whose flux through the
// waterplane cap vanishes (F = (0, 0, z f)), so the cap never has to be built; waterplane
// integrals are the negative of the wetted-surface flux of (0, 0, f). All integrands are at
// most quadratic on a flat facet, so the edge-midpoint rule is exact.
#pragma once

#include <vector>

#include "dissel/core/frames.h"
#include "dissel/core/scalar.h"
#include "dissel/geometry/mesh.h"

namespace dissel {

// All quantities in earth-frame coordinates (x_e, y_e, z_e), metres.
template <typename T>
struct SubmergedIntegrals {
  T volume = T(0.0);                           // integral of dV
  Vector3<T> volume_moment = Vector3<T>::Zero();  // integral of (x, y, z) dV
  T wetted_area = T(0.0);
  T waterplane_area = T(0.0);
  Vector2<T> waterplane_moment = Vector2<T>::Zero();  // integral of (x, y) dA over the cap
  T waterplane_xx = T(0.0), waterplane_xy = T(0.0), waterplane_yy = T(0.0);  // about the origin

  Vector3<T> centre_of_buoyancy() const { return volume_moment / volume; }
  Vector2<T> centre_of_flotation() const { return waterplane_moment / waterplane_area; }
};

namespace detail {

// Adds the contribution of one fully submerged triangle (earth coordinates).
template <typename T>
inline void accumulate_triangle(const Vector3<T>& a, const Vector3<T>& b, const Vector3<T>& c,
                                SubmergedIntegrals<T>& out) {
  using std::sqrt;
  const Vector3<T> area_vector = T(0.5) * (b - a).cross(c - a);
  const Vector3<T> m0 = T(0.5) * (a + b), m1 = T(0.5) * (b + c), m2 = T(0.5) * (c + a);
  const T w = area_vector.z() / T(3.0);  // weight of each midpoint in the integral of f n_z dA
  const T z_sum = m0.z() + m1.z() + m2.z();
  out.volume += w * z_sum;
  out.volume_moment.x() += w * (m0.x() * m0.z() + m1.x() * m1.z() + m2.x() * m2.z());
  out.volume_moment.y() += w * (m0.y() * m0.z() + m1.y() * m1.z() + m2.y() * m2.z());
  out.volume_moment.z() += w * T(0.5) * (m0.z() * m0.z() + m1.z() * m1.z() + m2.z() * m2.z());
  out.wetted_area += area_vector.norm();
  out.waterplane_area -= area_vector.z();
  out.waterplane_moment.x() -= w * (m0.x() + m1.x() + m2.x());
  out.waterplane_moment.y() -= w * (m0.y() + m1.y() + m2.y());
  out.waterplane_xx -= w * (m0.x() * m0.x() + m1.x() * m1.x() + m2.x() * m2.x());
  out.waterplane_xy -= w * (m0.x() * m0.y() + m1.x() * m1.y() + m2.x() * m2.y());
  out.waterplane_yy -= w * (m0.y() * m0.y() + m1.y() * m1.y() + m2.y() * m2.y());
}

// The point where edge (a, b) crosses z = 0; a and b are on opposite sides.
template <typename T>
inline Vector3<T> waterline_crossing(const Vector3<T>& a, const Vector3<T>& b) {
  const T s = a.z() / (a.z() - b.z());
  return a + s * (b - a);
}

}  // namespace detail

// Workspace reused across calls, so that the time loop allocates nothing.
template <typename T>
struct SubmergedWorkspace {
  std::vector<Vector3<T>> earth_vertices;
};

template <typename T>
SubmergedIntegrals<T> integrate_submerged(const TriangleMesh& mesh, const Placement<T>& placement,
                                          SubmergedWorkspace<T>& workspace) {
  auto& pe = workspace.earth_vertices;
  pe.resize(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    pe[i] = placement.rotation * mesh.vertices[i].cast<T>() + placement.translation;
  }
  SubmergedIntegrals<T> out;
  for (const auto& tri : mesh.triangles) {
    const Vector3<T>& p0 = pe[tri[0]];
    const Vector3<T>& p1 = pe[tri[1]];
    const Vector3<T>& p2 = pe[tri[2]];
    const bool w0 = value_of(p0.z()) < 0.0, w1 = value_of(p1.z()) < 0.0,
               w2 = value_of(p2.z()) < 0.0;
    const int wet_count = int(w0) + int(w1) + int(w2);
    if (wet_count == 0) continue;
    if (wet_count == 3) {
      detail::accumulate_triangle(p0, p1, p2, out);
      continue;
    }
    // Rotate the vertex order (keeping the winding) so that the odd vertex comes first.
    const Vector3<T>* a = &p0;
    const Vector3<T>* b = &p1;
    const Vector3<T>* c = &p2;
    const bool odd_is_wet = wet_count == 1;
    if (w0 != odd_is_wet) {
      if (w1 == odd_is_wet) {
        a = &p1, b = &p2, c = &p0;
      } else {
        a = &p2, b = &p0, c = &p1;
      }
    }
    const Vector3<T> ab = detail::waterline_crossing(*a, *b);
    const Vector3<T> ac = detail::waterline_crossing(*a, *c);
    if (odd_is_wet) {
      detail::accumulate_triangle(*a, ab, ac, out);
    } else {
      detail::accumulate_triangle(ab, *b, *c, out);
      detail::accumulate_triangle(ab, *c, ac, out);
    }
  }
  return out;
}

template <typename T>
SubmergedIntegrals<T> integrate_submerged(const TriangleMesh& mesh, const Placement<T>& placement) {
  SubmergedWorkspace<T> workspace;
  return integrate_submerged(mesh, placement, workspace);
}

}  // namespace dissel
