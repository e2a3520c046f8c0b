#include "dissel/hydro/double_body.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "dissel/core/dense_solve.h"
#include "dissel/core/error.h"
#include "dissel/geometry/clip.h"
#include "parallel_for.h"

namespace dissel {
namespace {

using detail::parallel_for;
using Triangle = std::array<Eigen::Vector3d, 3>;

double diameter(const Triangle& t) {
  return std::max({(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()});
}

// The potential and velocity of the six unit solutions at centroid i, from the solved source
// strengths. The normal component is the boundary condition itself (rhs row i); the discrete
// sum holds it only to round-off and the curvature term, so it is set exactly.
void centroid_flow(const DoubleBody& body, const std::vector<SourcePanel>& panels,
                   const std::vector<SourcePanel>& images, const Eigen::MatrixXd& rhs, int i, Eigen::Matrix<double, 1, 6>& phi, Eigen::Matrix<double, 3, 6>& vel) {
  phi.setZero();
  vel.setZero();
  for (int j = 0; j < int(body.panels.size()); ++j) {
    const SourceInfluence a = source_triangle(panels[j], body.centroids[i]);
    const SourceInfluence b = source_triangle(images[j], body.centroids[i]);
    const auto sigma = body.source_strength.row(j);
    phi += (a.potential + b.potential) * sigma;
    vel += (a.velocity + b.velocity) * sigma;
  }
  const Eigen::Vector3d& nrm = body.normals[i];
  vel -= nrm * (nrm.transpose() * vel);
  vel += nrm * rhs.row(i);
}

// The self-term correction of solve_radiation (docs/panel-method.md) for the panels `which`
// (diagonal entry k of `influence` is panel which[k], whose self potential is self_potential[k]),
// with the curvature taken on the closed double body so that waterline edges are interior.
void add_curvature_correction(const DoubleBody& body, const DoubleBodyOptions& options, const std::vector<int>& which,
                              const Eigen::VectorXd& self_potential, Eigen::MatrixXd& influence) {
  if (!options.panel.curvature_correction) return;
  const TriangleMesh closed = double_body_mesh(body);
  if (int(closed.triangles.size()) != 2 * int(body.panels.size())) return;
  const Eigen::VectorXd h = panel_mean_curvature(closed, options.panel.feature_angle_rad);
  for (int k = 0; k < int(which.size()); ++k) {
    const double integral_inv_r = -4.0 * std::numbers::pi * self_potential[k];
    influence(k, k) += h[which[k]] * integral_inv_r / (8.0 * std::numbers::pi);
  }
}

// A = -rho sum over panels of area n_i phi_j (symmetric part).
Eigen::Matrix<double, 6, 6> added_mass_of(const DoubleBody& body, const Eigen::MatrixXd& rhs, double density_kg_m3) {
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  for (int k = 0; k < int(body.panels.size()); ++k)
    a -= density_kg_m3 * body.areas[k] * rhs.row(k).transpose() * body.potential.row(k);
  return 0.5 * (a + a.transpose());
}

// The mirror partner (in y = 0) of every panel, or empty when the wetted surface is not its
// own mirror image: each panel's vertices mirrored must be another panel's, to 1e-9 of the
// largest coordinate, the rest waterplane level in y (body.up.y = 0, to 1e-12) and the reference point
// on y = 0. Panels on the centre plane (their own mirror) are refused too.
std::vector<int> mirror_partners(const DoubleBody& body, const Eigen::Vector3d& reference_point) {
  const int n = int(body.panels.size());
  // A level rest in y to 1e-12: the equilibrium of a symmetric hull comes out at a heel of
  // a few 1e-18 rad (Newton's rounding), a height difference far below the 1e-9 match below.
  if (n == 0 || std::abs(body.up.y()) > 1e-12 || reference_point.y() != 0.0) return {};
  double scale = 1.0;
  for (const Triangle& t : body.panels)
    for (const auto& p : t) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  const double quantum = 1e-9 * scale;
  using Key = std::array<long long, 9>;
  auto key = [&](const Triangle& t, double sign) {
    std::array<std::array<long long, 3>, 3> v;
    for (int i = 0; i < 3; ++i)
      v[i] = {std::llround(t[i].x() / quantum), std::llround(sign * t[i].y() / quantum), std::llround(t[i].z() / quantum)};
    std::sort(v.begin(), v.end());
    Key k;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) k[3 * i + j] = v[i][j];
    return k;
  };
  std::map<Key, int> index;
  for (int k = 0; k < n; ++k)
    if (!index.emplace(key(body.panels[k], 1.0), k).second) return {};
  std::vector<int> partner(n, -1);
  for (int k = 0; k < n; ++k) {
    const auto it = index.find(key(body.panels[k], -1.0));
    if (it == index.end() || it->second == k) return {};
    partner[k] = it->second;
  }
  for (int k = 0; k < n; ++k)
    if (partner[partner[k]] != k || (body.centroids[k].y() > 0.0) == (body.centroids[partner[k]].y() > 0.0)) return {};
  return partner;
}

// The solve of solve_double_body on the port half (centroid y > 0), for a surface with mirror
// partners. With sigma on the starboard partner +sigma (symmetric modes: surge, heave,
// pitch) or -sigma (sway, roll, yaw), the normal velocity at a port centroid i is the sum
// over port panels j of (a_ij +- b_ij) sigma_j, a the influence of panel j and its
// waterplane image, b that of its mirror partner and the partner's image. The second pass
// evaluates the port centroids and mirrors them: the symmetric modes' potential is even in
// y and their velocity mirrors (v_y changes sign), the antisymmetric modes' is odd.
void solve_mirrored(DoubleBody& body, const std::vector<SourcePanel>& panels, const std::vector<SourcePanel>& images,
                    const std::vector<int>& partner,
                    const Eigen::MatrixXd& rhs, const DoubleBodyOptions& options, double density_kg_m3) {
  const int n = int(body.panels.size());
  std::vector<int> half;
  for (int k = 0; k < n; ++k)
    if (body.centroids[k].y() > 0.0) half.push_back(k);
  const int m = int(half.size());
  Eigen::MatrixXd direct(m, m), mirrored(m, m);
  Eigen::VectorXd self_potential(m);
  parallel_for(m, options.threads, [&](int begin, int end) {
    for (int jj = begin; jj < end; ++jj) {
      const int j = half[jj], jm = partner[j];
      for (int ii = 0; ii < m; ++ii) {
        const int i = half[ii];
        const SourceInfluence a = source_triangle(panels[j], body.centroids[i]);
        const SourceInfluence b = source_triangle(images[j], body.centroids[i]);
        const SourceInfluence c = source_triangle(panels[jm], body.centroids[i]);
        const SourceInfluence d = source_triangle(images[jm], body.centroids[i]);
        direct(ii, jj) = body.normals[i].dot(a.velocity + b.velocity);
        mirrored(ii, jj) = body.normals[i].dot(c.velocity + d.velocity);
        if (ii == jj) self_potential[jj] = a.potential;
      }
      direct(jj, jj) += 0.5 - body.normals[j].dot(source_triangle(panels[j], body.centroids[j]).velocity);
    }
  });
  add_curvature_correction(body, options, half, self_potential, direct);
  const std::array<int, 3> even = {0, 2, 4}, odd = {1, 3, 5};
  Eigen::MatrixXd rhs_even(m, 3), rhs_odd(m, 3);
  for (int ii = 0; ii < m; ++ii)
    for (int c = 0; c < 3; ++c) rhs_even(ii, c) = rhs(half[ii], even[c]), rhs_odd(ii, c) = rhs(half[ii], odd[c]);
  const Eigen::MatrixXd s_even = solve_dense(direct + mirrored, rhs_even, "double body (symmetric modes)");
  const Eigen::MatrixXd s_odd = solve_dense(direct - mirrored, rhs_odd, "double body (antisymmetric modes)");
  body.source_strength = Eigen::MatrixXd::Zero(n, 6);
  for (int ii = 0; ii < m; ++ii) {
    const int k = half[ii], km = partner[k];
    for (int c = 0; c < 3; ++c) {
      body.source_strength(k, even[c]) = body.source_strength(km, even[c]) = s_even(ii, c);
      body.source_strength(k, odd[c]) = s_odd(ii, c);
      body.source_strength(km, odd[c]) = -s_odd(ii, c);
    }
  }

  body.potential = Eigen::MatrixXd::Zero(n, 6);
  body.velocity.assign(n, Eigen::Matrix<double, 3, 6>::Zero());
  parallel_for(m, options.threads, [&](int begin, int end) {
    for (int ii = begin; ii < end; ++ii) {
      const int i = half[ii];
      Eigen::Matrix<double, 1, 6> phi;
      Eigen::Matrix<double, 3, 6> vel;
      centroid_flow(body, panels, images, rhs, i, phi, vel);
      body.potential.row(i) = phi;
      body.velocity[i] = vel;
      // The partner: phi even (symmetric modes) or odd, the velocity mirrored in y and, for the
      // odd modes, negated.
      const int im = partner[i];
      Eigen::Matrix<double, 1, 6> phi_m = phi;
      Eigen::Matrix<double, 3, 6> vel_m = vel;
      vel_m.row(1) = -vel.row(1);
      for (int c : odd) {
        phi_m(c) = -phi(c);
        vel_m.col(c) = -vel_m.col(c);
      }
      body.potential.row(im) = phi_m;
      body.velocity[im] = vel_m;
    }
  });

  body.added_mass = added_mass_of(body, rhs, density_kg_m3);
  body.mirrored = true;
}

}  // namespace

TriangleMesh double_body_mesh(const DoubleBody& body) {
  TriangleSoup soup;
  soup.reserve(2 * body.panels.size());
  for (const Triangle& t : body.panels) soup.push_back(t);
  for (const Triangle& t : body.panels) soup.push_back({body.image(t[0]), body.image(t[2]), body.image(t[1])});
  double scale = 0.0;
  for (const Triangle& t : body.panels) scale = std::max(scale, diameter(t));
  return weld(soup, 1e-9 * std::max(scale, 1.0));
}

DoubleBody solve_double_body(const TriangleMesh& hull, const Placement<double>& rest,
                             const Eigen::Vector3d& reference_point, double density_kg_m3,
                             const DoubleBodyOptions& options) {
  DoubleBody body;
  body.reference_point = reference_point;
  body.density_kg_m3 = density_kg_m3;
  // Earth z of a hull point p is (R p + t).z = (R^T e_z) . p + t_z.
  body.up = rest.rotation.transpose() * Eigen::Vector3d::UnitZ();
  body.offset = rest.translation.z();

  const WettedSurface wet = clip_below_plane(hull, rest);
  std::vector<double> piece_areas;
  for (const WettedFacet& f : wet.facets) piece_areas.push_back(f.area_m2);
  if (piece_areas.empty())
    throw InputError("double-body panel method", "hull", "a hull with part of it under water at rest",
                     "nothing below the waterline");
  std::vector<double> sorted = piece_areas;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double min_area = options.sliver_area_ratio * sorted[sorted.size() / 2];
  for (const WettedFacet& f : wet.facets) {
    if (!(f.area_m2 > min_area)) continue;
    body.panels.push_back(f.vertices);
    body.parent_triangle.push_back(f.parent_triangle);
    body.centroids.push_back(f.centroid_m);
    body.normals.push_back(f.normal);
    body.areas.push_back(f.area_m2);
  }
  const int n = int(body.panels.size());
  // Each panel and its image in the waterplane, with source_triangle's point-independent
  // parts computed once.
  const double ratio = options.panel.far_field_ratio;
  std::vector<SourcePanel> panels(n), images(n);
  for (int k = 0; k < n; ++k) {
    const Triangle& t = body.panels[k];
    panels[k] = source_panel(t, ratio);
    images[k] = source_panel({body.image(t[0]), body.image(t[2]), body.image(t[1])}, ratio);
  }

  Eigen::MatrixXd rhs(n, 6);
  for (int k = 0; k < n; ++k) {
    rhs.block<1, 3>(k, 0) = body.normals[k].transpose();
    rhs.block<1, 3>(k, 3) = (body.centroids[k] - reference_point).cross(body.normals[k]).transpose();
  }
  const std::vector<int> partner = options.use_symmetry ? mirror_partners(body, reference_point) : std::vector<int>{};
  if (!partner.empty()) {
    solve_mirrored(body, panels, images, partner, rhs, options, density_kg_m3);
    return body;
  }

  // Normal-velocity influence of panel j and its image at centroid i: column j holds panel j.
  Eigen::MatrixXd normal_influence(n, n);
  Eigen::VectorXd self_potential(n);
  parallel_for(n, options.threads, [&](int begin, int end) {
    for (int j = begin; j < end; ++j) {
      for (int i = 0; i < n; ++i) {
        const SourceInfluence a = source_triangle(panels[j], body.centroids[i]);
        const SourceInfluence b = source_triangle(images[j], body.centroids[i]);
        normal_influence(i, j) = body.normals[i].dot(a.velocity + b.velocity);
        if (i == j) self_potential[j] = a.potential;
      }
      // The fluid side of an outward source sheet sees +sigma/2 (removes round-off).
      normal_influence(j, j) += 0.5 - body.normals[j].dot(source_triangle(panels[j], body.centroids[j]).velocity);
    }
  });
  std::vector<int> every(n);
  for (int j = 0; j < n; ++j) every[j] = j;
  add_curvature_correction(body, options, every, self_potential, normal_influence);

  body.source_strength = solve_dense(std::move(normal_influence), rhs, "double body");

  // Second pass: potential and velocity at every centroid from the solved strengths.
  body.potential = Eigen::MatrixXd::Zero(n, 6);
  body.velocity.assign(n, Eigen::Matrix<double, 3, 6>::Zero());
  parallel_for(n, options.threads, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      Eigen::Matrix<double, 1, 6> phi;
      Eigen::Matrix<double, 3, 6> vel;
      centroid_flow(body, panels, images, rhs, i, phi, vel);
      body.potential.row(i) = phi;
      body.velocity[i] = vel;
    }
  });

  body.added_mass = added_mass_of(body, rhs, density_kg_m3);
  return body;
}

SourceDistribution double_body_wave_sources(const DoubleBody& body, double speed_m_s) {
  if (!(std::isfinite(speed_m_s) && speed_m_s > 0.0))
    throw InputError("double-body wave sources", "speed_m_s", "a positive speed", std::to_string(speed_m_s));
  if (!(std::abs(body.up.z() - 1.0) < 1e-9))
    throw InputError("double-body wave sources", "rest placement", "a level rest waterplane (no heel or trim)",
                     "a tilted one");
  SourceDistribution out;
  const std::size_t n = body.centroids.size();
  out.points_m.reserve(n);
  out.strengths_m3_s.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d& c = body.centroids[k];
    out.points_m.emplace_back(c.x(), c.y(), std::min(body.height_above_waterplane(c), 0.0));
    out.strengths_m3_s.push_back(speed_m_s * body.source_strength(Eigen::Index(k), 0) * body.areas[k]);
  }
  return out;
}

}  // namespace dissel
