#include "dissel/geometry/sections.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "dissel/core/error.h"
#include "dissel/geometry/mesh.h"

namespace dissel {
namespace {

using Points = std::vector<Eigen::Vector2d>;

// A rectangle of half-breadth b and depth d: keel, bilge corner, deck edge.
Points box_section(double b, double d) { return {{0.0, 0.0}, {b, 0.0}, {b, d}}; }

std::vector<Section> prism(const Points& section, std::vector<double> xs) {
  std::vector<Section> out;
  for (double x : xs) out.push_back({x, section, ""});
  return out;
}

// Every edge of a closed, consistently oriented mesh is traversed once in each direction.
void expect_closed_and_oriented(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1);
    const auto reverse = directed.find({edge.second, edge.first});
    ASSERT_NE(reverse, directed.end());
    EXPECT_EQ(reverse->second, 1);
  }
  EXPECT_GT(signed_volume(mesh), 0.0);
}

// For a convex body every facet normal points away from an interior point.
void expect_outward_about(const TriangleMesh& mesh, const Eigen::Vector3d& inside) {
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    EXPECT_GT(normal.dot((a + b + c) / 3.0 - inside), 0.0);
  }
}

// The area between a half-section and the centre plane, up to the deck edge.
double half_section_area(const Points& p) {
  double twice = p.back().x() * p.back().y();  // the deck, from the deck edge to y = 0
  for (std::size_t j = 0; j + 1 < p.size(); ++j) {
    twice += p[j].x() * p[j + 1].y() - p[j + 1].x() * p[j].y();
  }
  return 0.5 * twice;
}

// A flat bottom to (2, 0), a round bilge of radius 1 about (2, 1) given every 30 degrees,
// a vertical side to the deck edge (3, 3): area 2 + pi/4 + 6.
Points bilge_section() {
  Points p = {{0.0, 0.0}, {2.0, 0.0}};
  for (double deg : {30.0, 60.0}) {
    const double t = deg * std::numbers::pi / 180.0;
    p.emplace_back(2.0 + std::sin(t), 1.0 - std::cos(t));
  }
  for (double z : {1.0, 2.0, 3.0}) p.emplace_back(3.0, z);
  return p;
}

InputError loft_error(const std::vector<Section>& sections, int girth_points,
                      SectionCurve curve = SectionCurve::kStraight) {
  try {
    loft_sections(sections, girth_points, "test sections", curve);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", "", "", "");
}

TEST(LoftSections, BoxHasExactVolumeWhenTheBilgeCornerIsAGirthPoint) {
  // Half-breadth 2, depth 6: girth 8, the corner at a quarter of it, so 5 and 9 girth
  // points land on it and the loft is the box itself.
  const double L = 30.0, B = 4.0, D = 6.0;
  for (int girth : {5, 9, 17}) {
    const TriangleMesh mesh =
        loft_sections(prism(box_section(B / 2, D), {0.0, 10.0, 30.0}), girth, "box");
    expect_closed_and_oriented(mesh);
    expect_outward_about(mesh, {L / 2, 0.0, D / 2});
    EXPECT_NEAR(signed_volume(mesh), L * B * D, 1e-10 * L * B * D) << girth;
    const BoundingBox box = bounding_box(mesh);
    EXPECT_EQ(box.min, Eigen::Vector3d(0.0, -B / 2, 0.0));
    EXPECT_EQ(box.max, Eigen::Vector3d(L, B / 2, D));
  }
}

TEST(LoftSections, ResamplingCutsAMissedCornerByTheExpectedArea) {
  // With 4 girth points on that box the samples are at girth 0, 8/3, 16/3, 8: the keel,
  // (2, 2/3), (2, 10/3), (2, 6). The half-section loses the triangle (0,0), (2,0), (2,2/3).
  const Points resampled = resample_by_girth(box_section(2.0, 6.0), 4);
  ASSERT_EQ(resampled.size(), 4u);
  EXPECT_EQ(resampled[0], Eigen::Vector2d(0.0, 0.0));
  EXPECT_NEAR(resampled[1].x(), 2.0, 1e-15);
  EXPECT_NEAR(resampled[1].y(), 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(resampled[2].y(), 10.0 / 3.0, 1e-14);
  EXPECT_EQ(resampled[3], Eigen::Vector2d(2.0, 6.0));

  EXPECT_THROW(resample_by_girth(box_section(2.0, 6.0), 1), std::invalid_argument);
  EXPECT_THROW(resample_by_girth({{0.0, 0.0}}, 3), std::invalid_argument);

  const double L = 7.0;
  const TriangleMesh mesh = loft_sections(prism(box_section(2.0, 6.0), {0.0, L}), 4, "box");
  const double area = 2.0 * (2.0 * 6.0 - 0.5 * 2.0 * (2.0 / 3.0));
  EXPECT_NEAR(signed_volume(mesh), area * L, 1e-12 * area * L);
}

TEST(LoftSections, SmoothCurveKeepsTheBoxCornerAtAnyGirthCount) {
  // The bilge corner is a corner of the smooth curve, so it is always a girth point, and
  // the straight bottom and side stay straight: the loft is the box itself.
  const double L = 30.0, B = 4.0, D = 6.0;
  for (int girth : {3, 4, 6, 10, 25}) {
    const TriangleMesh mesh = loft_sections(prism(box_section(B / 2, D), {0.0, 10.0, 30.0}), girth,
                                            "box", SectionCurve::kSmooth);
    expect_closed_and_oriented(mesh);
    expect_outward_about(mesh, {L / 2, 0.0, D / 2});
    EXPECT_NEAR(signed_volume(mesh), L * B * D, 1e-12 * L * B * D) << girth;
  }
  // With 4 points: the keel, the corner, then the side in two (girth 2 + 6: 1 + 2 intervals).
  const Points resampled = resample_smooth(box_section(2.0, 6.0), 4);
  EXPECT_EQ(resampled, (Points{{0.0, 0.0}, {2.0, 0.0}, {2.0, 3.0}, {2.0, 6.0}}));
  // Too few points for every corner: evenly in girth, as resample_by_girth.
  EXPECT_EQ(resample_smooth(box_section(2.0, 6.0), 2), (Points{{0.0, 0.0}, {2.0, 6.0}}));

  EXPECT_THROW(resample_smooth(box_section(2.0, 6.0), 1), std::invalid_argument);
  EXPECT_THROW(resample_smooth({{0.0, 0.0}}, 3), std::invalid_argument);
}

TEST(LoftSections, SmoothCurveLoftsAStepAndAFlatBottomExactly) {
  const Points stepped = {{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}};
  for (int girth : {5, 6, 9, 20}) {
    const TriangleMesh mesh =
        loft_sections(prism(stepped, {0.0, 3.0}), girth, "stepped", SectionCurve::kSmooth);
    expect_closed_and_oriented(mesh);
    EXPECT_NEAR(signed_volume(mesh), 3.0 * 2.0 * (1.0 * 1.0 + 2.0 * 1.0), 1e-12) << girth;
  }
  const TriangleMesh flat =
      loft_sections(prism(box_section(4.0, 2.0), {1.0, 6.0}), 7, "flat", SectionCurve::kSmooth);
  expect_closed_and_oriented(flat);
  EXPECT_NEAR(signed_volume(flat), 5.0 * 8.0 * 2.0, 1e-12);
}

TEST(LoftSections, SmoothCurvePassesThroughTheCornersAndKeepsStraightRunsStraight) {
  const Points given = bilge_section();
  for (int girth : {9, 25, 100}) {
    const Points p = resample_smooth(given, girth);
    ASSERT_EQ(p.size(), static_cast<std::size_t>(girth));
    EXPECT_EQ(p.front(), given.front());
    EXPECT_EQ(p.back(), given.back());
    EXPECT_NE(std::find(p.begin(), p.end(), Eigen::Vector2d(2.0, 0.0)), p.end()) << girth;
    for (std::size_t k = 1; k < p.size(); ++k) {
      EXPECT_GE(p[k].y(), p[k - 1].y());  // z never decreases
      if (p[k].y() == 0.0) {
        EXPECT_GT(p[k].x(), p[k - 1].x());  // the flat bottom, stepping outward
      }
      if (p[k].y() > 2.0) {
        EXPECT_NEAR(p[k].x(), 3.0, 1e-12);  // the side
      }
      // Off the curve by a fraction of a chord's sagitta (equal area): at most 9 mm.
      EXPECT_LE(p[k].x(), 3.0 + 0.01);
    }
  }
  // With 5 points one vertex stands for the whole bilge: it holds the area by standing
  // out 0.23 m from the side, which is the most it may (the sagitta of its chord).
  const Points coarse = resample_smooth(given, 5);
  EXPECT_EQ(coarse[2], Eigen::Vector2d(2.0, 0.0));
  EXPECT_NEAR(coarse[3].x(), 3.234, 0.001);
}

TEST(LoftSections, SmoothCurveHoldsTheAreaOfTheRoundBilge) {
  // The given polygon cuts 0.4 % of the area from the three chords on the bilge; girth
  // points on it cut more. The smooth curve through the same points is within 3.3e-4 of
  // the circle (measured: -3.1e-4 with 2000 points on it), and the equal-area polygon holds
  // the area of the curve with 9 points as with 2000 (measured within 3.2e-5).
  const Points given = bilge_section();
  const double exact = 2.0 + std::numbers::pi / 4.0 + 6.0;
  EXPECT_NEAR(half_section_area(given) / exact - 1.0, -4.03e-3, 1e-5);
  const double curve = half_section_area(resample_smooth(given, 2000));
  EXPECT_NEAR(curve / exact - 1.0, -3.13e-4, 1e-5);
  for (int girth : {9, 13, 25, 50}) {
    const double area = half_section_area(resample_smooth(given, girth));
    EXPECT_NEAR(area / curve - 1.0, 0.0, 4e-5) << girth;
    const double cut = half_section_area(resample_by_girth(given, girth));
    EXPECT_LT(cut / exact - 1.0, -4.0e-3) << girth;
  }
}

TEST(LoftSections, SmoothCurveLoftsARoundHullTwentyTimesCloser) {
  // A quarter circle of radius 2 given every 22.5 degrees from the keel to the side, then
  // a vertical side of 1 m: section area 2 (pi + 2), prism 10 m long.
  Points round = {{0.0, 0.0}};
  for (int k = 1; k <= 4; ++k) {
    const double t = k * std::numbers::pi / 8.0;
    round.emplace_back(2.0 * std::sin(t), 2.0 - 2.0 * std::cos(t));
  }
  round.emplace_back(2.0, 3.0);
  const double exact = 10.0 * 2.0 * (std::numbers::pi + 2.0);
  for (int girth : {5, 9, 17}) {
    const double smooth = signed_volume(
        loft_sections(prism(round, {0.0, 10.0}), girth, "round", SectionCurve::kSmooth));
    const double straight = signed_volume(loft_sections(prism(round, {0.0, 10.0}), girth, "round"));
    EXPECT_NEAR(smooth / exact - 1.0, 0.0, 8e-4) << girth;  // measured -6.3e-4 .. -7.7e-4
    EXPECT_LT(straight / exact - 1.0, -1.5e-2) << girth;    // measured -1.6e-2 .. -4.1e-2
  }
}

TEST(LoftSections, SmoothCurveFollowsASectionThatBulgesAndNarrows) {
  // A sonar-dome-like section: out to 1.2 m, in to 0.4 m, out to the deck edge. The
  // monotone cubic adds no wiggle: z never decreases, and no point stands out beyond the
  // widest given point by more than the equal-area offset.
  const Points dome = {{0.0, -1.0}, {1.0, -0.5}, {1.2, 0.0}, {0.5, 0.5}, {0.4, 1.0}, {1.5, 2.0}};
  for (int girth : {9, 25, 40}) {
    const Points p = resample_smooth(dome, girth);
    EXPECT_EQ(p.front(), dome.front());
    EXPECT_EQ(p.back(), dome.back());
    for (std::size_t k = 1; k < p.size(); ++k) {
      EXPECT_GT(p[k].y(), p[k - 1].y());
      EXPECT_GT(p[k].x(), 0.0);
      EXPECT_LE(p[k].x(), 1.5 + 0.02);
    }
  }
}

TEST(LoftSections, KeptPointsIgnoreTheCurve) {
  const auto s = prism(bilge_section(), {0.0, 2.0});
  const TriangleMesh a = loft_sections(s, kKeepSectionPoints, "kept");
  const TriangleMesh b = loft_sections(s, kKeepSectionPoints, "kept", SectionCurve::kSmooth);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST(LoftSections, FlatBottomRunsAreFannedIntoTheEndCaps) {
  // Half-breadth 4, depth 2, 7 girth points: five of them on the flat bottom.
  const TriangleMesh mesh = loft_sections(prism(box_section(4.0, 2.0), {1.0, 6.0}), 7, "flat");
  expect_closed_and_oriented(mesh);
  expect_outward_about(mesh, {3.5, 0.0, 1.0});
  EXPECT_NEAR(signed_volume(mesh), 5.0 * 8.0 * 2.0, 1e-12);
  // 2 stations x (keel + 2 x 6 side points + the centre-line points of the cap's two levels
  // above the flat bottom, the side point and the deck edge) vertices.
  EXPECT_EQ(mesh.vertices.size(), 2u * (13u + 2u));
}

TEST(LoftSections, AStepOutwardHalfwayUpIsCappedExactly) {
  // A section with a shelf: width 2 below z = 1, width 4 above, up to z = 2. Girth 4.
  const Points stepped = {{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}};
  for (int girth : {5, 9, kKeepSectionPoints}) {
    const TriangleMesh mesh = loft_sections(prism(stepped, {0.0, 3.0}), girth, "stepped");
    expect_closed_and_oriented(mesh);
    EXPECT_NEAR(signed_volume(mesh), 3.0 * 2.0 * (1.0 * 1.0 + 2.0 * 1.0), 1e-12) << girth;
  }
}

TEST(LoftSections, KeptPointsLoftATaperedBoxExactly) {
  // Corresponding points keep their z, so every side, bottom and deck facet is planar and
  // the volume is the integral of the section area 2 b(x) D over x.
  std::vector<Section> s = {{0.0, box_section(1.0, 3.0), ""}, {4.0, box_section(2.5, 3.0), ""}};
  const TriangleMesh mesh = loft_sections(s, kKeepSectionPoints, "taper");
  expect_closed_and_oriented(mesh);
  EXPECT_NEAR(signed_volume(mesh), 3.0 * 4.0 * (1.0 + 2.5), 1e-12);
}

TEST(LoftSections, KnifeEdgeEndIsWeldedAndClosesExactly) {
  // A knife edge at x = 0 (the line y = 0, 0 <= z <= D) and a V section at x = L: with two
  // girth points this is the solid of the five points O, E, P, S, K, which the plane
  // through O, P, S splits into two tetrahedra of volume b L D / 3 each.
  const double L = 5.0, b = 1.5, D = 2.0;
  std::vector<Section> s = {{0.0, {{0.0, 0.0}, {0.0, D}}, ""}, {L, {{0.0, 0.0}, {b, D}}, ""}};
  const TriangleMesh mesh = loft_sections(s, 2, "wedge");
  expect_closed_and_oriented(mesh);
  // O, E shared by both sides; K, P, S; and C, the centre of the cap's top edge P-S (the
  // cap and the deck are split on the centre plane, so that starboard mirrors port).
  EXPECT_EQ(mesh.vertices.size(), 6u);
  EXPECT_EQ(mesh.triangles.size(), 8u);  // two per side, two of the deck, two of the cap
  EXPECT_NEAR(signed_volume(mesh), 2.0 * b * L * D / 3.0, 1e-12);
  expect_outward_about(mesh, {0.75 * L, 0.0, 0.6 * D});
}

TEST(LoftSections, KnifeEdgesAtBothEndsGiveAClosedManifold) {
  const Points knife = {{0.0, 0.0}, {0.0, 1.0}, {0.0, 3.0}};
  const Points round = {{0.0, 0.0}, {1.0, 0.5}, {1.5, 3.0}};
  std::vector<Section> s = {{0.0, knife, ""}, {2.0, round, ""}, {4.0, round, ""}, {6.0, knife, ""}};
  for (int girth : {2, 3, 11, kKeepSectionPoints}) {
    const TriangleMesh mesh = loft_sections(s, girth, "double knife");
    expect_closed_and_oriented(mesh);
    // A closed surface of genus 0: V - E + F = 2, with E = 3F/2.
    const long v = static_cast<long>(mesh.vertices.size());
    const long f = static_cast<long>(mesh.triangles.size());
    EXPECT_EQ(v - 3 * f / 2 + f, 2) << girth;
    for (const auto& p : mesh.vertices) {
      if (p.x() == 0.0 || p.x() == 6.0) {
        EXPECT_EQ(p.y(), 0.0);
      }
    }
  }
}

TEST(LoftSections, StarboardIsTheMirrorOfPort) {
  const Points section = {{0.0, -1.0}, {0.7, 0.0}, {1.2, 2.0}, {1.3, 4.0}};
  const TriangleMesh mesh = loft_sections(prism(section, {0.0, 1.0, 2.5}), 8, "mirror");
  std::map<std::tuple<double, double, double>, int> points;
  for (const auto& p : mesh.vertices) ++points[{p.x(), p.y(), p.z()}];
  for (const auto& p : mesh.vertices) {
    EXPECT_EQ(points.count({p.x(), p.y() == 0.0 ? 0.0 : -p.y(), p.z()}), 1u);
  }
}

TEST(LoftSections, RejectsFewerThanTwoStations) {
  const InputError e = loft_error(prism(box_section(1, 1), {0.0}), 5);
  EXPECT_EQ(e.source(), "test sections");
  EXPECT_EQ(e.found(), "1 station(s)");
}

TEST(LoftSections, RejectsNonIncreasingXNamingTheStation) {
  const InputError e = loft_error(prism(box_section(1, 1), {0.0, 2.0, 2.0}), 5);
  EXPECT_EQ(e.location(), "station 2 (x = 2 m)");
  EXPECT_NE(std::string(e.what()).find("previous station"), std::string::npos);
}

TEST(LoftSections, UsesTheSectionNameWhenGiven) {
  auto s = prism(box_section(1, 1), {0.0, 2.0});
  s[1].half_breadth_yz = {{0.0, 0.0}, {1.0, 1.0}, {1.0, 0.5}};
  s[1].name = "line 14 (x = 2 m)";
  const InputError e = loft_error(s, 5);
  EXPECT_EQ(e.location(), "line 14 (x = 2 m)");
  EXPECT_NE(e.expected().find("z increasing"), std::string::npos);
}

TEST(LoftSections, RejectsBadHalfSections) {
  struct Case {
    Points section;
    std::string expected_fragment;
  };
  const std::vector<Case> cases = {
      {{{0.0, 0.0}}, "at least two"},
      {{{0.5, 0.0}, {1.0, 1.0}}, "keel"},
      {{{0.0, 0.0}, {-1.0, 1.0}}, "y >= 0"},
      {{{0.0, 0.0}, {1.0, 2.0}, {1.0, 1.0}}, "z increasing"},
      {{{0.0, 0.0}, {1.0, 1.0}, {2.0, 1.0}}, "deck edge"},
      {{{0.0, 0.0}, {2.0, 1.0}, {1.0, 1.0}, {1.0, 2.0}}, "steps outward"},
      {{{0.0, 0.0}, {1.0, std::nan("")}}, "finite"},
  };
  for (const Case& c : cases) {
    auto s = prism(box_section(1, 1), {0.0, 1.0, 2.0});
    s[1].half_breadth_yz = c.section;
    for (SectionCurve curve : {SectionCurve::kStraight, SectionCurve::kSmooth}) {
      const InputError e = loft_error(s, 5, curve);
      EXPECT_EQ(e.location(), "station 1 (x = 1 m)");
      EXPECT_NE(e.expected().find(c.expected_fragment), std::string::npos) << e.what();
    }
  }
}

TEST(LoftSections, RejectsAZeroWidthStationInsideTheHull) {
  auto s = prism(box_section(1, 1), {0.0, 1.0, 2.0});
  s[1].half_breadth_yz = {{0.0, 0.0}, {0.0, 1.0}};
  const InputError e = loft_error(s, 5);
  EXPECT_EQ(e.location(), "station 1 (x = 1 m)");
  EXPECT_NE(e.expected().find("knife edge"), std::string::npos);
}

TEST(LoftSections, RejectsTwoKnifeEdgesWithNothingBetween) {
  const InputError e = loft_error(prism({{0.0, 0.0}, {0.0, 1.0}}, {0.0, 1.0}), 3);
  EXPECT_NE(e.expected().find("some width"), std::string::npos);
}

TEST(LoftSections, RejectsSidesTouchingTheCentrePlaneAboveTheKeel) {
  // A zero-thickness fin under the hull: the resampled points on it have y = 0.
  auto s = prism({{0.0, 0.0}, {0.0, 1.0}, {1.0, 2.0}}, {0.0, 1.0});
  const InputError e = loft_error(s, 5);
  EXPECT_EQ(e.location(), "station 0 (x = 0 m)");
  EXPECT_EQ(e.found(), "y = 0 at girth point 1 (z = 0.603553391)");
  // The smooth curve stays on the fin too (the cubic between two points at y = 0 is y = 0).
  const InputError smooth = loft_error(s, 5, SectionCurve::kSmooth);
  EXPECT_EQ(smooth.location(), "station 0 (x = 0 m)");
  EXPECT_NE(smooth.found().find("y = 0 at girth point 1"), std::string::npos);
}

TEST(LoftSections, RejectsBadGirthCounts) {
  const auto s = prism(box_section(1, 1), {0.0, 1.0});
  EXPECT_EQ(loft_error(s, 1).location(), "girth_points");
  EXPECT_EQ(loft_error(s, -3).location(), "girth_points");
  EXPECT_EQ(loft_error(s, 1'000'000).location(), "girth_points");
  // Kept points need equal counts.
  auto uneven = s;
  uneven[1].half_breadth_yz = {{0.0, 0.0}, {1.0, 1.0}};
  EXPECT_EQ(loft_error(uneven, kKeepSectionPoints).location(), "station 1 (x = 1 m)");
  // Too large a grid is refused before any memory is taken.
  EXPECT_NE(
      loft_error(prism(box_section(1, 1), {0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0}),
                 99'999)
          .expected()
          .find("grid points"),
      std::string::npos);
}

}  // namespace
}  // namespace dissel
