#include "dissel/geometry/hydrostatics.h"

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <sstream>

#include "dissel/core/error.h"

namespace dissel {
namespace {

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

Eigen::Vector3d earth_to_hull(const Placement<double>& p, const Eigen::Vector3d& x_earth) {
  return p.rotation.transpose() * (x_earth - p.translation);
}

// Height in the hull frame at which the waterplane crosses the centre line at station x.
double draft_at_station(const Placement<double>& p, double x_m) {
  const Eigen::Matrix3d& r = p.rotation;
  return -(r(2, 0) * x_m + p.translation.z()) / r(2, 2);
}

template <int N>
using Jet = ceres::Jet<double, N>;

// Residuals of free floating: volume excess [m3] and the horizontal offsets of the centre of
// buoyancy from the centre of gravity [m], all in the earth frame.
template <typename T>
Vector3<T> floating_residual(const TriangleMesh& mesh, double volume_target_m3,
                             const Eigen::Vector3d& cog_hull_m, double x_ref_m, const T& draft,
                             const T& heel, const T& trim, SubmergedWorkspace<T>& workspace) {
  const Placement<T> placement = placement_at_draft<T>(draft, heel, trim, x_ref_m);
  const SubmergedIntegrals<T> s = integrate_submerged(mesh, placement, workspace);
  const Vector3<T> g = placement.to_earth(cog_hull_m.cast<T>());
  Vector3<T> r;
  if (value_of(s.volume) <= 0.0) {
    r << s.volume - T(volume_target_m3), T(0.0), T(0.0);
    return r;
  }
  const Vector3<T> b = s.volume_moment / s.volume;
  r << s.volume - T(volume_target_m3), b.x() - g.x(), b.y() - g.y();
  return r;
}

}  // namespace

Hydrostatics compute_hydrostatics(const TriangleMesh& mesh, const Water& water,
                                  const HydrostaticCondition& condition, double length_pp_m) {
  const Placement<double> placement = placement_at_draft<double>(
      condition.draft_m, condition.heel_rad, condition.trim_rad, condition.x_ref_m);
  const SubmergedIntegrals<double> s = integrate_submerged(mesh, placement);
  Hydrostatics h;
  h.condition = condition;
  h.volume_m3 = s.volume;
  h.displacement_kg = water.density_kg_m3 * s.volume;
  h.wetted_area_m2 = s.wetted_area;
  h.waterplane_area_m2 = s.waterplane_area;
  h.draft_aft_m = draft_at_station(placement, 0.0);
  h.draft_forward_m = draft_at_station(placement, length_pp_m);
  if (s.volume <= 0.0 || s.waterplane_area <= 0.0) return h;  // hull clear of the water

  h.centre_of_buoyancy_m = earth_to_hull(placement, s.centre_of_buoyancy());
  const Eigen::Vector2d f = s.centre_of_flotation();
  h.centre_of_flotation_m = earth_to_hull(placement, Eigen::Vector3d(f.x(), f.y(), 0.0));
  h.waterplane_inertia_transverse_m4 = s.waterplane_yy - s.waterplane_area * f.y() * f.y();
  h.waterplane_inertia_longitudinal_m4 = s.waterplane_xx - s.waterplane_area * f.x() * f.x();
  h.bm_transverse_m = h.waterplane_inertia_transverse_m4 / s.volume;
  h.bm_longitudinal_m = h.waterplane_inertia_longitudinal_m4 / s.volume;
  h.km_transverse_m = h.centre_of_buoyancy_m.z() + h.bm_transverse_m;
  h.km_longitudinal_m = h.centre_of_buoyancy_m.z() + h.bm_longitudinal_m;
  return h;
}

double draft_for_volume(const TriangleMesh& mesh, double volume_m3, double x_ref_m,
                        const std::string& source) {
  const BoundingBox box = bounding_box(mesh);
  auto volume_at = [&](double draft) {
    return integrate_submerged(mesh, placement_at_draft<double>(draft, 0.0, 0.0, x_ref_m));
  };
  double lo = box.min.z(), hi = box.max.z();
  const double v_max = volume_at(hi).volume;
  if (!(volume_m3 > 0.0) || volume_m3 > v_max) {
    throw InputError(source, "mass",
                     "a displacement volume the hull can float, between 0 and " +
                         format_number(v_max) + " m3 (fully immersed)",
                     format_number(volume_m3) + " m3");
  }
  // Newton on V(T) with dV/dT = waterplane area, safeguarded by bisection.
  double draft = lo + 0.5 * (hi - lo);
  for (int iter = 0; iter < 100; ++iter) {
    const auto s = volume_at(draft);
    const double err = s.volume - volume_m3;
    if (std::abs(err) <= 1e-12 * volume_m3) break;
    (err > 0.0 ? hi : lo) = draft;
    double next = s.waterplane_area > 0.0 ? draft - err / s.waterplane_area : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (hi - lo < 1e-12) break;
    draft = next;
  }
  return draft;
}

Equilibrium solve_equilibrium(const TriangleMesh& mesh, const Water& water, double mass_kg,
                              const Eigen::Vector3d& cog_hull_m, double x_ref_m,
                              double length_pp_m, const std::string& source) {
  const double volume_target = mass_kg / water.density_kg_m3;
  Equilibrium eq;
  Eigen::Vector3d q(draft_for_volume(mesh, volume_target, x_ref_m, source), 0.0, 0.0);
  const double length_scale = std::cbrt(volume_target);
  // Scale the volume residual to metres of sinkage, so that one norm measures all three.
  const double area_scale = length_scale * length_scale;
  auto scaled = [&](const Eigen::Vector3d& r) {
    return Eigen::Vector3d(r(0) / area_scale, r(1), r(2));
  };
  SubmergedWorkspace<Jet<3>> jet_workspace;
  SubmergedWorkspace<double> workspace;
  auto residual_at = [&](const Eigen::Vector3d& x) {
    return floating_residual<double>(mesh, volume_target, cog_hull_m, x_ref_m, x(0), x(1), x(2),
                                     workspace);
  };
  const double tolerance = 1e-9 * length_scale;
  Eigen::Vector3d r = residual_at(q);
  for (eq.summary.iterations = 0; eq.summary.iterations < 50; ++eq.summary.iterations) {
    if (scaled(r).norm() < tolerance) {
      eq.summary.converged = true;
      break;
    }
    const Vector3<Jet<3>> rj = floating_residual<Jet<3>>(
        mesh, volume_target, cog_hull_m, x_ref_m, Jet<3>(q(0), 0), Jet<3>(q(1), 1),
        Jet<3>(q(2), 2), jet_workspace);
    Eigen::Matrix3d jac;
    for (int i = 0; i < 3; ++i) jac.row(i) = rj(i).v.transpose();
    const Eigen::Vector3d step = jac.fullPivLu().solve(-r);
    if (!step.allFinite()) {
      eq.summary.message = "singular hydrostatic stiffness (no waterplane?)";
      break;
    }
    // Backtracking: halve the step until the scaled residual decreases.
    double lambda = 1.0;
    Eigen::Vector3d q_new, r_new;
    for (int k = 0; k < 30; ++k, lambda *= 0.5) {
      q_new = q + lambda * step;
      r_new = residual_at(q_new);
      if (scaled(r_new).norm() < scaled(r).norm()) break;
    }
    q = q_new;
    r = r_new;
  }
  if (eq.summary.converged) {
    eq.summary.message = "converged";
  } else if (eq.summary.message.empty()) {
    eq.summary.message = "no equilibrium found in 50 Newton iterations; residual " +
                         format_number(scaled(r).norm()) + " m";
  }
  eq.sinkage_draft_m = q(0);
  eq.heel_rad = q(1);
  eq.trim_rad = q(2);
  eq.residual = r;
  eq.hydrostatics = compute_hydrostatics(mesh, water, {q(0), q(1), q(2), x_ref_m}, length_pp_m);
  eq.gm_transverse_m = eq.hydrostatics.km_transverse_m - cog_hull_m.z();
  eq.gm_longitudinal_m = eq.hydrostatics.km_longitudinal_m - cog_hull_m.z();
  return eq;
}

std::vector<GzPoint> gz_curve(const TriangleMesh& mesh, const Water& water, double mass_kg,
                              const Eigen::Vector3d& cog_hull_m, double x_ref_m,
                              const std::vector<double>& heel_rad, const std::string& source) {
  const double volume_target = mass_kg / water.density_kg_m3;
  const double level_draft = draft_for_volume(mesh, volume_target, x_ref_m, source);
  const double length_scale = std::cbrt(volume_target);
  const double tolerance = 1e-9 * length_scale;
  std::vector<GzPoint> out;
  out.reserve(heel_rad.size());
  SubmergedWorkspace<Jet<2>> jet_workspace;
  SubmergedWorkspace<double> workspace;
  Eigen::Vector2d q(level_draft, 0.0);  // draft, trim: continued from one heel to the next
  for (const double heel : heel_rad) {
    auto residual_at = [&](const Eigen::Vector2d& x) {
      const Eigen::Vector3d r = floating_residual<double>(mesh, volume_target, cog_hull_m, x_ref_m,
                                                          x(0), heel, x(1), workspace);
      return Eigen::Vector2d(r(0) / (length_scale * length_scale), r(1));
    };
    GzPoint point;
    point.heel_rad = heel;
    Eigen::Vector2d r = residual_at(q);
    for (int iter = 0; iter < 50; ++iter) {
      if (r.norm() < tolerance) {
        point.converged = true;
        break;
      }
      const Vector3<Jet<2>> rj = floating_residual<Jet<2>>(
          mesh, volume_target, cog_hull_m, x_ref_m, Jet<2>(q(0), 0), Jet<2>(heel), Jet<2>(q(1), 1),
          jet_workspace);
      Eigen::Matrix2d jac;
      jac.row(0) = rj(0).v.transpose() / (length_scale * length_scale);
      jac.row(1) = rj(1).v.transpose();
      const Eigen::Vector2d step = jac.fullPivLu().solve(-r);
      if (!step.allFinite()) break;
      double lambda = 1.0;
      Eigen::Vector2d q_new, r_new;
      for (int k = 0; k < 30; ++k, lambda *= 0.5) {
        q_new = q + lambda * step;
        r_new = residual_at(q_new);
        if (r_new.norm() < r.norm()) break;
      }
      q = q_new;
      r = r_new;
    }
    const Placement<double> placement = placement_at_draft<double>(q(0), heel, q(1), x_ref_m);
    const SubmergedIntegrals<double> s = integrate_submerged(mesh, placement, workspace);
    const Eigen::Vector3d g = placement.to_earth(cog_hull_m);
    point.gz_m = g.y() - s.centre_of_buoyancy().y();
    point.draft_m = q(0);
    point.trim_rad = q(1);
    out.push_back(point);
  }
  return out;
}

}  // namespace dissel
