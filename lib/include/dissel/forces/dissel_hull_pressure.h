// The per-step pressure integrals of the potential-flow hull (forces/dissel_hull.h): the
// reference, every triangle clipped at the instantaneous waterline with Bernoulli on each
// wetted piece, and the fast path through DisselPressureTables, which gives the same sums
// to round-off (docs/dissel-hull.md, "Speed"). Both in namespace detail: the model's
// evaluate_detailed (forces/dissel_hull_evaluate.h) is their one caller.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "dissel/core/interpolation.h"
#include "dissel/forces/dissel_hull.h"
#include "dissel/geometry/quad_split.h"

namespace dissel {

namespace detail {

// ITTC-1957, C_F = 0.075 / (log10 Re - 2)^2, with Re held at 1e5 or above so that a ship at
// rest (where the friction force vanishes anyway) stays off the line's singularity.
template <typename T>
T ittc57_cf(const T& reynolds) {
  using std::log;
  const T re = value_of(reynolds) < 1e5 ? T(1e5) : reynolds;
  const T lg = log(re) / T(std::log(10.0)) - T(2.0);
  return T(0.075) / (lg * lg);
}

// The normal along which the lift's share of the pressure acts: its lateral component only,
// n_y e_y (hull frame). The centreplane sheet is a thin wing's load, a pressure jump across
// the plane y = 0: put on a hull of finite beam it pushes the sides, never the bottom, where
// the sheet's +/- gamma/2 would otherwise give a vertical couple y F_z that a thin plate does
// not have (docs/dissel-hull.md, "Lift and the heel in a turn").
template <typename V>
V lateral_normal(const V& n) {
  V out = V::Zero();
  out.y() = n.y();
  return out;
}

// Weight of a triangle in the effect strip of width `width` centred on the bilge line: the
// overlap of its girth extent [distance - size/2, distance + size/2] with the strip
// [-width/2, width/2], over its size. Continuous in the width, zero at zero width.
template <typename T>
T strip_weight(const T& width, double distance, double size) {
  const T half = T(0.5) * width;
  const T hi = value_of(half) < distance + 0.5 * size ? half : T(distance + 0.5 * size);
  const T lo = value_of(-half) > distance - 0.5 * size ? -half : T(distance - 0.5 * size);
  if (value_of(hi) <= value_of(lo)) return T(0.0);
  return (hi - lo) / T(size);
}


// The pressure integral of one evaluation, and what it needs of the blocking strip.
// The lift's part of the pressure (p - p0 along the lateral normal) enters at the fraction
// StripSetup::lift_fraction of the Kutta circulation.
template <typename T>
struct PressureSums {
  Wrench<T> pressure, blocked;
  T wetted_area = T(0.0), effect_area = T(0.0);
};
template <typename T>
struct StripSetup {
  T width_drift, width_roll;
  double leeward, heeled_down;  // the side (+1 port, -1 starboard) of each strip
  bool blocking;
  T lift_fraction;               // kappa: the lift's part of the pressure times it
};

// The reference: every triangle of the mesh clipped at the instantaneous waterline, and
// Bernoulli on each wetted piece, all in T.
template <typename T>
void integrate_pressure_reference(const DisselHullData& d, const KinematicState<T>& k, const StripSetup<T>& s,
                                  PressureSums<T>& out, std::vector<double>* pressure_pa, std::vector<T>& height) {
  const TriangleMesh& mesh = d.hull;
  const double rho = d.density_kg_m3;
  const Matrix3<T>& R = k.rotation;
  // Earth z of a hull point p: e_z . (R (p - cog) + cog_earth).
  const Vector3<T> up(R(2, 0), R(2, 1), R(2, 2));
  const Vector3<T> cog = d.cog_hull_m.cast<T>();
  const T z_cog = k.cog_earth.z();
  Vector6<T> nu;
  nu << k.velocity, k.angular_velocity;
  const bool blocking = s.blocking;

  height.resize(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    height[i] = up.dot(mesh.vertices[i].cast<T>() - cog) + z_cog;
  if (pressure_pa) pressure_pa->assign(mesh.triangles.size(), 0.0);

  Wrench<T>& pressure = out.pressure;
  Wrench<T>& blocked = out.blocked;
  const T& kappa = s.lift_fraction;
  T& wetted_area = out.wetted_area;
  T& effect_area = out.effect_area;
  const T v_sway = k.velocity.y(), roll_rate = k.angular_velocity.x(), yaw_rate = k.angular_velocity.z();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const T& h0 = height[tri[0]];
    const T& h1 = height[tri[1]];
    const T& h2 = height[tri[2]];
    const bool w0 = value_of(h0) < 0.0, w1 = value_of(h1) < 0.0, w2 = value_of(h2) < 0.0;
    const int wet_count = int(w0) + int(w1) + int(w2);
    if (wet_count == 0) continue;
    const Eigen::Vector3d& n = d.normal[t];
    const Vector3<T> nt = n.cast<T>();
    T weight = T(0.0);
    if (blocking) {
      if (d.side[t] * s.leeward > 0.0)
        weight += detail::strip_weight(s.width_drift, d.bilge_distance_m[t], d.strip_ramp_m[t]);
      if (d.side[t] * s.heeled_down > 0.0)
        weight += detail::strip_weight(s.width_roll, d.bilge_distance_m[t], d.strip_ramp_m[t]);
      if (value_of(weight) > 1.0) weight = T(1.0);
    }
    const Vector3<T> mode = d.mode_velocity[t].cast<T>() * nu;
    const T lift = T(d.lift_per_sway[t]) * v_sway + T(d.lift_per_roll_rate[t]) * roll_rate +
                   T(d.lift_per_yaw_rate[t]) * yaw_rate;
    const Vector3<T> nl = lateral_normal(nt);
    // Bernoulli on one wetted piece (a, b, c, hull frame) with the pressure at its centroid;
    // the part without the lift (p0) along the normal, the lift's part (p - p0) along the
    // lateral normal.
    auto piece = [&](const Vector3<T>& a, const Vector3<T>& b, const Vector3<T>& c) {
      const T area = T(0.5) * (b - a).cross(c - a).dot(nt);
      const Vector3<T> r = (a + b + c) / T(3.0) - cog;
      const Vector3<T> vb = k.velocity + k.angular_velocity.cross(r);
      Vector3<T> q0 = mode - vb;
      q0 -= nt * nt.dot(q0);
      Vector3<T> q = mode - vb;
      q.x() += lift;
      q -= nt * nt.dot(q);
      const T p0 = T(0.5 * rho) * (vb.squaredNorm() - q0.squaredNorm());
      const T p = T(0.5 * rho) * (vb.squaredNorm() - q.squaredNorm());
      const T pl = kappa * (p - p0);
      const Vector3<T> f = -area * (p0 * nt + pl * nl);
      pressure.force += f;
      pressure.moment += r.cross(f);
      wetted_area += area;
      if (blocking && value_of(weight) > 0.0) {
        blocked.force += weight * f;
        blocked.moment += weight * r.cross(f);
        effect_area += weight * area;
      }
      if (pressure_pa) (*pressure_pa)[t] = value_of(p0 + pl);
    };
    const Vector3<T> p0 = mesh.vertices[tri[0]].cast<T>(), p1 = mesh.vertices[tri[1]].cast<T>(),
                     p2 = mesh.vertices[tri[2]].cast<T>();
    if (wet_count == 3) {
      piece(p0, p1, p2);
      continue;
    }
    // The odd vertex first, winding kept (as integrate_submerged does).
    const bool odd_is_wet = wet_count == 1;
    const Vector3<T>*a = &p0, *b = &p1, *c = &p2;
    const T *ha = &h0, *hb = &h1, *hc = &h2;
    int ib = tri[1], ic = tri[2];
    if (w0 != odd_is_wet) {
      if (w1 == odd_is_wet) {
        a = &p1, b = &p2, c = &p0, ha = &h1, hb = &h2, hc = &h0, ib = tri[2], ic = tri[0];
      } else {
        a = &p2, b = &p0, c = &p1, ha = &h2, hb = &h0, hc = &h1, ib = tri[0], ic = tri[1];
      }
    }
    const Vector3<T> ab = *a + (*ha / (*ha - *hb)) * (*b - *a);
    const Vector3<T> ac = *a + (*ha / (*ha - *hc)) * (*c - *a);
    if (odd_is_wet) {
      piece(*a, ab, ac);
    } else if (split_quad_along_ab_c(mesh.vertices[ib], mesh.vertices[ic])) {
      piece(ab, *b, *c);
      piece(ab, *c, ac);
    } else {
      piece(ab, *b, ac);
      piece(*b, *c, ac);
    }
  }
}

// The scalars of the fast path. For ceres::Jet<double, N> the pressure integral reads only
// 10 inputs: the vertical row of the rotation (3), the earth z of G (1) and nu (6). Its sums
// are 10-wide Jets over them, and the chain rule to the caller's N derivatives is applied
// once, to the sums (widen). The clipped geometry is a 4-wide Jet over the first four; the
// pressure on each piece and its derivatives are written out in double (below). Exact: the
// same derivatives as carrying N through every triangle.
template <typename T>
struct FastScalar {
  using type = void;
  using geometry = void;
};
template <>
struct FastScalar<double> {
  using type = double;
  using geometry = double;
};
template <int N>
struct FastScalar<ceres::Jet<double, N>> {
  using type = ceres::Jet<double, 10>;
  using geometry = ceres::Jet<double, 4>;
};
template <typename T>
inline constexpr bool kHasFastPath = !std::is_void_v<typename FastScalar<T>::type>;

template <typename T, typename S>
T widen(const S& y, const std::array<T, 10>& inputs) {
  if constexpr (std::is_same_v<T, double>) {
    return y;
  } else {
    T out(y.a);
    for (int i = 0; i < 10; ++i) out.v += y.v[i] * inputs[i].v;
    return out;
  }
}

// A triangle's weight in the strip of half width `half` (value), written as
// alpha + beta * half on the branch that strip_weight takes; `value` is strip_weight's value.
struct StripBranch {
  double alpha = 0, beta = 0, value = 0;
};
inline StripBranch strip_branch(double half, double distance, double size) {
  const bool hi_is_half = half < distance + 0.5 * size;
  const bool lo_is_half = -half > distance - 0.5 * size;
  const double hi = hi_is_half ? half : distance + 0.5 * size;
  const double lo = lo_is_half ? -half : distance - 0.5 * size;
  StripBranch b;
  if (hi <= lo) return b;
  b.alpha = ((hi_is_half ? 0.0 : distance + 0.5 * size) - (lo_is_half ? 0.0 : distance - 0.5 * size)) / size;
  b.beta = ((hi_is_half ? 1.0 : 0.0) - (lo_is_half ? -1.0 : 0.0)) / size;
  b.value = (hi - lo) / size;
  return b;
}

// The fast path (DisselPressureTables): the same sums as integrate_pressure_reference.
template <typename T>
void integrate_pressure_fast(const DisselHullData& d, const KinematicState<T>& k, const StripSetup<T>& s,
                             PressureSums<T>& out) {
  using S = typename FastScalar<T>::type;
  using G = typename FastScalar<T>::geometry;
  constexpr bool kJet = !std::is_same_v<T, double>;
  const DisselPressureTables& f = d.fast;
  const double kv = value_of(s.lift_fraction);  // the lift fraction's value
  // The lift's part is summed apart only when kappa is not 1 or carries derivatives (the tables
  // hold the forms at kappa = 1, so the default costs nothing).
  bool track_lift = kv != 1.0;
  if constexpr (!std::is_same_v<T, double>) track_lift = track_lift || !s.lift_fraction.v.isZero();
  const TriangleMesh& mesh = d.hull;
  const double rho = d.density_kg_m3;

  const std::array<T, 10> inputs = {k.rotation(2, 0),     k.rotation(2, 1),     k.rotation(2, 2),
                                    k.cog_earth.z(),      k.velocity.x(),       k.velocity.y(),
                                    k.velocity.z(),       k.angular_velocity.x(), k.angular_velocity.y(),
                                    k.angular_velocity.z()};
  std::array<double, 10> xv;
  std::array<S, 10> xs;
  for (int i = 0; i < 10; ++i) {
    xv[i] = value_of(inputs[i]);
    if constexpr (kJet)
      xs[i] = S(xv[i], i);
    else
      xs[i] = inputs[i];
  }
  const Eigen::Vector3d up_v(xv[0], xv[1], xv[2]);
  const double z_v = xv[3];
  Vector3<G> up_g;
  G z_g;
  if constexpr (kJet) {
    up_g = Vector3<G>(G(xv[0], 0), G(xv[1], 1), G(xv[2], 2));
    z_g = G(xv[3], 3);
  } else {
    up_g = up_v;
    z_g = z_v;
  }
  Vector6<double> nu_v;
  for (int i = 0; i < 6; ++i) nu_v[i] = xv[4 + i];
  const Eigen::Vector3d vel_v = nu_v.head<3>(), omega_v = nu_v.tail<3>();
  Vector6<S> nu;
  for (int i = 0; i < 6; ++i) nu[i] = xs[4 + i];
  const Eigen::Vector3d up_abs = up_v.cwiseAbs();
  const Eigen::Vector3d& cog = d.cog_hull_m;

  // Earth z of a hull vertex (f.vertex_rel: the vertex less G, hull frame).
  auto height_v = [&](int i) { return up_v.dot(f.vertex_rel[i]) + z_v; };

  // Bernoulli on the wetted pieces of triangle t (w: which vertices are wet, at least one),
  // each handed to sink(wrench, lift, area): the wrench in S with the lift's part at the value
  // kv of the lift fraction, and the lift's (Y, K, N) at full circulation, a value (for
  // d/d kappa). With the tangential onset m_t = P_t (sum_j nu_j grad phi_j + lift) = facet_mode_t nu, constant over the triangle, the reference's
  // p = rho/2 (|V_b|^2 - |P_t (m - V_b)|^2) is p = rho/2 (V_bn^2 + 2 m_t . V_b - |m_t|^2).
  // With Jets, dp/dnu = rho ([x; r x x] + facet_mode_t^T (V_b - m_t)) and
  // dp/dr = rho x cross Omega, x = V_bn n + m_t; the piece's area and centroid carry their
  // own derivatives (G) in the attitude and heave.
  auto wet_pieces = [&](int t, bool w0, bool w1, bool w2, auto&& sink) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d& n = d.normal[t];
    const Eigen::Vector3d nl = lateral_normal(n);
    const Eigen::Matrix<double, 3, 6>& tangential = f.facet_mode_t[t];
    // The lift's tangential velocity l = lambda P_t e_x, and m0 = m - l the onset without it.
    const Eigen::Vector3d lt =
        (d.lift_per_sway[t] * nu_v[1] + d.lift_per_roll_rate[t] * nu_v[3] + d.lift_per_yaw_rate[t] * nu_v[5]) *
        f.facet_tangent_x[t];
    const Eigen::Vector3d mt = tangential * nu_v, mt0 = mt - lt;
    auto piece = [&](const Vector3<G>& a, const Vector3<G>& b, const Vector3<G>& c) {
      const G area = G(0.5) * (b - a).cross(c - a).dot(n.cast<G>());
      const Vector3<G> r = (a + b + c) / G(3.0);
      const double area_v = value_of(area);
      const Eigen::Vector3d r_v(value_of(r.x()), value_of(r.y()), value_of(r.z()));
      const Eigen::Vector3d vb = vel_v + omega_v.cross(r_v);
      const double vbn = n.dot(vb);
      // p without the lift, p0 = rho/2 (V_bn^2 + 2 m0 . V_b - |m0|^2), along n; the lift's
      // part pl = p - p0 = rho l . (V_b - m0) - rho/2 |l|^2 along nl = n_y e_y, whose wrench
      // has only Y, K = -r_z Y and N = r_x Y.
      const double p0 = 0.5 * rho * (vbn * vbn + 2.0 * mt0.dot(vb) - mt0.squaredNorm());
      const double pl = rho * lt.dot(vb - mt0) - 0.5 * rho * lt.squaredNorm();
      Vector6<double> h;
      h << n, r_v.cross(n);
      const double yl = -area_v * pl * nl.y();
      const Eigen::Vector3d wl(yl, -r_v.z() * yl, r_v.x() * yl);
      Vector6<double> w = (-area_v * p0) * h;
      w[1] += kv * wl[0];
      w[3] += kv * wl[1];
      w[5] += kv * wl[2];
      if constexpr (!kJet) {
        sink(w, wl, area_v);
      } else {
        Eigen::Matrix<double, 3, 6> tangential0 = tangential;
        tangential0.col(1) -= d.lift_per_sway[t] * f.facet_tangent_x[t];
        tangential0.col(3) -= d.lift_per_roll_rate[t] * f.facet_tangent_x[t];
        tangential0.col(5) -= d.lift_per_yaw_rate[t] * f.facet_tangent_x[t];
        Vector6<double> hl;
        hl << nl, r_v.cross(nl);
        auto dp_dnu_of = [&](const Eigen::Vector3d& m, const Eigen::Matrix<double, 3, 6>& tan) {
          const Eigen::Vector3d x = vbn * n + m;
          Vector6<double> out;
          out << x, r_v.cross(x);
          out += tan.transpose() * (vb - m);
          return Vector6<double>(rho * out);
        };
        auto dp_dr_of = [&](const Eigen::Vector3d& m) -> Eigen::Vector3d {
          return rho * (vbn * n + m).cross(omega_v);
        };
        const Vector6<double> dp0_dnu = dp_dnu_of(mt0, tangential0);
        const Vector6<double> dpl_dnu = dp_dnu_of(mt, tangential) - dp0_dnu;
        const Eigen::Vector3d dp0_dr = dp_dr_of(mt0), dpl_dr = dp_dr_of(mt) - dp0_dr;
        const double plk = kv * pl;
        Eigen::Matrix<double, 6, 10> dw;
        dw.template rightCols<6>() = (-area_v * h) * dp0_dnu.transpose() + (-area_v * kv * hl) * dpl_dnu.transpose();
        for (int j = 0; j < 4; ++j) {
          const Eigen::Vector3d dr(r.x().v[j], r.y().v[j], r.z().v[j]);
          Vector6<double> col = (-(area.v[j] * p0 + area_v * dp0_dr.dot(dr))) * h -
                                (area.v[j] * plk + area_v * kv * dpl_dr.dot(dr)) * hl;
          col.template tail<3>() -= area_v * (p0 * dr.cross(n) + plk * dr.cross(nl));
          dw.col(j) = col;
        }
        Vector6<S> ws;
        for (int i = 0; i < 6; ++i) {
          ws[i].a = w[i];
          ws[i].v = dw.row(i).transpose();
        }
        S as(area_v);
        as.v.template head<4>() = area.v;
        sink(ws, wl, as);
      }
    };
    auto vertex = [&](int i) -> Vector3<G> { return f.vertex_rel[i].template cast<G>(); };
    const Vector3<G> p0 = vertex(tri[0]), p1 = vertex(tri[1]), p2 = vertex(tri[2]);
    const int wet_count = int(w0) + int(w1) + int(w2);
    if (wet_count == 3) {
      piece(p0, p1, p2);
      return;
    }
    auto height_g = [&](int i) -> G {
      if constexpr (kJet) {
        const Eigen::Vector3d& q = f.vertex_rel[i];
        return up_g.x() * q.x() + up_g.y() * q.y() + up_g.z() * q.z() + z_g;
      } else {
        return height_v(i);
      }
    };
    const G h0 = height_g(tri[0]), h1 = height_g(tri[1]), h2 = height_g(tri[2]);
    // The odd vertex first, winding kept (as the reference does).
    const bool odd_is_wet = wet_count == 1;
    const Vector3<G>*a = &p0, *b = &p1, *c = &p2;
    const G *ha = &h0, *hb = &h1, *hc = &h2;
    int ib = tri[1], ic = tri[2];
    if (w0 != odd_is_wet) {
      if (w1 == odd_is_wet) {
        a = &p1, b = &p2, c = &p0, ha = &h1, hb = &h2, hc = &h0, ib = tri[2], ic = tri[0];
      } else {
        a = &p2, b = &p0, c = &p1, ha = &h2, hb = &h0, hc = &h1, ib = tri[0], ic = tri[1];
      }
    }
    const Vector3<G> ab = *a + (*ha / (*ha - *hb)) * (*b - *a);
    const Vector3<G> ac = *a + (*ha / (*ha - *hc)) * (*c - *a);
    if (odd_is_wet) {
      piece(*a, ab, ac);
    } else if (split_quad_along_ab_c(mesh.vertices[ib], mesh.vertices[ic])) {
      piece(ab, *b, *c);
      piece(ab, *c, ac);
    } else {
      piece(ab, *b, ac);
      piece(*b, *c, ac);
    }
  };

  // The tree walk. `form` collects the 6 x 21 forms of the wholly wet nodes (and, with Jets,
  // of the wholly wet triangles of cut leaves); with doubles those triangles go straight
  // into `direct`. The clipped pieces go into the S sums.
  constexpr int kLift = DisselPressureTables::kLiftPairCount;
  Eigen::Matrix<double, 6, 21> form = f.deep_form;
  Eigen::Matrix<double, 3, kLift> form_lift = f.deep_form_lift;
  double area = f.deep_area_m2;
  Vector6<double> direct = Vector6<double>::Zero();
  Eigen::Vector3d direct_lift = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 21, 1> products_v;
  {
    int pair = 0;
    for (int a = 0; a < 6; ++a)
      for (int b = a; b < 6; ++b, ++pair) products_v[pair] = xv[4 + a] * xv[4 + b];
  }
  Vector6<S> wrench_s = Vector6<S>::Zero();
  Eigen::Vector3d lift_s = Eigen::Vector3d::Zero();
  S area_s = S(0.0);
  auto add_piece = [&](const Vector6<S>& w, const Eigen::Vector3d& wl, const S& a) {
    wrench_s += w;
    lift_s += wl;
    area_s += a;
  };
  constexpr int kWet = 0, kDry = 1, kCut = 2;
  auto status = [&](const DisselPressureTables::Node& n) {
    const double centre = up_v.dot(n.centre - cog) + z_v;
    const double spread = up_abs.dot(n.half);
    if (centre + spread < 0.0) return kWet;
    if (centre - spread > 0.0) return kDry;
    return kCut;
  };
  // A leaf the waterline may cut: the heights of its own vertices, then triangle by
  // triangle (wholly wet: its form; cut: clipped).
  auto leaf = [&](const DisselPressureTables::Node& n) {
    double height[3 * DisselPressureTables::kMaxLeaf];
    const int v0 = f.leaf_vertex_begin[n.left_or_leaf()], v1 = f.leaf_vertex_begin[n.left_or_leaf() + 1];
    for (int v = v0; v < v1; ++v) height[v - v0] = up_v.dot(f.leaf_vertex_rel[v]) + z_v;
    for (int j = n.begin; j < n.end; ++j) {
      const auto& local = f.facet_local[j];
      const bool w0 = height[local[0]] < 0.0, w1 = height[local[1]] < 0.0, w2 = height[local[2]] < 0.0;
      const int wet_count = int(w0) + int(w1) + int(w2);
      if (wet_count == 0) continue;
      const int t = f.order[j];
      if (wet_count == 3) {
        area += f.facet_area_m2[t];
        if constexpr (kJet) {
          form.noalias() += f.facet_h[t] * f.facet_k[t].transpose();
          f.add_lateral(t, form);
          if (track_lift) form_lift.noalias() += f.facet_form_lift(t);
        } else {
          double pl;
          direct += f.facet_wrench(t, products_v, pl);
          if (track_lift) direct_lift += f.facet_h_lateral[t] * pl;
        }
        continue;
      }
      wet_pieces(t, w0, w1, w2, add_piece);
    }
  };
  // From each node of the frontier (the largest nodes that are all deep or have no deep
  // triangle): a deep one that is still wholly wet is in deep_form and costs nothing; one
  // that is not is taken out of it and walked like the others: wholly wet, add its form;
  // wholly dry, skip it; cut, descend, down to the leaves.
  int stack[128];
  for (const int start : f.frontier) {
    const DisselPressureTables::Node& s0 = f.nodes[start];
    const int st0 = status(s0);
    if (s0.kind == DisselPressureTables::kDeep) {
      if (st0 == kWet) continue;
      form -= f.node_form[start];
      if (track_lift) form_lift -= f.node_form_lift[start];
      area -= s0.area_m2;
    }
    if (st0 == kDry) continue;
    if (st0 == kWet) {
      form += f.node_form[start];
      if (track_lift) form_lift += f.node_form_lift[start];
      area += s0.area_m2;
      continue;
    }
    int top = 0;
    stack[top++] = start;
    bool first = true;
    while (top > 0) {
      const int i = stack[--top];
      const DisselPressureTables::Node& n = f.nodes[i];
      const int st = first ? kCut : status(n);
      first = false;
      if (st == kDry) continue;
      if (st == kWet) {
        form += f.node_form[i];
        if (track_lift) form_lift += f.node_form_lift[i];
        area += n.area_m2;
        continue;
      }
      if (n.left < 0) {
        leaf(n);
      } else {
        stack[top++] = n.left;
        stack[top++] = n.right;
      }
    }
  }

  // The form part: W_i = sum over pairs of form(i, pair) nu_a nu_b, with the lift at full
  // circulation; with track_lift, (kv - 1) times the lift's part joins it, and with Jets the
  // derivative in kappa is added after the widening, from the lift's value at full
  // circulation (exact: the wrench is linear in kappa). The clipped pieces are at kv already.
  Vector6<S> wrench;
  Vector3<S> lift = Vector3<S>::Zero();
  if constexpr (kJet) {
    Eigen::Matrix<S, 21, 1> products;
    int pair = 0;
    for (int a = 0; a < 6; ++a)
      for (int b = a; b < 6; ++b, ++pair) products[pair] = nu[a] * nu[b];
    for (int i = 0; i < 6; ++i) {
      S sum = S(0.0);
      for (int p = 0; p < 21; ++p) sum += form(i, p) * products[p];
      wrench[i] = sum;
    }
    if (track_lift) {
      for (int i = 0; i < 3; ++i) {
        S sum = S(0.0);
        for (int p = 0; p < kLift; ++p) sum += form_lift(i, p) * products[DisselPressureTables::kLiftPairs[p]];
        lift[i] = sum;
      }
    }
  } else {
    wrench = form * products_v + direct;
    if (track_lift) {
      Eigen::Matrix<double, kLift, 1> lift_products_v;
      for (int i = 0; i < kLift; ++i) lift_products_v[i] = products_v[DisselPressureTables::kLiftPairs[i]];
      lift = form_lift * lift_products_v + direct_lift;
    }
  }
  if (track_lift) {
    for (int i = 0; i < 3; ++i) {
      wrench[2 * i + 1] += (kv - 1.0) * lift[i];
      lift_s[i] += value_of(lift[i]);
    }
  }
  for (int i = 0; i < 3; ++i) {
    out.pressure.force[i] = widen<T>(S(wrench[i] + wrench_s[i]), inputs);
    out.pressure.moment[i] = widen<T>(S(wrench[i + 3] + wrench_s[i + 3]), inputs);
  }
  // d/d kappa: kappa's own derivatives (dk has the value 0) times a lift's (Y, K, N) at full
  // circulation.
  const T dk = s.lift_fraction - T(kv);
  auto add_kappa_derivative = [&](Wrench<T>& w, const Eigen::Vector3d& lift_full) {
    w.force[1] += dk * lift_full[0];
    w.moment[0] += dk * lift_full[1];
    w.moment[2] += dk * lift_full[2];
  };
  if (kJet && track_lift) add_kappa_derivative(out.pressure, lift_s);
  out.wetted_area = widen<T>(S(area_s + area), inputs);

  // The blocking strip: its candidates, walked in order of the lower end of their girth
  // extent while that is inside the strip; every weight is alpha + beta_d half_d +
  // beta_r half_r on its branch, so the sums are kept per coefficient, in S.
  out.blocked = Wrench<T>();
  out.effect_area = T(0.0);
  if (!s.blocking) return;
  const T half_drift = T(0.5) * s.width_drift, half_roll = T(0.5) * s.width_roll;
  const double half_d = value_of(half_drift), half_r = value_of(half_roll);
  std::array<Vector6<S>, 3> bw;
  std::array<Eigen::Vector3d, 3> bwl;
  std::array<S, 3> ba;
  for (int c = 0; c < 3; ++c) bw[c] = Vector6<S>::Zero(), bwl[c].setZero(), ba[c] = S(0.0);
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 1 ? 1.0 : -1.0;
    const bool drift_here = sign * s.leeward > 0.0, roll_here = sign * s.heeled_down > 0.0;
    double reach = -std::numeric_limits<double>::infinity();
    if (drift_here) reach = std::max(reach, half_d);
    if (roll_here) reach = std::max(reach, half_r);
    const std::vector<int>& list = f.strip_facets[side];
    const std::vector<double>& lower = f.strip_lower_m[side];
    for (std::size_t j = 0; j < list.size() && lower[j] < reach; ++j) {
      const int t = list[j];
      const auto& tri = mesh.triangles[t];
      const bool w0 = height_v(tri[0]) < 0.0, w1 = height_v(tri[1]) < 0.0, w2 = height_v(tri[2]) < 0.0;
      if (!(w0 || w1 || w2)) continue;
      StripBranch bd, br;
      if (drift_here) bd = strip_branch(half_d, d.bilge_distance_m[t], d.strip_ramp_m[t]);
      if (roll_here) br = strip_branch(half_r, d.bilge_distance_m[t], d.strip_ramp_m[t]);
      const double weight = 0.0 + bd.value + br.value;
      if (!(weight > 0.0)) continue;
      const std::array<double, 3> coef =
          weight > 1.0 ? std::array<double, 3>{1.0, 0.0, 0.0} : std::array<double, 3>{bd.alpha + br.alpha, bd.beta, br.beta};
      wet_pieces(t, w0, w1, w2, [&](const Vector6<S>& w, const Eigen::Vector3d& wl, const S& a) {
        for (int c = 0; c < 3; ++c) {
          if (coef[c] == 0.0) continue;
          bw[c] += w * S(coef[c]);
          bwl[c] += wl * coef[c];
          ba[c] += a * coef[c];
        }
      });
    }
  }
  const std::array<T, 3> scale = {T(1.0), half_drift, half_roll};
  for (int c = 0; c < 3; ++c) {
    for (int i = 0; i < 3; ++i) {
      out.blocked.force[i] += scale[c] * widen<T>(bw[c][i], inputs);
      out.blocked.moment[i] += scale[c] * widen<T>(bw[c][i + 3], inputs);
    }
    if (kJet && track_lift) add_kappa_derivative(out.blocked, value_of(scale[c]) * bwl[c]);
    out.effect_area += scale[c] * widen<T>(ba[c], inputs);
  }
}

}  // namespace detail

}  // namespace dissel
