// Tests of the triangle-mesh functions against exact results: volumes of solids built here
// (cube, box, octahedron, icosahedron), weld counts, and the InputError raised for each
// kind of invalid hull surface.
#include "dissel/geometry/mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "dissel/core/error.h"

namespace dissel {
namespace {

// Unit cube [0,1]^3, outward, 12 triangles.
TriangleMesh unit_cube() {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  // Vertex i has x = bit 0, y = bit 1, z = bit 2.
  m.triangles = {{0, 2, 1}, {1, 2, 3},   // z = 0, normal -z
                 {4, 5, 6}, {5, 7, 6},   // z = 1, normal +z
                 {0, 1, 4}, {1, 5, 4},   // y = 0, normal -y
                 {2, 6, 3}, {3, 6, 7},   // y = 1, normal +y
                 {0, 4, 2}, {2, 4, 6},   // x = 0, normal -x
                 {1, 3, 5}, {3, 7, 5}};  // x = 1, normal +x
  return m;
}

TriangleSoup soup_of(const TriangleMesh& m) {
  TriangleSoup soup;
  for (const auto& t : m.triangles) {
    soup.push_back({m.vertices[t[0]], m.vertices[t[1]], m.vertices[t[2]]});
  }
  return soup;
}

// Regular octahedron with vertices at distance a on the axes: volume (4/3) a^3.
TriangleMesh octahedron(double a) {
  TriangleMesh m;
  m.vertices = {{a, 0, 0}, {-a, 0, 0}, {0, a, 0}, {0, -a, 0}, {0, 0, a}, {0, 0, -a}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                 {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return m;
}

// Regular icosahedron of edge 2 (vertices cyclic permutations of (0, +-1, +-phi)). The
// faces are found as the triples of mutually adjacent vertices, oriented outward by
// their centroid; its volume is (5/12)(3 + sqrt 5) a^3 with a = 2.
TriangleMesh icosahedron() {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  for (double s1 : {-1.0, 1.0}) {
    for (double s2 : {-1.0, 1.0}) {
      m.vertices.emplace_back(0, s1, s2 * phi);
      m.vertices.emplace_back(s1, s2 * phi, 0);
      m.vertices.emplace_back(s2 * phi, 0, s1);
    }
  }
  auto adjacent = [&](int i, int j) {
    return std::abs((m.vertices[i] - m.vertices[j]).norm() - 2.0) < 1e-9;
  };
  for (int i = 0; i < 12; ++i) {
    for (int j = i + 1; j < 12; ++j) {
      for (int k = j + 1; k < 12; ++k) {
        if (!adjacent(i, j) || !adjacent(j, k) || !adjacent(i, k)) continue;
        const Eigen::Vector3d n =
            (m.vertices[j] - m.vertices[i]).cross(m.vertices[k] - m.vertices[i]);
        const Eigen::Vector3d c = m.vertices[i] + m.vertices[j] + m.vertices[k];
        if (n.dot(c) > 0) {
          m.triangles.push_back({i, j, k});
        } else {
          m.triangles.push_back({i, k, j});
        }
      }
    }
  }
  return m;
}

std::string error_of(TriangleMesh mesh, double min_area = 1e-12) {
  try {
    validate_and_orient(mesh, "test.stl", min_area);
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "test.stl");
    return e.what();
  }
  ADD_FAILURE() << "validate_and_orient accepted an invalid mesh";
  return "";
}

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

TEST(SignedVolume, UnitCubeIsOne) { EXPECT_DOUBLE_EQ(signed_volume(unit_cube()), 1.0); }

TEST(SignedVolume, TranslatedScaledBox) {
  TriangleMesh m = unit_cube();
  for (auto& v : m.vertices)
    v = Eigen::Vector3d(2.0 * v.x() + 100.0, 3.0 * v.y() - 7.0, 0.5 * v.z());
  EXPECT_NEAR(signed_volume(m), 3.0, 1e-12);
}

TEST(SignedVolume, Octahedron) {
  EXPECT_NEAR(signed_volume(octahedron(1.5)), 4.0 / 3.0 * 3.375, 1e-13);
}

TEST(SignedVolume, Icosahedron) {
  const TriangleMesh m = icosahedron();
  ASSERT_EQ(m.triangles.size(), 20u);
  EXPECT_NEAR(signed_volume(m), 5.0 / 12.0 * (3.0 + std::sqrt(5.0)) * 8.0, 1e-12);
}

TEST(FlipOrientation, NegatesVolumeAndReversesWinding) {
  TriangleMesh m = octahedron(1.0);
  flip_orientation(m);
  EXPECT_NEAR(signed_volume(m), -4.0 / 3.0, 1e-14);
  EXPECT_EQ(m.triangles[0], (std::array<int, 3>{0, 4, 2}));
}

TEST(BoundingBox, OfOctahedron) {
  const BoundingBox box = bounding_box(octahedron(2.0));
  EXPECT_EQ(box.min, Eigen::Vector3d(-2, -2, -2));
  EXPECT_EQ(box.max, Eigen::Vector3d(2, 2, 2));
}

TEST(BoundingBox, EmptyMeshGivesEmptyBox) {
  const BoundingBox box = bounding_box(TriangleMesh{});
  EXPECT_GT(box.min.x(), box.max.x());
}

TEST(Weld, SoupOfCubeGivesEightVertices) {
  const TriangleMesh m = weld(soup_of(unit_cube()), 1e-6);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_DOUBLE_EQ(signed_volume(m), 1.0);
}

TEST(Weld, ExactDuplicatesMergeWithZeroTolerance) {
  const TriangleMesh m = weld(soup_of(unit_cube()), 0.0);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
}

TEST(Weld, NegativeZeroIsTheSamePoint) {
  TriangleSoup soup = {
      {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)},
      {Eigen::Vector3d(-0.0, -0.0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)}};
  EXPECT_EQ(weld(soup, 0.0).vertices.size(), 4u);
}

TEST(Weld, JitterBelowToleranceMergesAcrossCellBoundaries) {
  // Each copy of a corner is moved by (s, -s, s), |s| = 0.25 tolerance (two copies are at
  // most 0.87 tolerance apart), and the
  // cube is placed so that its corners sit exactly on cell boundaries: copies of one
  // corner land in different cells and must still merge.
  const double tol = 1e-3;
  TriangleSoup soup = soup_of(unit_cube());
  int n = 0;
  for (auto& tri : soup) {
    for (auto& v : tri) {
      const double s = (n++ % 3 - 1) * 0.25 * tol;
      v += Eigen::Vector3d(s, -s, s);
    }
  }
  const TriangleMesh m = weld(soup, tol);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
}

TEST(Weld, PointsFartherThanToleranceStaySeparate) {
  const double tol = 1e-3;
  TriangleSoup soup = {
      {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)},
      {Eigen::Vector3d(1.5 * tol, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)}};
  EXPECT_EQ(weld(soup, tol).vertices.size(), 5u);
}

TEST(Weld, CollapsedTrianglesAreDropped) {
  const double tol = 1e-3;
  TriangleSoup soup = soup_of(unit_cube());
  // A sliver whose two corners are 0.1 tolerance apart collapses onto an edge.
  soup.push_back(
      {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1 * tol, 0, 0), Eigen::Vector3d(1, 1, 1)});
  const TriangleMesh m = weld(soup, tol);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);
}

TEST(Weld, NonFiniteVerticesDoNotMergeOrCrash) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  TriangleSoup soup = {
      {Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(1e300, 0, 0)},
      {Eigen::Vector3d(inf, 0, 0), Eigen::Vector3d(1e300, 0, 0), Eigen::Vector3d(0, 0, 0)}};
  const TriangleMesh m = weld(soup, 1e-6);
  EXPECT_EQ(m.vertices.size(), 5u);  // two NaN, 1e300, inf, origin
  EXPECT_EQ(m.triangles.size(), 2u);
}

TEST(Validate, AcceptsOutwardSolidsUnchanged) {
  for (TriangleMesh m : {unit_cube(), octahedron(1.0), icosahedron()}) {
    const TriangleMesh before = m;
    EXPECT_NO_THROW(validate_and_orient(m, "test.stl"));
    EXPECT_EQ(m.triangles, before.triangles);
  }
}

TEST(Validate, InwardMeshIsFlippedOutward) {
  TriangleMesh m = icosahedron();
  flip_orientation(m);
  ASSERT_LT(signed_volume(m), 0.0);
  validate_and_orient(m, "test.stl");
  EXPECT_NEAR(signed_volume(m), 5.0 / 12.0 * (3.0 + std::sqrt(5.0)) * 8.0, 1e-12);
  // Every normal now points away from the centre (the origin).
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d n =
        (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    EXPECT_GT(n.dot(m.vertices[t[0]]), 0.0);
  }
}

TEST(Validate, EachBodyIsOrientedOnItsOwn) {
  // Two separate cubes, one inward: the total volume would be zero without per-body
  // orientation.
  TriangleMesh m = unit_cube();
  TriangleMesh other = unit_cube();
  flip_orientation(other);
  for (const auto& v : other.vertices) m.vertices.push_back(v + Eigen::Vector3d(5, 0, 0));
  for (const auto& t : other.triangles) m.triangles.push_back({t[0] + 8, t[1] + 8, t[2] + 8});
  ASSERT_NEAR(signed_volume(m), 0.0, 1e-12);
  validate_and_orient(m, "test.stl");
  EXPECT_NEAR(signed_volume(m), 2.0, 1e-12);
}

TEST(Validate, MissingFacetIsAnOpenEdge) {
  TriangleMesh m = unit_cube();
  m.triangles.pop_back();
  const std::string what = error_of(m);
  EXPECT_TRUE(Contains(what, "edge between vertices ("));
  EXPECT_TRUE(Contains(what, "closed mesh: every edge shared by exactly 2 facets"));
  EXPECT_TRUE(Contains(what, "edge used by 1 facet(s)"));
}

TEST(Validate, EdgeOfThreeFacetsIsNotManifold) {
  TriangleMesh m = unit_cube();
  m.vertices.emplace_back(0.5, 0.5, -1.0);
  m.triangles.push_back({0, 1, 8});  // a fin on the cube edge (0,0,0)-(1,0,0)
  const std::string what = error_of(m);
  EXPECT_TRUE(Contains(what, "edge between vertices (0, 0, 0) and (1, 0, 0)"));
  EXPECT_TRUE(Contains(what, "edge used by 3 facet(s)"));
}

TEST(Validate, FlippedFacetIsInconsistent) {
  TriangleMesh m = unit_cube();
  std::swap(m.triangles[4][1], m.triangles[4][2]);
  const std::string what = error_of(m);
  EXPECT_TRUE(Contains(what, "edge between vertices ("));
  EXPECT_TRUE(Contains(what, "consistently oriented"));
  EXPECT_TRUE(Contains(what, "facets 1 and 5 both run from (1, 0, 0) to (0, 0, 0)"));
}

TEST(Validate, DegenerateFacetIsNamed) {
  // A cube plus a closed, zero-area "pillow": two facets on three collinear points. The
  // pillow is closed and consistently oriented, so only the area check can catch it.
  TriangleMesh m = unit_cube();
  m.vertices.emplace_back(3, 0, 0);
  m.vertices.emplace_back(4, 0, 0);
  m.vertices.emplace_back(5, 0, 0);
  m.triangles.push_back({8, 9, 10});
  m.triangles.push_back({8, 10, 9});
  const std::string what = error_of(m);
  EXPECT_TRUE(Contains(what, "test.stl: facet 13:"));
  EXPECT_TRUE(Contains(what, "area 0 m^2"));
}

TEST(Validate, SmallFacetBelowMinimumAreaIsDegenerate) {
  TriangleMesh m = unit_cube();
  EXPECT_TRUE(Contains(error_of(m, 0.6), "facet 1:"));  // every facet has area 0.5
}

TEST(Validate, NanVertexIsNamedByFacet) {
  TriangleMesh m = unit_cube();
  m.vertices[7] = Eigen::Vector3d(1, std::numeric_limits<double>::quiet_NaN(), 1);
  const std::string what = error_of(m);
  EXPECT_TRUE(Contains(what, "test.stl: facet 4: expected finite vertex coordinates"));
  EXPECT_TRUE(Contains(what, "nan"));
}

TEST(Validate, OutOfRangeIndexIsNamed) {
  TriangleMesh m = unit_cube();
  m.triangles[2][1] = 8;
  EXPECT_TRUE(Contains(error_of(m), "facet 3: expected vertex indices in [0, 8), found index 8"));
}

TEST(Validate, EmptyMeshIsAnError) { EXPECT_TRUE(Contains(error_of(TriangleMesh{}), "no facets")); }

TEST(Validate, BackToBackFacetsEncloseNoVolume) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 1}};
  EXPECT_TRUE(Contains(error_of(m), "positive volume"));
}

TEST(Validate, LargeSphereIsFastAndClosed) {
  // A UV sphere of radius 1 with 2 * 400 * 199 triangles: checks the O(N log N) path end
  // to end. The inscribed polyhedron falls short of (4/3) pi by O(h^2), about 1e-4
  // relative for this spacing.
  const int n_lon = 400, n_lat = 200;
  const double pi = std::numbers::pi;
  TriangleSoup soup;
  auto point = [&](int i, int j) {
    const double lon = 2.0 * pi * (i % n_lon) / n_lon, lat = pi * j / n_lat - pi / 2;
    if (j == 0) return Eigen::Vector3d(0, 0, -1);
    if (j == n_lat) return Eigen::Vector3d(0, 0, 1);
    return Eigen::Vector3d(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon),
                           std::sin(lat));
  };
  for (int i = 0; i < n_lon; ++i) {
    for (int j = 0; j < n_lat; ++j) {
      soup.push_back({point(i, j), point(i + 1, j), point(i + 1, j + 1)});
      soup.push_back({point(i, j), point(i + 1, j + 1), point(i, j + 1)});
    }
  }
  TriangleMesh m = weld(soup, 1e-9);
  EXPECT_EQ(m.vertices.size(), static_cast<std::size_t>(n_lon * (n_lat - 1) + 2));
  ASSERT_EQ(m.triangles.size(), static_cast<std::size_t>(2 * n_lon * (n_lat - 1)));
  validate_and_orient(m, "sphere");
  const double v = signed_volume(m);
  EXPECT_LT(v, 4.0 / 3.0 * pi);
  EXPECT_NEAR(v, 4.0 / 3.0 * pi, 1e-3);
}

}  // namespace
}  // namespace dissel
