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

namespace {

// A panel of solve_radiation: one facet, or two coplanar facets sharing an edge (a convex
// quadrilateral), of one constant strength.
struct Panel {
  std::array<int, 2> facets = {-1, -1};
  int count = 1;
  std::array<SourcePanel, 2> parts;  // the exact influence: the sum over the parts
  std::array<Eigen::Vector3d, 2> part_normals;
  // The far field: the moments of the whole panel, whose centroid is the collocation point
  // and whose area is the panel's.
  SourcePanel moments;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

// The source potential, the source-induced velocity and the double-layer potential (unit
// dipole density along the normal, n_j . v: the solid angle over 4 pi) of a panel at p.
struct PanelInfluence {
  double potential = 0.0;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double dipole = 0.0;
};

PanelInfluence panel_influence(const Panel& panel, const Eigen::Vector3d& p) {
  PanelInfluence out;
  if ((p - panel.moments.centroid).squaredNorm() > panel.moments.far_limit_squared) {
    const SourceInfluence f = far_from_moments(panel.moments, p);
    out.potential = f.potential;
    out.velocity = f.velocity;
    out.dipole = panel.normal.dot(f.velocity);
    return out;
  }
  for (int t = 0; t < panel.count; ++t) {
    const SourceInfluence f = source_triangle_exact(panel.parts[t].triangle, p);
    out.potential += f.potential;
    out.velocity += f.velocity;
    out.dipole += panel.part_normals[t].dot(f.velocity);
  }
  return out;
}

// Greedy pairing in facet order: each facet takes, across its longest eligible edge, an
// unpaired neighbour in its plane (the neighbour's far vertex within 1e-5 of the shared
// edge's length of the facet's plane, which the rounding of a float STL file keeps, normals
// on the same side) with which it makes a strictly convex quadrilateral. The diagonal of a
// quad split in two is the longest edge of both halves, so a split quad finds its own partner.
std::vector<Panel> make_panels(const TriangleMesh& mesh, const std::vector<Triangle>& tris,
                               const std::vector<Eigen::Vector3d>& normals, const PanelOptions& options) {
  const int n = int(tris.size());
  std::vector<int> partner(n, -1);
  if (options.merge_coplanar_pairs) {
    std::map<std::pair<int, int>, std::vector<int>> edge_facets;
    for (int k = 0; k < n; ++k)
      for (int e = 0; e < 3; ++e)
        edge_facets[std::minmax(mesh.triangles[k][e], mesh.triangles[k][(e + 1) % 3])].push_back(k);
    for (int k = 0; k < n; ++k) {
      if (partner[k] >= 0) continue;
      int best = -1;
      double best_length = 0.0;
      for (int e = 0; e < 3; ++e) {
        const int a = mesh.triangles[k][e], b = mesh.triangles[k][(e + 1) % 3];
        const auto& shared = edge_facets[std::minmax(a, b)];
        if (shared.size() != 2) continue;
        const int o = shared[0] == k ? shared[1] : shared[0];
        if (partner[o] >= 0 || o == k) continue;
        if (!(normals[k].dot(normals[o]) > 0.0)) continue;
        // The vertices off the shared edge: c of facet k, d of facet o.
        const int c = mesh.triangles[k][(e + 2) % 3];
        int d = -1;
        for (int v : mesh.triangles[o])
          if (v != a && v != b) d = v;
        if (d < 0) continue;
        const Eigen::Vector3d& pa = mesh.vertices[a];
        const Eigen::Vector3d& pb = mesh.vertices[b];
        const Eigen::Vector3d& pc = mesh.vertices[c];
        const Eigen::Vector3d& pd = mesh.vertices[d];
        const double length = (pb - pa).norm();
        if (!(std::abs(normals[k].dot(pd - pa)) <= 1e-5 * length)) continue;
        // Convex: a and b on opposite sides of the other diagonal c-d (c and d are on
        // opposite sides of a-b by the orientation).
        const double side_a = (pd - pc).cross(pa - pc).dot(normals[k]);
        const double side_b = (pd - pc).cross(pb - pc).dot(normals[k]);
        if (!(side_a * side_b < 0.0)) continue;
        if (length > best_length) best = o, best_length = length;
      }
      if (best >= 0) partner[k] = best, partner[best] = k;
    }
  }
  std::vector<Panel> panels;
  panels.reserve(n);
  for (int k = 0; k < n; ++k) {
    if (partner[k] >= 0 && partner[k] < k) continue;
    Panel panel;
    panel.facets[0] = k;
    panel.count = partner[k] >= 0 ? 2 : 1;
    if (panel.count == 2) panel.facets[1] = partner[k];
    // The area-weighted centroid and normal (a pair bent by rounding gets the mean of its two).
    double area = 0.0;
    Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
    for (int t = 0; t < panel.count; ++t) {
      panel.parts[t] = source_panel(tris[panel.facets[t]], options.far_field_ratio);
      panel.part_normals[t] = normals[panel.facets[t]];
      area += panel.parts[t].area;
      weighted += panel.parts[t].area * panel.parts[t].centroid;
      panel.normal += panel.parts[t].area * panel.part_normals[t];
    }
    panel.normal.normalize();
    panel.moments = panel.parts[0];
    if (panel.count == 2) {
      // The second moment about the joint centroid (parallel axes), and the far-field
      // distance from the quadrilateral's diameter.
      panel.moments.area = area;
      panel.moments.centroid = weighted / area;
      Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
      for (int t = 0; t < 2; ++t) {
        const Eigen::Vector3d d = panel.parts[t].centroid - panel.moments.centroid;
        q += panel.parts[t].second_moment + panel.parts[t].area * d * d.transpose();
      }
      panel.moments.second_moment = q;
      panel.moments.second_moment_trace = q.trace();
      double size = 0.0;
      for (const auto& u : tris[panel.facets[0]])
        for (const auto& v : tris[panel.facets[1]]) size = std::max(size, (u - v).norm());
      const double limit = options.far_field_ratio * size;
      panel.moments.far_limit_squared = limit * limit;
    }
    panels.push_back(panel);
  }
  return panels;
}

}  // namespace

PanelSolution solve_radiation(const TriangleMesh& mesh, const Eigen::Vector3d& reference_point,
                              const PanelOptions& options) {
  const int n_facets = int(mesh.triangles.size());
  if (n_facets == 0) throw InputError("panel mesh", "", "a closed mesh with facets", "no facets");
  std::vector<Triangle> tris(n_facets);
  std::vector<Eigen::Vector3d> normals(n_facets);
  for (int k = 0; k < n_facets; ++k) {
    tris[k] = triangle_of(mesh, k);
    const Eigen::Vector3d raw = (tris[k][1] - tris[k][0]).cross(tris[k][2] - tris[k][0]);
    const double scale = diameter(tris[k]);
    // A facet of zero area has no normal, so no boundary condition can be set on it.
    if (!(raw.norm() > 1e-12 * scale * scale))
      throw InputError("panel mesh", "facet " + std::to_string(k + 1), "a non-degenerate facet",
                       "area " + std::to_string(0.5 * raw.norm()) + " m2");
    normals[k] = raw.normalized();
  }
  // An inward mesh would silently solve the interior problem, with A of the wrong sign.
  if (!(signed_volume(mesh) > 0.0))
    throw InputError("panel mesh", "", "outward normals (positive enclosed volume)",
                     "volume " + std::to_string(signed_volume(mesh)) + " m3");

  const std::vector<Panel> panels = make_panels(mesh, tris, normals, options);
  const int n = int(panels.size());
  // The boundary condition dphi_j/dn = n_j on each panel.
  Eigen::MatrixXd normal_velocity(n, 6);
  for (int k = 0; k < n; ++k) {
    normal_velocity.block<1, 3>(k, 0) = panels[k].normal.transpose();
    normal_velocity.block<1, 3>(k, 3) =
        (panels[k].moments.centroid - reference_point).cross(panels[k].normal).transpose();
  }

  // Column j holds the influence of panel j, so the inner loop runs down a column.
  Eigen::MatrixXd potential_influence(n, n);
  Eigen::MatrixXd system(n, n);
  const bool direct = options.formulation == PanelFormulation::kDirect;
  detail::parallel_for(n, 0, [&](int begin, int end) {
    for (int j = begin; j < end; ++j) {
      for (int i = 0; i < n; ++i) {
        const PanelInfluence inf = panel_influence(panels[j], panels[i].moments.centroid);
        potential_influence(i, j) = inf.potential;
        system(i, j) = direct ? -inf.dipole : panels[i].normal.dot(inf.velocity);
      }
      // Direct: phi_i - (the panel's own double layer at its centroid, 1/2 on the fluid side
      // of a flat panel) [Green's identity on the boundary]. Source: the jump of the normal
      // velocity across a source sheet, +sigma/2 on the fluid side. Both are 1/2 exactly; the
      // exact formulas give it too, this removes round-off.
      system(j, j) = 0.5;
    }
  });

  // A per-panel matrix as one row per facet (a merged pair's two facets share its row).
  auto per_facet = [&](const Eigen::MatrixXd& rows) {
    Eigen::MatrixXd out(n_facets, rows.cols());
    for (int k = 0; k < n; ++k)
      for (int t = 0; t < panels[k].count; ++t) out.row(panels[k].facets[t]) = rows.row(k);
    return out;
  };
  PanelSolution solution;
  solution.reference_point = reference_point;
  solution.unknowns = n;
  Eigen::MatrixXd panel_potential;
  if (direct) {
    // (1/2 I - D) phi = S dphi/dn.
    const Eigen::MatrixXd rhs = potential_influence * normal_velocity;
    potential_influence.resize(0, 0);
    panel_potential = solve_dense(std::move(system), rhs, "panel method (direct formulation)");
  } else {
    if (options.curvature_correction) {
      // Over a paraboloidal patch z = -(k1 x^2 + k2 y^2)/2 under a panel, the normal velocity
      // at its centre is (1/4 pi) * integral of (k1 x^2 + k2 y^2)/(2 r^3) dS, which is
      // H/(8 pi) * integral of 1/r dS for a compact panel; the flat panel gives zero.
      const Eigen::VectorXd curvature = panel_mean_curvature(mesh, options.feature_angle_rad);
      for (int j = 0; j < n; ++j) {
        double h = 0.0;
        for (int t = 0; t < panels[j].count; ++t) h += curvature[panels[j].facets[t]] * panels[j].parts[t].area;
        h /= panels[j].moments.area;
        const double integral_inv_r = -kFourPi * potential_influence(j, j);
        system(j, j) += h * integral_inv_r / (2.0 * kFourPi);
      }
    }
    const Eigen::MatrixXd sigma = solve_dense(std::move(system), normal_velocity, "panel method");
    panel_potential = potential_influence * sigma;
    solution.source_strength = per_facet(sigma);
  }
  solution.potential = per_facet(panel_potential);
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
