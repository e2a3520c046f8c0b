// Constant-strength source panels on a closed triangle mesh (Hess & Smith 1964), with the
// exact flat-triangle influence of Newman (1986), a quadrupole far field, and a mean-
// curvature correction of the self term (docs/panel-method.md).
#include "dissel/hydro/panel_method.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dissel/core/dense_solve.h"
#include "dissel/core/error.h"
#include "parallel_for.h"

namespace dissel {

namespace {

constexpr double kFourPi = 4.0 * std::numbers::pi;

using Triangle = std::array<Eigen::Vector3d, 3>;

Triangle triangle_of(const TriangleMesh& mesh, int k) {
  const auto& t = mesh.triangles[k];
  return {mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]};
}

double diameter(const Triangle& tri) {
  return std::max({(tri[1] - tri[0]).norm(), (tri[2] - tri[1]).norm(), (tri[0] - tri[2]).norm()});
}

}  // namespace

SourceInfluence source_triangle_exact(const Triangle& tri, const Eigen::Vector3d& p) {
  const Eigen::Vector3d raw_normal = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
  const Eigen::Vector3d n = raw_normal.normalized();
  const std::array<Eigen::Vector3d, 3> a = {tri[0] - p, tri[1] - p, tri[2] - p};
  const std::array<double, 3> r = {a[0].norm(), a[1].norm(), a[2].norm()};
  const double h = -a[0].dot(n);  // signed height of p above the panel plane

  // Edge terms. Per edge, L = ln((ra + rb + s)/(ra + rb - s)) is the integral of 1/r along
  // the edge; the in-plane divergence theorem turns the area integrals into sums of it.
  double edge_potential = 0.0;
  Eigen::Vector3d edge_velocity = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const int l = (k + 1) % 3;
    const Eigen::Vector3d edge = tri[l] - tri[k];
    const double s = edge.norm();
    const double sum = r[k] + r[l];
    const double gap = sum - s;
    // On the edge itself the logarithm diverges; there d = 0, so the potential term has
    // the limit 0 and the (singular) velocity term is left out rather than made NaN.
    if (gap <= 1e-14 * s) continue;
    const double log_term = std::log((sum + s) / gap);
    const Eigen::Vector3d m = edge.cross(n) / s;  // in-plane, out of the triangle
    edge_potential += a[k].dot(m) * log_term;
    edge_velocity += m * log_term;
  }

  // Signed solid angle (Van Oosterom & Strackee 1983), with the sign of h. The triple
  // product a0.(a1 x a2) equals -2 * area * h, hence the minus sign.
  const double triple = a[0].dot(a[1].cross(a[2]));
  const double denom =
      r[0] * r[1] * r[2] + a[0].dot(a[1]) * r[2] + a[0].dot(a[2]) * r[1] + a[1].dot(a[2]) * r[0];
  double solid_angle = -2.0 * std::atan2(triple, denom);
  // In the plane of the panel and inside it, the round-off sign of h would choose between
  // +2 pi and -2 pi: take the side the normal points to (the fluid, for an outward mesh).
  if (std::abs(h) <= 1e-12 * std::sqrt(raw_normal.norm()) && denom < 0.0)
    solid_angle = 2.0 * std::numbers::pi;

  SourceInfluence out;
  out.potential = -(edge_potential - h * solid_angle) / kFourPi;
  out.velocity = (edge_velocity + solid_angle * n) / kFourPi;
  return out;
}

namespace {

// The far-field expansion from the panel's moments: 1/|R - d| = 1/R + R.d/R^3 +
// (3 (R.d)^2 - R^2 d^2)/(2 R^5) + ..., integrated over d.
SourceInfluence far_from_moments(const SourcePanel& panel, const Eigen::Vector3d& p) {
  const double area = panel.area, tr = panel.second_moment_trace;
  const Eigen::Matrix3d& q = panel.second_moment;
  const Eigen::Vector3d big_r = p - panel.centroid;
  const double r2 = big_r.squaredNorm();
  const double r1 = std::sqrt(r2);
  const double r3 = r2 * r1, r5 = r3 * r2, r7 = r5 * r2;
  const Eigen::Vector3d qr = q * big_r;
  const double rqr = big_r.dot(qr);
  const double integral = area / r1 + 0.5 * (3.0 * rqr / r5 - tr / r3);
  const Eigen::Vector3d gradient =
      -area * big_r / r3 + 0.5 * (6.0 * qr / r5 - 15.0 * rqr * big_r / r7 + 3.0 * tr * big_r / r5);

  SourceInfluence out;
  out.potential = -integral / kFourPi;
  out.velocity = -gradient / kFourPi;
  return out;
}

}  // namespace

SourcePanel source_panel(const Triangle& tri, double far_field_ratio) {
  SourcePanel panel;
  panel.triangle = tri;
  panel.centroid = (tri[0] + tri[1] + tri[2]) / 3.0;
  panel.area = 0.5 * (tri[1] - tri[0]).cross(tri[2] - tri[0]).norm();
  // Second moment about the centroid: integral of d d^T dS = area/12 * sum d_k d_k^T.
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  for (const auto& v : tri) q += (v - panel.centroid) * (v - panel.centroid).transpose();
  q *= panel.area / 12.0;
  panel.second_moment = q;
  panel.second_moment_trace = q.trace();
  const double limit = far_field_ratio * diameter(tri);
  panel.far_limit_squared = limit * limit;
  return panel;
}

SourceInfluence source_triangle(const SourcePanel& panel, const Eigen::Vector3d& p) {
  if ((p - panel.centroid).squaredNorm() > panel.far_limit_squared)
    return far_from_moments(panel, p);
  return source_triangle_exact(panel.triangle, p);
}

SourceInfluence source_triangle_far(const Triangle& tri, const Eigen::Vector3d& p) {
  return far_from_moments(source_panel(tri), p);
}

SourceInfluence source_triangle(const Triangle& tri, const Eigen::Vector3d& p, double far_field_ratio) {
  return source_triangle(source_panel(tri, far_field_ratio), p);
}

Eigen::MatrixXd generalised_normals(const TriangleMesh& mesh,
                                    const Eigen::Vector3d& reference_point) {
  const int n_panels = int(mesh.triangles.size());
  Eigen::MatrixXd out(n_panels, 6);
  for (int k = 0; k < n_panels; ++k) {
    const Triangle tri = triangle_of(mesh, k);
    const Eigen::Vector3d c = (tri[0] + tri[1] + tri[2]) / 3.0;
    const Eigen::Vector3d n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalized();
    out.block<1, 3>(k, 0) = n.transpose();
    out.block<1, 3>(k, 3) = (c - reference_point).cross(n).transpose();
  }
  return out;
}

Eigen::VectorXd panel_mean_curvature(const TriangleMesh& mesh, double feature_angle_rad) {
  const int n_panels = int(mesh.triangles.size());
  std::vector<Eigen::Vector3d> centroids(n_panels), normals(n_panels);
  Eigen::VectorXd area(n_panels);
  for (int k = 0; k < n_panels; ++k) {
    const Triangle tri = triangle_of(mesh, k);
    const Eigen::Vector3d raw = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
    centroids[k] = (tri[0] + tri[1] + tri[2]) / 3.0;
    normals[k] = raw.normalized();
    area[k] = 0.5 * raw.norm();
  }
  // Pair the two facets of each edge; an edge seen once (open mesh) adds nothing.
  std::map<std::pair<int, int>, int> first_facet;
  Eigen::VectorXd integrated = Eigen::VectorXd::Zero(n_panels);
  for (int k = 0; k < n_panels; ++k) {
    for (int e = 0; e < 3; ++e) {
      const int a = mesh.triangles[k][e], b = mesh.triangles[k][(e + 1) % 3];
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = first_facet.emplace(key, k);
      if (inserted) continue;
      const int o = it->second;
      double theta = std::atan2(normals[k].cross(normals[o]).norm(), normals[k].dot(normals[o]));
      // Convex edge: the normals open away from each other, as the centroids do.
      if ((normals[k] - normals[o]).dot(centroids[k] - centroids[o]) < 0.0) theta = -theta;
      if (std::abs(theta) > feature_angle_rad) continue;
      const double share = 0.25 * theta * (mesh.vertices[a] - mesh.vertices[b]).norm();
      integrated[k] += share;
      integrated[o] += share;
    }
  }
  return integrated.cwiseQuotient(area);
}

PanelSolution solve_radiation(const TriangleMesh& mesh, const Eigen::Vector3d& reference_point,
                              const PanelOptions& options) {
  const int n_panels = int(mesh.triangles.size());
  if (n_panels == 0) throw InputError("panel mesh", "", "a closed mesh with facets", "no facets");
  std::vector<Triangle> tris(n_panels);
  std::vector<Eigen::Vector3d> centroids(n_panels), normals(n_panels);
  for (int k = 0; k < n_panels; ++k) {
    tris[k] = triangle_of(mesh, k);
    const Eigen::Vector3d raw = (tris[k][1] - tris[k][0]).cross(tris[k][2] - tris[k][0]);
    const double scale = diameter(tris[k]);
    // A facet of zero area has no normal, so no boundary condition can be set on it.
    if (!(raw.norm() > 1e-12 * scale * scale))
      throw InputError("panel mesh", "facet " + std::to_string(k + 1), "a non-degenerate facet",
                       "area " + std::to_string(0.5 * raw.norm()) + " m2");
    centroids[k] = (tris[k][0] + tris[k][1] + tris[k][2]) / 3.0;
    normals[k] = raw.normalized();
  }
  // An inward mesh would silently solve the interior problem, with A of the wrong sign.
  if (!(signed_volume(mesh) > 0.0))
    throw InputError("panel mesh", "", "outward normals (positive enclosed volume)",
                     "volume " + std::to_string(signed_volume(mesh)) + " m3");

  // Column j holds the influence of panel j, so the inner loop runs down a column.
  Eigen::MatrixXd potential_influence(n_panels, n_panels);
  Eigen::MatrixXd normal_influence(n_panels, n_panels);
  std::vector<SourcePanel> panels(n_panels);
  for (int k = 0; k < n_panels; ++k) panels[k] = source_panel(tris[k], options.far_field_ratio);
  detail::parallel_for(n_panels, 0, [&](int begin, int end) {
    for (int j = begin; j < end; ++j) {
      for (int i = 0; i < n_panels; ++i) {
        const SourceInfluence inf = source_triangle(panels[j], centroids[i]);
        potential_influence(i, j) = inf.potential;
        normal_influence(i, j) = normals[i].dot(inf.velocity);
      }
      // The jump of the normal velocity across a source sheet is sigma; the fluid side of an
      // outward mesh sees +sigma/2 (the exact formula gives it too, this removes round-off).
      normal_influence(j, j) = 0.5;
    }
  });
  if (options.curvature_correction) {
    // Over a paraboloidal patch z = -(k1 x^2 + k2 y^2)/2 under a panel, the normal velocity
    // at its centre is (1/4 pi) * integral of (k1 x^2 + k2 y^2)/(2 r^3) dS, which is
    // H/(8 pi) * integral of 1/r dS for a compact panel; the flat panel gives zero.
    const Eigen::VectorXd curvature = panel_mean_curvature(mesh, options.feature_angle_rad);
    for (int j = 0; j < n_panels; ++j) {
      const double integral_inv_r = -kFourPi * potential_influence(j, j);
      normal_influence(j, j) += curvature[j] * integral_inv_r / (2.0 * kFourPi);
    }
  }

  PanelSolution solution;
  solution.reference_point = reference_point;
  const Eigen::MatrixXd rhs = generalised_normals(mesh, reference_point);
  solution.source_strength = solve_dense(std::move(normal_influence), rhs, "panel method");
  solution.potential = potential_influence * solution.source_strength;
  return solution;
}

Eigen::Matrix<double, 6, 6> added_mass_unsymmetrised(const TriangleMesh& mesh,
                                                     const PanelSolution& solution, double rho) {
  const int n_panels = int(mesh.triangles.size());
  if (solution.potential.rows() != n_panels || solution.potential.cols() != 6)
    throw std::invalid_argument("added_mass: the solution does not belong to this mesh");
  const Eigen::MatrixXd normals = generalised_normals(mesh, solution.reference_point);
  Eigen::VectorXd area(n_panels);
  for (int k = 0; k < n_panels; ++k) {
    const Triangle tri = triangle_of(mesh, k);
    area[k] = 0.5 * (tri[1] - tri[0]).cross(tri[2] - tri[0]).norm();
  }
  // A_ij = -rho * sum_k n_i(k) phi_j(k) area_k, the one-point rule on each panel.
  return -rho * normals.transpose() * area.asDiagonal() * solution.potential;
}

Eigen::Matrix<double, 6, 6> added_mass(const TriangleMesh& mesh, const PanelSolution& solution,
                                       double rho) {
  const Eigen::Matrix<double, 6, 6> a = added_mass_unsymmetrised(mesh, solution, rho);
  return 0.5 * (a + a.transpose());
}

double added_mass_asymmetry(const TriangleMesh& mesh, const PanelSolution& solution) {
  const Eigen::Matrix<double, 6, 6> a = added_mass_unsymmetrised(mesh, solution, 1.0);
  const double norm = a.norm();
  return norm > 0.0 ? (a - a.transpose()).norm() / norm : 0.0;
}

}  // namespace dissel
