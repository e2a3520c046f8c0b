// The submerged-body fast path (geometry/submerged_body.h) against the reference it replaces
// in the right-hand side, integrate_submerged with a Jet through every clipped vertex: the
// volume and first moment about G, and every derivative, on the 5514 offsets hull (5892
// facets) at attitudes where the waterline cuts many facets, at 30 deg of heel, in trim,
// nearly emerged, wholly submerged and out of the water; then closed forms on a box barge,
// the right-hand side's hydrostatic wrench with Jet<13>, and the table cache.
#include "dissel/geometry/submerged_body.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "dissel/dynamics/rhs.h"
#include "dissel/geometry/submerged.h"
#include "dissel/io/ship_file.h"
#include "support/test_meshes.h"
#include "support/test_util.h"

namespace dissel {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kRelative = 1e-9;

const Ship& ship5514() {
  static const Ship s = load_ship(test::project_path("data/ships/5514.json"));
  return s;
}

// |a - b| within kRelative of the larger of |b| and `scale` (the size of the quantity the
// component belongs to: a component that vanishes by symmetry is compared on that scale).
double worst_relative = 0;  // the largest |a - b| / scale seen, printed by the tests
void expect_close(double a, double b, double scale, const std::string& what) {
  const double s = std::max(std::abs(b), scale);
  if (s > 0) worst_relative = std::max(worst_relative, std::abs(a - b) / s);
  EXPECT_NEAR(a, b, kRelative * s) << what;
}

// The attitude as Jets: x, y, z of G (earth), roll, pitch, yaw.
using J6 = ceres::Jet<double, 6>;
struct Attitude {
  const char* name;
  double x, y, z, roll, pitch, yaw;
};

struct Compared {
  int cut_facets = 0;
  double volume = 0;
};

// The reference and the fast path at one attitude, value and the six derivatives.
Compared compare_at(const TriangleMesh& mesh, const Eigen::Vector3d& cog, const SubmergedBodyTables& tables,
                    const Attitude& a) {
  const J6 x(a.x, 0), y(a.y, 1), z(a.z, 2), roll(a.roll, 3), pitch(a.pitch, 4), yaw(a.yaw, 5);
  const Matrix3<J6> r = rotation_from_euler<J6>(roll, pitch, yaw);
  const Vector3<J6> cog_earth(x, y, z);
  Placement<J6> p;
  p.rotation = r;
  p.translation = cog_earth - r * cog.cast<J6>();
  const SubmergedIntegrals<J6> ref = integrate_submerged(mesh, p);
  // The reference's moment about G in the hull frame: R^T (int x_e dV - V G_e).
  const Vector3<J6> ref_moment = r.transpose() * (ref.volume_moment - ref.volume * cog_earth);

  const Vector3<J6> up(r(2, 0), r(2, 1), r(2, 2));
  const SubmergedBody<J6> fast = submerged_body(tables, up, z);

  const std::string at = std::string(" at ") + a.name;
  // Scales: the volume, and the largest moment component, for the values; for the
  // derivatives the largest derivative of the same output, and at least the value's scale
  // per metre or radian (wholly submerged, every derivative is round-off about zero).
  const double volume_scale = std::abs(ref.volume.a);
  double moment_scale = 0;
  for (int k = 0; k < 3; ++k) moment_scale = std::max(moment_scale, std::abs(ref_moment[k].a));
  expect_close(fast.volume.a, ref.volume.a, volume_scale, "volume" + at);
  const double dv_scale = std::max(ref.volume.v.cwiseAbs().maxCoeff(), volume_scale);
  for (int j = 0; j < 6; ++j)
    expect_close(fast.volume.v[j], ref.volume.v[j], dv_scale, "dV/d" + std::to_string(j) + at);
  for (int k = 0; k < 3; ++k) {
    expect_close(fast.moment[k].a, ref_moment[k].a, moment_scale, "M" + std::to_string(k) + at);
    const double dm_scale = std::max(ref_moment[k].v.cwiseAbs().maxCoeff(), moment_scale);
    for (int j = 0; j < 6; ++j)
      expect_close(fast.moment[k].v[j], ref_moment[k].v[j], dm_scale,
                   "dM" + std::to_string(k) + "/d" + std::to_string(j) + at);
  }
  // Horizontal position and heading do not move the submerged body relative to the hull.
  for (int j : {0, 1, 5}) {
    EXPECT_EQ(fast.volume.v[j], 0.0);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(fast.moment[k].v[j], 0.0);
  }

  Compared c;
  c.volume = ref.volume.a;
  const Matrix3<double> rv = rotation_from_euler<double>(a.roll, a.pitch, a.yaw);
  for (const auto& t : mesh.triangles) {
    int wet = 0;
    for (int k = 0; k < 3; ++k) wet += (rv.row(2).dot(mesh.vertices[std::size_t(t[std::size_t(k)])] - cog) + a.z) < 0.0;
    c.cut_facets += wet == 1 || wet == 2;
  }
  return c;
}

TEST(SubmergedBody, MatchesTheFullJetClippingOnThe5514Hull) {
  const Ship& ship = ship5514();
  const TriangleMesh& mesh = ship.hull;
  ASSERT_EQ(mesh.triangles.size(), 5892u);
  const Eigen::Vector3d cog = ship.centre_of_gravity_m;
  const SubmergedBodyTables tables = build_submerged_body_tables(mesh, cog);
  const double kg = cog.z(), draft = ship.particulars.draft_m, depth = ship.particulars.depth_m;
  const double z_rest = kg - draft;  // G above the calm water when floating level at the draft
  const Attitude cases[] = {
      {"rest", 0.0, 0.0, z_rest, 0.0, 0.0, 0.0},
      {"rest, far along the track and turned", 4.8e3, -2.1e3, z_rest, 0.0, 0.0, 2.7},
      {"heel 30 deg", 35.0, -12.0, z_rest + 0.3, 30 * kDeg, 0.0, 0.4},
      {"heel -30 deg", 0.0, 0.0, z_rest, -30 * kDeg, 0.0, 0.0},
      {"trim 1.5 deg bow down, heel 2 deg", 10.0, 5.0, z_rest - 0.2, 2 * kDeg, 1.5 * kDeg, -1.0},
      {"trim 2 deg by the stern, heaving down", 0.0, 0.0, z_rest - 1.5, -1 * kDeg, -2 * kDeg, 0.0},
      {"nearly emerged: 0.25 m at the keel", 0.0, 0.0, kg - 0.25, 1 * kDeg, 0.2 * kDeg, 0.0},
      {"deck edge in the water", 0.0, 0.0, z_rest, 48 * kDeg, 0.5 * kDeg, 0.0},
  };
  worst_relative = 0;
  for (const Attitude& a : cases) {
    const Compared c = compare_at(mesh, cog, tables, a);
    std::cout << a.name << ": " << c.cut_facets << " facets cut, V " << c.volume << " m^3\n";
    EXPECT_GT(c.volume, 0.0) << a.name;
    // The waterline really cuts the hull across many facets (not a trivial case).
    EXPECT_GT(c.cut_facets, 100) << a.name;
  }
  // Wholly submerged (the closed hull's volume, no cap) and wholly out of the water.
  const Compared under = compare_at(mesh, cog, tables, {"submerged", 0, 0, kg - depth - 10.0, 0.1, 0.05, 0.3});
  EXPECT_EQ(under.cut_facets, 0);
  EXPECT_NEAR(under.volume, signed_volume(mesh), 1e-9 * under.volume);
  std::cout << "largest difference from the reference, relative: " << worst_relative << "\n";
  const SubmergedBody<double> out =
      submerged_body<double>(tables, Eigen::Vector3d(0, 0, 1), kg + 5.0);  // baseline 5 m above the water
  EXPECT_EQ(out.volume, 0.0);
  EXPECT_EQ(out.moment, Eigen::Vector3d::Zero());
}

TEST(SubmergedBody, DoubleAndJetPathsGiveTheSameValues) {
  const Ship& ship = ship5514();
  const SubmergedBodyTables tables = build_submerged_body_tables(ship.hull, ship.centre_of_gravity_m);
  const Eigen::Vector3d up = rotation_from_euler<double>(0.2, -0.03, 1.0).row(2).transpose();
  const double z = 2.1;
  const SubmergedBody<double> d = submerged_body<double>(tables, up, z);
  using J = ceres::Jet<double, 13>;
  const Vector3<J> upj(J(up.x(), 0), J(up.y(), 1), J(up.z(), 2));
  const SubmergedBody<J> j = submerged_body<J>(tables, upj, J(z, 3));
  EXPECT_EQ(d.volume, j.volume.a);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(d.moment[k], j.moment[k].a);
  // The Jet's derivatives in (up, z) are the gradients themselves; the other 9 are zero.
  const SubmergedBodyValues g = integrate_submerged_body(tables, up, z, true);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(j.volume.v[i], g.volume_gradient(i));
  for (int i = 4; i < 13; ++i) EXPECT_EQ(j.volume.v[i], 0.0);
}

TEST(SubmergedBody, BoxBargeClosedForms) {
  // Upright at draft T about G = (L/2, 0, KG): V = L B T, M = V (0, 0, T/2 - KG); the cap is
  // the waterplane L x B at height T - KG, so dV/dz = -L B, dV/dup = -(0, 0, (T - KG) L B),
  // dM_x/dup_x = -B L^3/12, dM_y/dup_y = -L B^3/12 (the waterplane's second moments: the
  // metacentric radii times V), dM_z/dz = -(T - KG) L B.
  const double L = 60.0, B = 10.0, D = 8.0, T = 3.0, KG = 4.0;
  const TriangleMesh box = test::make_box(L, B, D, 4);
  const Eigen::Vector3d g(L / 2, 0.0, KG);
  const SubmergedBodyTables tables = build_submerged_body_tables(box, g);
  const double z = KG - T;
  const SubmergedBodyValues s = integrate_submerged_body(tables, Eigen::Vector3d(0, 0, 1), z, true);
  const double V = L * B * T, Awp = L * B;
  EXPECT_NEAR(s.volume, V, 1e-10 * V);
  EXPECT_NEAR(s.moment.x(), 0.0, 1e-10 * V * L);
  EXPECT_NEAR(s.moment.y(), 0.0, 1e-10 * V * L);
  EXPECT_NEAR(s.moment.z(), V * (T / 2 - KG), 1e-10 * V * L);
  EXPECT_NEAR(s.volume_gradient(3), -Awp, 1e-10 * Awp);
  EXPECT_NEAR(s.volume_gradient(0), 0.0, 1e-10 * Awp * L);
  EXPECT_NEAR(s.volume_gradient(1), 0.0, 1e-10 * Awp * L);
  EXPECT_NEAR(s.volume_gradient(2), -(T - KG) * Awp, 1e-10 * Awp * L);
  EXPECT_NEAR(s.moment_gradient(0, 0), -B * L * L * L / 12, 1e-10 * B * L * L * L);
  EXPECT_NEAR(s.moment_gradient(1, 1), -L * B * B * B / 12, 1e-10 * B * L * L * L);
  EXPECT_NEAR(s.moment_gradient(0, 1), 0.0, 1e-10 * B * L * L * L);
  EXPECT_NEAR(s.moment_gradient(2, 3), -(T - KG) * Awp, 1e-10 * Awp * L);
  // Heeled by phi about the waterline centre (wall-sided): the volume is kept and B moves
  // by the wedge transfer, TCB = -B^2 tan(phi) / (12 T), VCB = T/2 + B^2 tan^2(phi) / (24 T)
  // in the hull frame (as hydrostatics_test holds for integrate_submerged).
  const double phi = 0.2;
  const Eigen::Vector3d up = rotation_from_euler<double>(phi, 0.0, 0.0).row(2).transpose();
  // The waterline centre (L/2, 0, T) is on the water: up . ((L/2, 0, T) - G) + z = 0.
  const double zh = -up.dot(Eigen::Vector3d(L / 2, 0.0, T) - g);
  const SubmergedBodyValues h = integrate_submerged_body(tables, up, zh, false);
  EXPECT_NEAR(h.volume, V, 1e-10 * V);
  EXPECT_NEAR(h.moment.y() / h.volume, -B * B * std::tan(phi) / (12 * T), 1e-10 * L);
  EXPECT_NEAR(h.moment.z() / h.volume + KG, T / 2 + B * B * std::tan(phi) * std::tan(phi) / (24 * T), 1e-10 * L);
}

TEST(SubmergedBody, HydrostaticWrenchMatchesTheReferenceWithJet13) {
  // The right-hand side's wrench (fast path) against hydrostatic_wrench_reference, all 13
  // derivatives (12 states and the rudder angle, as the inverse carries them). The hull
  // force model plays no part here, so "none" spares the potential-flow precompute.
  Ship ship = ship5514();
  ship.forces.hull.model = "none";
  const SimulationModel model = build_simulation_model(ship);
  using J = ceres::Jet<double, 13>;
  struct State {
    const char* name;
    double dz, roll, pitch, yaw;
  };
  const State states[] = {{"rest", 0.0, 0.0, 0.0, 0.3},
                          {"heel 30 deg", 0.2, 30 * kDeg, 0.3 * kDeg, -2.0},
                          {"trim and heave", -0.6, -3 * kDeg, 1.2 * kDeg, 1.0},
                          {"nearly emerged", model.ship.centre_of_gravity_m.z() - 0.3 - model.rest_cog_z_m, 0.5 * kDeg,
                           0.1 * kDeg, 0.0}};
  worst_relative = 0;
  for (const State& s : states) {
    StateVector<double> x = rest_state(model, 9.0, s.yaw);
    x(kX) = 350.0, x(kY) = -120.0, x(kZ) += s.dz, x(kRoll) += s.roll, x(kPitch) += s.pitch;
    StateVector<J> xj;
    for (int i = 0; i < kStateSize; ++i) xj(i) = J(x(i), i < 12 ? i : 12);
    const Matrix3<J> r = rotation_from_euler<J>(xj(kRoll), xj(kPitch), xj(kYaw));
    RhsWorkspace<J> ws;
    J volume, volume_ref;
    const Wrench<J> fast = hydrostatic_wrench(model, xj, r, ws, &volume);
    SubmergedWorkspace<J> ref_ws;
    const Wrench<J> ref = hydrostatic_wrench_reference(model, xj, r, ref_ws, &volume_ref);
    const std::string at = std::string(" at ") + s.name;
    expect_close(volume.a, volume_ref.a, volume_ref.a, "volume" + at);
    // Near rest, weight and buoyancy cancel, so the net force and moment are small
    // differences of large terms: the scale is the weight (force) and the weight times a
    // metre (moment), and per metre or radian for their derivatives.
    const double weight = model.mass_kg * model.ship.water.gravity_m_s2;
    for (int side = 0; side < 2; ++side) {
      const Vector3<J>& a = side == 0 ? fast.force : fast.moment;
      const Vector3<J>& b = side == 0 ? ref.force : ref.moment;
      for (int k = 0; k < 3; ++k) {
        const std::string what = std::string(side == 0 ? "F" : "C") + std::to_string(k) + at;
        expect_close(a[k].a, b[k].a, weight, what);
        const double dscale = std::max(b[k].v.cwiseAbs().maxCoeff(), weight);
        for (int j = 0; j < 13; ++j) expect_close(a[k].v[j], b[k].v[j], dscale, what + " d/dx" + std::to_string(j));
      }
    }
    std::cout << s.name << ": largest difference from the reference so far, relative: " << worst_relative << "\n";
    // And the double path gives the same values.
    RhsWorkspace<double> wsd;
    const Wrench<double> fd = hydrostatic_wrench(model, x, rotation_from_euler<double>(x(kRoll), x(kPitch), x(kYaw)), wsd,
                                                 static_cast<double*>(nullptr));
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(fd.force[k], fast.force[k].a, 1e-13 * fast.force.norm().a);
      EXPECT_NEAR(fd.moment[k], fast.moment[k].a, 1e-13 * fast.moment.norm().a);
    }
  }
}

TEST(SubmergedBody, TablesFollowTheMeshNotItsAddress) {
  // Two boxes of the same size of mesh (same vertex and facet counts) but different lengths:
  // the cache must tell them apart by content, and one workspace serving both in turn must
  // answer for each.
  const double B = 10.0, D = 8.0, T = 3.0;
  Ship a = ship5514();
  a.forces.hull.model = "none";
  Ship b = a;
  a.hull = test::make_box(60.0, B, D, 3);
  b.hull = test::make_box(90.0, B, D, 3);
  for (Ship* s : {&a, &b}) {
    s->particulars.length_pp_m = s == &a ? 60.0 : 90.0;
    s->particulars.draft_m = T;
    s->centre_of_gravity_m = Eigen::Vector3d(0.5 * s->particulars.length_pp_m, 0.0, 3.5);
    s->mass_kg = s->water.density_kg_m3 * s->particulars.length_pp_m * B * T;
  }
  const SimulationModel ma = build_simulation_model(a), mb = build_simulation_model(b);
  RhsWorkspace<double> ws;
  for (const SimulationModel* m : {&ma, &mb, &ma}) {
    const StateVector<double> x = rest_state(*m, 0.0, 0.0);
    double volume = 0;
    hydrostatic_wrench(*m, x, rotation_from_euler<double>(x(kRoll), x(kPitch), x(kYaw)), ws, &volume);
    EXPECT_NEAR(volume, m->ship.particulars.length_pp_m * B * T, 1e-6);
  }
  // The same content at another address shares the cached tables.
  const TriangleMesh copy = a.hull;
  EXPECT_EQ(submerged_body_tables(copy, a.centre_of_gravity_m).get(),
            submerged_body_tables(a.hull, a.centre_of_gravity_m).get());
  EXPECT_NE(submerged_body_tables(a.hull, a.centre_of_gravity_m).get(),
            submerged_body_tables(b.hull, b.centre_of_gravity_m).get());
}

}  // namespace
}  // namespace dissel
