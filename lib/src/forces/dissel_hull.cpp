#include "dissel/forces/dissel_hull.h"
#include "dissel/forces/dissel_hull_pressure.h"  // detail::lateral_normal

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include "dissel/core/error.h"
#include "dissel/core/interpolation.h"
#include "dissel/geometry/clip.h"
#include "dissel/geometry/submerged.h"
#include "dissel/hydro/double_body_cache.h"
#include "dissel/hydro/kelvin.h"
#include "dissel/hydro/lifting_surface.h"

namespace dissel {
namespace {

// The key of the in-process cache: the bytes of everything the precomputed data depend on
// (the mesh, the rest placement, G, the water, the mass and roll gyradius, Lpp, the rudders'
// positions, the options), so that the map compares content, never a hash of it.
std::string cache_key(const Ship& ship, const Eigen::Vector3d& cog, const Placement<double>& rest) {
  std::string key;
  auto put = [&key](double v) { key.append(reinterpret_cast<const char*>(&v), sizeof v); };
  auto put_int = [&key](std::int64_t v) { key.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put_int(std::int64_t(ship.hull.vertices.size()));
  for (const auto& v : ship.hull.vertices) put(v.x()), put(v.y()), put(v.z());
  put_int(std::int64_t(ship.hull.triangles.size()));
  for (const auto& t : ship.hull.triangles) put_int(t[0]), put_int(t[1]), put_int(t[2]);
  for (int i = 0; i < 9; ++i) put(rest.rotation(i));
  put(rest.translation.x()), put(rest.translation.y()), put(rest.translation.z());
  put(cog.x()), put(cog.y()), put(cog.z());
  put(ship.water.density_kg_m3), put(ship.water.kinematic_viscosity_m2_s), put(ship.water.gravity_m_s2);
  put(ship.mass_kg);
  put(ship.radii_of_gyration_m.x());
  put(ship.particulars.length_pp_m);
  put_int(std::int64_t(ship.rudders.size()));
  for (const Rudder& rd : ship.rudders) put(rd.position_m.x()), put(rd.position_m.y()), put(rd.position_m.z());
  const DisselHullOptions& o = ship.forces.hull.dissel;
  put_int(o.lift), put_int(o.friction), put(o.form_factor), put_int(o.curvature_correction), put_int(o.kirchhoff_anchor);
  key += o.wave_resistance;
  return key;
}

struct CentreplaneProfile {
  std::vector<PlanformStation> stations;  // s = depth below the rest waterline, mirrored above
};

// The underwater profile of the hull: at each depth, the fore and aft ends of the section
// of the hull by the plane at that depth (the waterline loops of a clip with the hull raised
// by the depth). Depths are cosine-spaced towards the keel, down to where the section is
// still 5 % of the wetted length long; mirrored about the waterline for the double body.
CentreplaneProfile centreplane_profile(const TriangleMesh& hull, const Placement<double>& rest,
                                       const DoubleBody& body) {
  double deepest = 0.0, x_lo = 1e300, x_hi = -1e300;
  for (const auto& c : body.panels)
    for (const auto& v : c) {
      deepest = std::max(deepest, -body.height_above_waterplane(v));
      x_lo = std::min(x_lo, v.x()), x_hi = std::max(x_hi, v.x());
    }
  constexpr int kLevels = 14;
  std::vector<PlanformStation> lower;
  for (int i = 0; i <= kLevels; ++i) {
    const double depth = deepest * std::sin(0.5 * std::numbers::pi * i / kLevels) * (i == kLevels ? 0.995 : 1.0);
    Placement<double> raised = rest;
    raised.translation.z() += depth;
    const WettedSurface cut = clip_below_plane(hull, raised);
    double lo = 1e300, hi = -1e300;
    for (const auto& loop : cut.waterline_loops)
      for (const auto& p : loop) lo = std::min(lo, p.x()), hi = std::max(hi, p.x());
    if (!(hi - lo > 0.05 * (x_hi - x_lo))) break;
    lower.push_back({depth, hi, lo});  // flow from the bow: leading edge forward
  }
  if (lower.size() < 2)
    throw InputError("dissel hull model", "hull", "an underwater profile for the lifting surface",
                     "a hull whose sections are all shorter than 5 % of its wetted length");
  CentreplaneProfile out;
  for (auto it = lower.rbegin(); it != lower.rend(); ++it)
    if (it->s_m > 0.0) out.stations.push_back({-it->s_m, it->x_le_m, it->x_te_m});
  for (const auto& st : lower) out.stations.push_back(st);
  return out;
}

std::shared_ptr<const DisselHullData> build_uncached(const Ship& ship, const Eigen::Vector3d& cog,
                                                     const Placement<double>& rest) {
  auto out = std::make_shared<DisselHullData>();
  DisselHullData& d = *out;
  d.hull = ship.hull;
  d.cog_hull_m = cog;
  d.density_kg_m3 = ship.water.density_kg_m3;
  d.kinematic_viscosity_m2_s = ship.water.kinematic_viscosity_m2_s;
  d.gravity_m_s2 = ship.water.gravity_m_s2;
  d.length_m = ship.particulars.length_pp_m;
  d.options = ship.forces.hull.dissel;
  d.rest_heel_rad = std::atan2(rest.rotation(2, 1), rest.rotation(2, 2));

  DoubleBodyOptions options;
  options.panel.curvature_correction = d.options.curvature_correction;
  d.body = solve_double_body_cached(ship.hull, rest, cog, d.density_kg_m3, options);
  const DoubleBody& body = d.body;
  const int n_panels = int(body.panels.size());

  // Every hull triangle gets the velocity of the six modes: area-weighted over its own wetted
  // pieces, or, above the rest waterline, the mirror image of the velocity at the nearest
  // wetted panel to its image point (the double-body flow is symmetric about the waterplane:
  // v(M x) = M v(x) with M the reflection).
  const TriangleMesh& mesh = ship.hull;
  const std::size_t n_tri = mesh.triangles.size();
  d.mode_velocity.assign(n_tri, Eigen::Matrix<double, 3, 6>::Zero());
  d.normal.resize(n_tri);
  std::vector<Eigen::Vector3d> centroid(n_tri);
  std::vector<double> area(n_tri), covered(n_tri, 0.0);
  for (std::size_t t = 0; t < n_tri; ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices[tri[0]], b = mesh.vertices[tri[1]], c = mesh.vertices[tri[2]];
    const Eigen::Vector3d raw = (b - a).cross(c - a);
    d.normal[t] = raw.normalized();
    area[t] = 0.5 * raw.norm();
    centroid[t] = (a + b + c) / 3.0;
  }
  for (int k = 0; k < n_panels; ++k) {
    const int t = body.parent_triangle[k];
    d.mode_velocity[t] += body.areas[k] * body.velocity[k];
    covered[t] += body.areas[k];
  }
  const Eigen::Matrix3d mirror = Eigen::Matrix3d::Identity() - 2.0 * body.up * body.up.transpose();
  for (std::size_t t = 0; t < n_tri; ++t) {
    if (covered[t] > 0.0) {
      d.mode_velocity[t] /= covered[t];
      continue;
    }
    const Eigen::Vector3d target = body.height_above_waterplane(centroid[t]) > 0.0 ? body.image(centroid[t])
                                                                                  : centroid[t];
    int best = 0;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (int k = 0; k < n_panels; ++k) {
      const double d2 = (body.centroids[k] - target).squaredNorm();
      if (d2 < best_d2) best_d2 = d2, best = k;
    }
    d.mode_velocity[t] = body.height_above_waterplane(centroid[t]) > 0.0 ? Eigen::Matrix<double, 3, 6>(mirror * body.velocity[best])
                                                                        : body.velocity[best];
  }

  // Sides, and the bilge line of each side: in each of 48 bins along the wetted length, the
  // wetted triangle whose normal is closest to 45 degrees between the side and the bottom.
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min, beam = 0.0;
  for (int k = 0; k < n_panels; ++k) {
    x_min = std::min(x_min, body.centroids[k].x());
    x_max = std::max(x_max, body.centroids[k].x());
    beam = std::max(beam, 2.0 * std::abs(body.centroids[k].y()));
  }
  d.strip_length_m = x_max - x_min;
  d.cross_flow_stations = cross_flow_stations(mesh, x_min, x_max, 60);
  d.side.assign(n_tri, 0.0);
  for (std::size_t t = 0; t < n_tri; ++t) {
    const double y = centroid[t].y();
    if (std::abs(y) > 1e-6 * std::max(beam, 1.0)) d.side[t] = y > 0.0 ? 1.0 : -1.0;
  }
  constexpr int kBins = 48;
  auto bin_of = [&](double x) {
    const int b = int((x - x_min) / std::max(x_max - x_min, 1e-9) * kBins);
    return std::clamp(b, 0, kBins - 1);
  };
  // bilge[side 0 = starboard, 1 = port][bin] = (y, z) and its score.
  std::array<std::vector<Eigen::Vector2d>, 2> bilge;
  std::array<std::vector<double>, 2> score;
  for (int s = 0; s < 2; ++s) bilge[s].assign(kBins, Eigen::Vector2d::Zero()), score[s].assign(kBins, 1e9);
  const double c45 = std::sqrt(0.5);
  for (std::size_t t = 0; t < n_tri; ++t) {
    if (covered[t] <= 0.0 || d.side[t] == 0.0) continue;
    const int s = d.side[t] > 0.0 ? 1 : 0, b = bin_of(centroid[t].x());
    const Eigen::Vector3d& n = d.normal[t];
    const double sc = std::abs(n.dot(-body.up) - c45) + std::abs(std::abs(n.y()) - c45);
    if (sc < score[s][b]) score[s][b] = sc, bilge[s][b] = Eigen::Vector2d(centroid[t].y(), centroid[t].z());
  }
  d.bilge_distance_m.assign(n_tri, 1e9);
  d.strip_ramp_m.assign(n_tri, 1.0);
  for (std::size_t t = 0; t < n_tri; ++t) {
    d.strip_ramp_m[t] = std::sqrt(2.0 * area[t]) + 1e-9;
    if (d.side[t] == 0.0) continue;
    const int s = d.side[t] > 0.0 ? 1 : 0, b = bin_of(centroid[t].x());
    if (score[s][b] > 1.0) continue;  // no bilge found in this bin (the bow or stern ends)
    d.bilge_distance_m[t] = (Eigen::Vector2d(centroid[t].y(), centroid[t].z()) - bilge[s][b]).norm();
  }

  // Lift: a vortex lattice on the double body's centreplane profile (hydro/lifting_surface.h),
  // span along -up through the rest waterline, so that the image doubles the span to 2T and
  // the Kutta condition holds along the stern profile. Its unit sheets per unit sway velocity,
  // roll rate and yaw rate (onset w = -v + p (z - z_cg) - r (x - x_cg), the lateral velocity of
  // the centreplane point relative to the water) are sampled at every hull triangle and put on
  // the hull as +/- gamma/2 of tangential velocity along the stream (+ on the port side). The
  // image half of the span (above the waterline) takes the onset of its mirror point below:
  // the rigid lid's image moves laterally with the hull in sway, yaw and roll alike.
  d.lift_per_sway.assign(n_tri, 0.0);
  d.lift_per_roll_rate.assign(n_tri, 0.0);
  d.lift_per_yaw_rate.assign(n_tri, 0.0);
  if (d.options.lift) {
    const CentreplaneProfile profile = centreplane_profile(ship.hull, rest, body);
    d.lift_planform = profile.stations;
    LiftingSurfaceGeometry g;
    g.chord_axis = (Eigen::Vector3d::UnitX() - body.up * body.up.x()).normalized();
    g.span_axis = -body.up;
    g.origin = -body.offset * body.up;  // the hull-frame point on the waterplane above x = 0
    g.stream = StreamDirection::kMinusChord;
    g.stations = profile.stations;
    LatticeOptions lo;
    lo.chordwise_panels = 16;
    lo.spanwise_panels = 16;
    const LiftingSurface surface(g, lo);
    const SheetSolution per_sway = surface.solve_uniform();           // times -v
    const SheetSolution per_yaw = surface.solve_linear(cog.x());      // times -r
    // Roll rate p about the x axis through G moves the centreplane point r = (x, 0, z) - G
    // laterally by (p e_x x r)_y = -p r_z: the onset w = +p r_z, at the mirror point below for
    // the image half.
    const VortexLattice& lat = surface.lattice();
    Eigen::VectorXd roll_onset(surface.panel_count());
    for (int k = 0; k < surface.panel_count(); ++k)
      roll_onset[k] = (surface.point(lat.collocation_x_m[k], std::abs(lat.collocation_s_m[k])) - cog).z();
    const SheetSolution per_roll = surface.solve(roll_onset);        // times +p
    const double stream_x = surface.lattice().stream_direction.x();  // -1: flow from the bow
    for (std::size_t t = 0; t < n_tri; ++t) {
      if (d.side[t] == 0.0) continue;
      const Eigen::Vector3d rel = centroid[t] - g.origin;
      const double x = g.chord_axis.dot(rel), depth = g.span_axis.dot(rel);
      const double half = 0.5 * d.side[t] * stream_x;
      d.lift_per_sway[t] = -half * surface.sheet_strength_at(per_sway, x, depth);
      d.lift_per_yaw_rate[t] = -half * surface.sheet_strength_at(per_yaw, x, depth);
      d.lift_per_roll_rate[t] = half * surface.sheet_strength_at(per_roll, x, depth);
    }
    // At each rudder: where the flow leaves the stern profile at the rudder's depth. The
    // Kutta condition makes it leave along the centreplane, so there the sheet cancels the
    // onset w = -v - r (x_TE - x_G): it induces v + r (x_TE - x_G) laterally, which the wake
    // carries to a blade close behind (rudder.h). (The lattice's own induced velocity at a point of its
    // wake plane is not used: between the discrete trailing legs it swings with the distance
    // to the nearest one, by a factor of 3 and in sign at the KVLCC2's rudder.)
    std::vector<double> station_depth, station_x_te;
    for (const PlanformStation& st : profile.stations) station_depth.push_back(st.s_m), station_x_te.push_back(st.x_te_m);
    for (const Rudder& rd : ship.rudders) {
      const double depth =
          std::clamp(g.span_axis.dot(rd.position_m - g.origin), station_depth.front(), station_depth.back());
      const double x_te = interpolate_held(station_depth, station_x_te, depth);
      d.rudder_trailing_edge_x_m.push_back(surface.point(x_te, depth).x());
    }
  }

  // The roll natural frequency of [BK4] from the rest hydrostatics and inertia.
  const SubmergedIntegrals<double> s = integrate_submerged(ship.hull, rest);
  const double yf = s.waterplane_moment.y() / s.waterplane_area;
  const double it = s.waterplane_yy - s.waterplane_area * yf * yf;
  const double z_g = rest.to_earth(cog).z();
  const double gm = s.centre_of_buoyancy().z() + it / s.volume - z_g;
  const double ixx = ship.mass_kg * ship.radii_of_gyration_m.x() * ship.radii_of_gyration_m.x();
  d.roll_natural_frequency_rad_s =
      gm > 0.0 ? std::sqrt(ship.mass_kg * d.gravity_m_s2 * gm / (ixx + body.added_mass(3, 3))) : 0.0;
  d.rest_wetted_area_m2 = s.wetted_area;

  if (d.options.wave_resistance == "michell") {
    // Thin-ship (Michell) wave resistance of the hull at its rest draft, tabulated once in the
    // Froude number (hydro/kelvin.h; docs/far-field.md), C_w on the rest wetted area.
    const double draft = -body.offset;  // waterline height above the hull-frame origin (level rest)
    ThinShipOptions thin;
    thin.quadrature_points = 3;
    HavelockOptions havelock;
    havelock.lambda_points = 1000;
    d.wave_froude.push_back(0.0);
    d.wave_cw.push_back(0.0);
    for (double fn = 0.10; fn <= 0.5001; fn += 0.025) {
      const double u = fn * std::sqrt(d.gravity_m_s2 * d.length_m);
      KelvinFlow flow;
      flow.speed_m_s = u;
      flow.gravity_m_s2 = d.gravity_m_s2;
      flow.density_kg_m3 = d.density_kg_m3;
      const double rw = wave_resistance_direct_n(thin_ship_sources(ship.hull, draft, u, thin), flow, havelock);
      d.wave_froude.push_back(fn);
      d.wave_cw.push_back(rw / (0.5 * d.density_kg_m3 * u * u * d.rest_wetted_area_m2));
    }
  }

  if (d.options.kirchhoff_anchor) {
    // The rest pressure integral without lift, blocking or resistance, as a quadratic form:
    // W(e_a) = C_aa and W(e_a + e_b) = C_aa + C_bb + C_ab.
    const std::vector<double> lift_v = d.lift_per_sway, lift_p = d.lift_per_roll_rate, lift_r = d.lift_per_yaw_rate;
    std::fill(d.lift_per_sway.begin(), d.lift_per_sway.end(), 0.0);
    std::fill(d.lift_per_roll_rate.begin(), d.lift_per_roll_rate.end(), 0.0);
    std::fill(d.lift_per_yaw_rate.begin(), d.lift_per_yaw_rate.end(), 0.0);
    const DisselHullModel probe{std::shared_ptr<const DisselHullData>(out.get(), [](const DisselHullData*) {})};
    KinematicState<double> k;
    k.rotation = rest.rotation;
    k.cog_earth = rest.to_earth(cog);
    k.roll = d.rest_heel_rad;
    auto integral = [&](const Vector6<double>& nu) {
      k.velocity = nu.head<3>();
      k.angular_velocity = nu.tail<3>();
      k.speed = std::hypot(nu[0], nu[1]);
      DisselHullBreakdown<double> bd;
      probe.evaluate_reference(k, ModelParameters<double>{}, &bd);
      return bd.pressure.stacked();
    };
    std::array<Vector6<double>, 6> diagonal;
    for (int a = 0; a < 6; ++a) diagonal[a] = integral(Vector6<double>::Unit(a));
    // Only the pairs the anchor replaces (two in-plane motions: u, v, r) or leaves out (two
    // vertical ones: w, p, q); a pair of an in-plane and a vertical motion keeps the pressure
    // integral's own term, so its column stays zero (docs/dissel-hull.md, "Kirchhoff anchor").
    auto vertical = [](int i) { return i >= 2 && i <= 4; };
    int pair = 0;
    for (int a = 0; a < 6; ++a) {
      for (int b = a; b < 6; ++b, ++pair) {
        if (vertical(a) != vertical(b)) continue;
        d.rest_quadratic.col(pair) =
            a == b ? diagonal[a]
                   : Vector6<double>(integral(Vector6<double>::Unit(a) + Vector6<double>::Unit(b)) - diagonal[a] -
                                     diagonal[b]);
      }
    }
    d.lift_per_sway = lift_v;
    d.lift_per_roll_rate = lift_p;
    d.lift_per_yaw_rate = lift_r;
    d.steady_added_mass = body.added_mass;
    for (int i : {2, 4}) d.steady_added_mass.row(i).setZero(), d.steady_added_mass.col(i).setZero();
    // Except the lever part of surge-pitch: the double body's surge added mass acts in its
    // plane of symmetry, the waterplane, so about G at height z_G above it A15 = A51 =
    // -z_G A11. It is geometry, not a vertical response: it puts the -A11 u r side force of
    // a turn at the waterplane rather than at G (a roll moment A51 u r; docs/dissel-hull.md).
    const double z_g_above = body.height_above_waterplane(cog);
    d.steady_added_mass(0, 4) = d.steady_added_mass(4, 0) = -z_g_above * body.added_mass(0, 0);
    d.anchored = true;
  }
  build_pressure_tables(d, rest);
  return out;
}

}  // namespace

std::shared_ptr<const DisselHullData> build_dissel_hull(const Ship& ship, const Eigen::Vector3d& cog_hull_m,
                                                        const Placement<double>& rest) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const DisselHullData>> cache;
  const std::string key = cache_key(ship, cog_hull_m, rest);
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  auto data = build_uncached(ship, cog_hull_m, rest);
  std::lock_guard<std::mutex> lock(mutex);
  if (cache.size() > 16) cache.clear();
  cache.emplace(key, data);
  return data;
}

void build_pressure_tables(DisselHullData& d, const Placement<double>& rest, double margin_m, int leaf_facets) {
  DisselPressureTables& f = d.fast;
  f = DisselPressureTables();
  const TriangleMesh& mesh = d.hull;
  const int n_tri = int(mesh.triangles.size());
  if (n_tri == 0) return;
  const Eigen::Vector3d& cog = d.cog_hull_m;
  const double rho = d.density_kg_m3;
  auto rest_height = [&](const Eigen::Vector3d& p) { return rest.to_earth(p).z(); };
  auto skew = [](const Eigen::Vector3d& r) {
    Eigen::Matrix3d m;
    m << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
    return m;  // m x = r x x
  };
  margin_m = std::max(margin_m, 0.0);
  f.margin_m = margin_m;
  f.leaf_facets = std::clamp(leaf_facets, 1, DisselPressureTables::kMaxLeaf);

  // Per triangle, wholly wet: p = nu^T Q nu with Q = rho/2 (B^T B - G^T P_t G), where
  // V_b = B nu (B = [I, -[r]x]), q = P_t G nu (G = mode velocities + lift along x - B) and
  // P_t = I - n n^T: the reference's piece, term by term. The part without the lift (G0)
  // acts along the normal, -A (n, r x n) p0; the lift's part p - p0 along the lateral
  // normal only, -A (n_y e_y, r x n_y e_y) (p - p0) (detail::lateral_normal).
  f.facet_h.resize(n_tri);
  f.facet_h_lateral.resize(n_tri);
  f.facet_k.resize(n_tri);
  f.facet_k_lift.resize(n_tri);
  f.facet_area_m2.resize(n_tri);
  f.facet_mode_t.resize(n_tri);
  f.facet_tangent_x.resize(n_tri);
  f.vertex_rel.resize(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) f.vertex_rel[i] = mesh.vertices[i] - cog;
  std::vector<Eigen::Vector3d> centroid(n_tri);
  std::vector<char> deep(n_tri, 0);
  for (int t = 0; t < n_tri; ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices[tri[0]], b = mesh.vertices[tri[1]], c = mesh.vertices[tri[2]];
    const Eigen::Vector3d& n = d.normal[t];
    const double area = 0.5 * (b - a).cross(c - a).dot(n);
    const Eigen::Vector3d r = (a + b + c) / 3.0 - cog;
    centroid[t] = (a + b + c) / 3.0;
    Eigen::Matrix<double, 3, 6> B;
    B.leftCols<3>().setIdentity();
    B.rightCols<3>() = -skew(r);
    const Eigen::Matrix<double, 3, 6> G0 = d.mode_velocity[t] - B;
    Eigen::Matrix<double, 3, 6> L = Eigen::Matrix<double, 3, 6>::Zero();
    L(0, 1) = d.lift_per_sway[t];
    L(0, 3) = d.lift_per_roll_rate[t];
    L(0, 5) = d.lift_per_yaw_rate[t];
    const Eigen::Matrix<double, 3, 6> G = G0 + L;
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - n * n.transpose();
    f.facet_mode_t[t] = P * (d.mode_velocity[t] + L);
    f.facet_tangent_x[t] = P * Eigen::Vector3d::UnitX();
    const Matrix6d Q0 = 0.5 * rho * (B.transpose() * B - G0.transpose() * P * G0);
    const Matrix6d QL = 0.5 * rho * (B.transpose() * B - G.transpose() * P * G) - Q0;
    // QL is nonzero only in the rows and columns of sway, roll and yaw, where L is: the pairs
    // kLiftPairs (checked below, so that a change of the pair order cannot go unnoticed).
    int pair = 0, lift_pair = 0;
    for (int i = 0; i < 6; ++i) {
      for (int j = i; j < 6; ++j, ++pair) {
        f.facet_k[t][pair] = i == j ? Q0(i, i) : Q0(i, j) + Q0(j, i);
        const bool lifting = i == 1 || i == 3 || i == 5 || j == 1 || j == 3 || j == 5;
        if (lifting) {
          if (DisselPressureTables::kLiftPairs[lift_pair] != pair)
            throw std::logic_error("build_pressure_tables: kLiftPairs out of step with the pair order");
          f.facet_k_lift[t][lift_pair++] = i == j ? QL(i, i) : QL(i, j) + QL(j, i);
        }
      }
    }
    // The lift's share along n_l = n_y e_y: -A n_y (e_y, r x e_y), r x e_y = (-r_z, 0, r_x).
    const double lateral = -area * detail::lateral_normal(n).y();
    f.facet_h[t] << n, r.cross(n);
    f.facet_h[t] *= -area;
    f.facet_h_lateral[t] = Eigen::Vector3d(lateral, -r.z() * lateral, r.x() * lateral);
    f.facet_area_m2[t] = area;
    deep[t] = rest_height(a) < -margin_m && rest_height(b) < -margin_m && rest_height(c) < -margin_m;
  }

  // The tree: median splits of the centroids along the longest side of their box.
  f.order.resize(n_tri);
  for (int t = 0; t < n_tri; ++t) f.order[t] = t;
  f.nodes.reserve(4 * n_tri / f.leaf_facets + 4);
  f.node_form.reserve(f.nodes.capacity());
  f.node_form_lift.reserve(f.nodes.capacity());
  using LiftForm = Eigen::Matrix<double, 3, DisselPressureTables::kLiftPairCount>;
  auto build = [&](auto&& self, int begin, int end) -> int {
    const int index = int(f.nodes.size());
    f.nodes.emplace_back();
    f.node_form.emplace_back(Eigen::Matrix<double, 6, 21>::Zero());
    f.node_form_lift.emplace_back(LiftForm::Zero());
    DisselPressureTables::Node node;
    node.begin = begin, node.end = end;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo, clo = lo, chi = hi;
    for (int j = begin; j < end; ++j) {
      const int t = f.order[j];
      for (int v = 0; v < 3; ++v) {
        lo = lo.cwiseMin(mesh.vertices[mesh.triangles[t][v]]);
        hi = hi.cwiseMax(mesh.vertices[mesh.triangles[t][v]]);
      }
      clo = clo.cwiseMin(centroid[t]), chi = chi.cwiseMax(centroid[t]);
    }
    node.centre = 0.5 * (lo + hi);
    // Widened by far more than the round-off of a vertex height (1e-14 m on a ship), so that
    // "wholly wet" and "wholly dry" of the box imply them for every vertex as the reference
    // computes its height.
    node.half = 0.5 * (hi - lo) + Eigen::Vector3d::Constant(1e-9 * (1.0 + node.centre.cwiseAbs().maxCoeff()));
    Eigen::Matrix<double, 6, 21> form = Eigen::Matrix<double, 6, 21>::Zero();
    LiftForm form_lift = LiftForm::Zero();
    if (end - begin <= f.leaf_facets) {
      bool all_deep = true;
      for (int j = begin; j < end; ++j) {
        const int t = f.order[j];
        form.noalias() += f.facet_form(t);
        form_lift.noalias() += f.facet_form_lift(t);
        node.area_m2 += f.facet_area_m2[t];
        all_deep = all_deep && deep[t];
      }
      node.kind = all_deep ? DisselPressureTables::kDeep : DisselPressureTables::kPlain;
      node.left = -1 - (int(f.leaf_vertex_begin.size()) - 1);
      std::vector<int> local_ids;
      for (int j = begin; j < end; ++j) {
        for (int v = 0; v < 3; ++v) {
          const int g = mesh.triangles[f.order[j]][v];
          const auto it = std::find(local_ids.begin(), local_ids.end(), g);
          f.facet_local[j][v] = int(it - local_ids.begin());
          if (it == local_ids.end()) local_ids.push_back(g);
        }
      }
      for (const int g : local_ids) f.leaf_vertex_rel.push_back(mesh.vertices[g] - cog);
      f.leaf_vertex_begin.push_back(int(f.leaf_vertex_rel.size()));
    } else {
      int axis = 0;
      (chi - clo).maxCoeff(&axis);
      const int mid = (begin + end) / 2;
      std::nth_element(f.order.begin() + begin, f.order.begin() + mid, f.order.begin() + end,
                       [&](int a, int b) { return centroid[a][axis] < centroid[b][axis]; });
      node.left = self(self, begin, mid);
      node.right = self(self, mid, end);
      const auto& l = f.nodes[node.left];
      const auto& r = f.nodes[node.right];
      form = f.node_form[node.left] + f.node_form[node.right];
      form_lift = f.node_form_lift[node.left] + f.node_form_lift[node.right];
      node.area_m2 = l.area_m2 + r.area_m2;
      node.kind = l.kind == r.kind && l.kind != DisselPressureTables::kMixed ? l.kind : DisselPressureTables::kMixed;
    }
    f.nodes[index] = node;
    f.node_form[index] = form;
    f.node_form_lift[index] = form_lift;
    return index;
  };
  f.facet_local.resize(n_tri);
  f.leaf_vertex_begin.assign(1, 0);
  build(build, 0, n_tri);
  // The deep sum: the largest all-deep nodes.
  auto collect = [&](auto&& self, int i) -> void {
    const auto& n = f.nodes[i];
    if (n.kind != DisselPressureTables::kMixed) f.frontier.push_back(i);
    if (n.kind == DisselPressureTables::kDeep) {
      f.deep_form += f.node_form[i];
      f.deep_form_lift += f.node_form_lift[i];
      f.deep_area_m2 += n.area_m2;
    } else if (n.kind == DisselPressureTables::kMixed) {
      self(self, n.left);
      self(self, n.right);
    }
  };
  collect(collect, 0);

  // The strip candidates of each side, by the lower end of their girth extent.
  for (int side = 0; side < 2; ++side) {
    std::vector<std::pair<double, int>> list;
    for (int t = 0; t < n_tri; ++t)
      if (d.side[t] * (side == 1 ? 1.0 : -1.0) > 0.0)
        list.emplace_back(d.bilge_distance_m[t] - 0.5 * d.strip_ramp_m[t], t);
    std::sort(list.begin(), list.end());
    for (const auto& [lower, t] : list) f.strip_lower_m[side].push_back(lower), f.strip_facets[side].push_back(t);
  }
  f.ready = true;
}

}  // namespace dissel
