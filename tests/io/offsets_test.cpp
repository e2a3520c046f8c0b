#include "dissel/io/offsets.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>

#include "dissel/core/error.h"
#include "dissel/geometry/mesh.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/stl.h"

namespace dissel {
namespace {

const std::string kOffsets = std::string(DISSEL_SOURCE_DIR) + "/data/hulls/dtmb5415_offsets.csv";
const std::string kStl = std::string(DISSEL_SHARED_DATA_DIR) + "/hulls/dtmb5415.stl";

InputError parse_error(const std::string& text) {
  try {
    mesh_from_offsets(parse_offsets_csv(text, "t.csv"), 9);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", "", "", "");
}

// A small valid table: a box of half-breadth 2 from z = 0 to 3 between x = 0 and x = 10.
const std::string kBox =
    "# a box\n"
    "x_m,zmin_m,zmax_m,hb_z0,hb_z1,hb_z3\n"
    "0,0,3,2,2,2\n"
    "10,0,3,2,2,2\n";

TEST(Offsets, Reads5415TableWithItsSourceComments) {
  const OffsetsTable t = read_offsets_csv(kOffsets);
  EXPECT_EQ(t.source, kOffsets);
  ASSERT_EQ(t.stations.size(), 59u);  // 54 sampled first, 5 added at the transom and dome nose
  ASSERT_EQ(t.waterlines_z_m.size(), 33u);
  EXPECT_EQ(t.waterlines_z_m.front(), -3.0);
  EXPECT_EQ(t.waterlines_z_m[20], 6.15);
  EXPECT_EQ(t.waterlines_z_m.back(), 16.0);
  ASSERT_FALSE(t.comments.empty());
  EXPECT_EQ(t.comments[0].rfind("DTMB 5415 bare hull", 0), 0u);
  bool origin_kept = false;
  for (const auto& c : t.comments)
    origin_kept |= c.find("NavalToolbox/navaltoolbox-lib") != std::string::npos;
  EXPECT_TRUE(origin_kept);
  // First data row: x = -1.400, zmin 10.972, zmax 11.079, one value 0.327 at z = 11.
  const auto& first = t.stations.front();
  EXPECT_EQ(first.line, 14);  // after 12 comment lines and the header
  EXPECT_EQ(first.x_m, -1.4);
  EXPECT_EQ(first.zmin_m, 10.972);
  EXPECT_EQ(first.zmax_m, 11.079);
  int given = 0;
  for (const auto& hb : first.half_breadth_m) given += hb.has_value();
  EXPECT_EQ(given, 1);
  EXPECT_EQ(first.half_breadth_m[27], 0.327);
  // The last station has no value at all: the stem is a knife edge.
  for (const auto& hb : t.stations.back().half_breadth_m) EXPECT_FALSE(hb.has_value());
}

TEST(Offsets, The5415MeshIsClosedOutwardAndMatchesTheStlVolume) {
  if (!std::filesystem::exists(kStl)) GTEST_SKIP() << "reference hull not found at " << kStl;
  const TriangleMesh mesh = mesh_from_offsets(read_offsets_csv(kOffsets), 25);
  TriangleMesh copy = mesh;
  validate_and_orient(copy, "copy");  // closed, consistent; must not need a flip
  EXPECT_EQ(copy.triangles, mesh.triangles);
  const double volume = signed_volume(mesh);
  const double stl_volume = signed_volume(load_stl_mesh(kStl));
  // Measured (59 stations): STL 20739.1 m^3, offsets (25 girth points, smooth sections)
  // +0.63 %; lofted as polygons (kStraight) +0.39 %. Below the waterline the two agree within
  // 0.04 % (tests/oracles/dtmb5415_test.cpp); the excess is above z = 10 m, where the table holds the side vertical from the highest
  // waterline to each section's highest point and closes it with a flat deck there.
  EXPECT_NEAR(stl_volume, 20739.07, 0.01);
  EXPECT_NEAR(volume / stl_volume - 1.0, 0.00633, 0.0001);
  const double polygons =
      signed_volume(mesh_from_offsets(read_offsets_csv(kOffsets), 25, SectionCurve::kStraight));
  EXPECT_NEAR(polygons / stl_volume - 1.0, 0.00389, 0.0001);
  // 59 stations x 24 quads x 4 triangles, the caps and decks: the default cost.
  EXPECT_EQ(mesh.triangles.size(), 5892u);

  const BoundingBox box = bounding_box(mesh);
  EXPECT_EQ(box.min.x(), -1.4);
  EXPECT_EQ(box.max.x(), 151.7);
  EXPECT_EQ(box.min.z(), -3.005);
  EXPECT_EQ(box.max.z(), 16.173);
  EXPECT_EQ(box.max.y(), -box.min.y());
}

TEST(Offsets, SectionsFollowTheStatedRule) {
  const std::string text =
      "x_m,zmin_m,zmax_m,hb_z0,hb_z1,hb_z2,hb_z3\n"
      "0,0,2.5,1.5,,0.5,\n"  // flat bottom at zmin, a gap, side held to the deck
      "1,0.5,3,,1,1.5,2\n"   // value at zmax: the deck edge
      "2,1,3,,,,\n";         // no value: zero width
  const std::vector<Section> s = sections_from_offsets(parse_offsets_csv(text, "rule"));
  ASSERT_EQ(s.size(), 3u);
  using V = std::vector<Eigen::Vector2d>;
  EXPECT_EQ(s[0].half_breadth_yz, (V{{0, 0}, {1.5, 0}, {0.5, 2}, {0.5, 2.5}}));
  EXPECT_EQ(s[1].half_breadth_yz, (V{{0, 0.5}, {1, 1}, {1.5, 2}, {2, 3}}));
  EXPECT_EQ(s[2].half_breadth_yz, (V{{0, 1}, {0, 3}}));
  EXPECT_EQ(s[1].name, "line 3 (x = 1 m)");
}

TEST(Offsets, BoxTableLoftsToItsExactVolume) {
  // Girth 2 + 3 = 5 with the corner at 2/5. The smooth curve keeps the corner at any
  // girth count (three points or more) and the bottom and side straight; as polygons,
  // only 6 or 11 girth points (or 16, ...) hit the corner.
  const OffsetsTable t = parse_offsets_csv(kBox, "box.csv");
  EXPECT_EQ(t.comments, std::vector<std::string>{"a box"});
  for (int girth : {3, 4, 6, 9, 11, 25}) {
    EXPECT_NEAR(signed_volume(mesh_from_offsets(t, girth)), 10.0 * 4.0 * 3.0, 1e-12) << girth;
  }
  for (int girth : {6, 11}) {
    EXPECT_NEAR(signed_volume(mesh_from_offsets(t, girth, SectionCurve::kStraight)),
                10.0 * 4.0 * 3.0, 1e-12);
  }
  EXPECT_LT(signed_volume(mesh_from_offsets(t, 9, SectionCurve::kStraight)), 10.0 * 4.0 * 3.0);
}

TEST(Offsets, MeshIsTheSmoothLoftOfTheSections) {
  const OffsetsTable t = read_offsets_csv(kOffsets);
  const TriangleMesh a = mesh_from_offsets(t, 17);
  const TriangleMesh b =
      loft_sections(sections_from_offsets(t), 17, t.source, SectionCurve::kSmooth);
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.triangles, b.triangles);
}

struct FaultCase {
  const char* name;
  std::string text;
  std::string location;        // exact InputError::location()
  std::string expected_piece;  // part of InputError::expected()
};

void PrintTo(const FaultCase& c, std::ostream* os) { *os << c.name; }

class OffsetsFault : public testing::TestWithParam<FaultCase> {};

TEST_P(OffsetsFault, IsReportedWithLineAndColumn) {
  const FaultCase& c = GetParam();
  const InputError e = parse_error(c.text);
  EXPECT_EQ(e.source(), "t.csv");
  EXPECT_EQ(e.location(), c.location) << e.what();
  EXPECT_NE(e.expected().find(c.expected_piece), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("t.csv: " + c.location), std::string::npos);
}

const std::string kHeader = "x_m,zmin_m,zmax_m,hb_z0,hb_z1,hb_z3\n";

INSTANTIATE_TEST_SUITE_P(
    Offsets, OffsetsFault,
    testing::Values(FaultCase{"EmptyFile", "", "", "header"},
                    FaultCase{"WrongFirstColumn", "x,zmin_m,zmax_m,hb_z0\n0,0,1,1\n1,0,1,1\n",
                              "line 1 (header), column 1", "x_m"},
                    FaultCase{"MissingZmax", "x_m,zmin_m\n0,0\n", "line 1 (header), column 3",
                              "zmax_m"},
                    FaultCase{"NoWaterline", "x_m,zmin_m,zmax_m\n0,0,1\n1,0,1\n", "line 1 (header)",
                              "at least one waterline"},
                    FaultCase{"BadWaterlineName", "x_m,zmin_m,zmax_m,hb_z0,hb_1\n",
                              "line 1 (header), column 5", "hb_z<z>"},
                    FaultCase{"WaterlineNotANumber", "x_m,zmin_m,zmax_m,hb_zfoo\n",
                              "line 1 (header), column 4", "hb_z<z>"},
                    FaultCase{"WaterlinesNotIncreasing", "x_m,zmin_m,zmax_m,hb_z1,hb_z1\n",
                              "line 1 (header)", "distinct"},
                    FaultCase{"WaterlinesDecreasing", "x_m,zmin_m,zmax_m,hb_z1,hb_z0.5\n",
                              "line 1 (header), column 5", "increasing z"},
                    FaultCase{"NonNumericCell", kHeader + "0,0,3,2,abc,2\n10,0,3,2,2,2\n",
                              "line 2, column hb_z1", "finite number"},
                    FaultCase{"NanCell", kHeader + "0,0,3,2,nan,2\n10,0,3,2,2,2\n",
                              "line 2, column hb_z1", "finite number"},
                    FaultCase{"EmptyX", kHeader + "0,0,3,2,2,2\n,0,3,2,2,2\n", "line 3, column x_m",
                              "finite number"},
                    FaultCase{"NegativeHalfBreadth", kHeader + "0,0,3,2,2,2\n10,0,3,2,-0.1,2\n",
                              "line 3, column hb_z1", ">= 0"},
                    FaultCase{"ZminAboveZmax", kHeader + "0,0,3,2,2,2\n10,4,3,,,\n",
                              "line 3, column zmax_m", "zmax_m >= zmin_m"},
                    FaultCase{"XNotIncreasing", kHeader + "# note\n5,0,3,2,2,2\n5,0,3,2,2,2\n",
                              "line 4, column x_m", "previous station"},
                    FaultCase{"ValueBelowZmin", kHeader + "0,0.5,3,2,2,2\n10,0,3,2,2,2\n",
                              "line 2, column hb_z0", "outside"},
                    FaultCase{"ValueAboveZmax", kHeader + "0,0,2,2,2,2\n10,0,3,2,2,2\n",
                              "line 2, column hb_z3", "outside"},
                    FaultCase{"TooFewCells", kHeader + "0,0,3,2,2\n", "line 2", "6 cells"},
                    FaultCase{"TooManyCells", kHeader + "0,0,3,2,2,2,\n", "line 2", "6 cells"},
                    FaultCase{"OneStation", kHeader + "0,0,3,2,2,2\n", "", "at least two stations"},
                    FaultCase{"ZeroWidthInside", kHeader + "0,0,3,2,2,2\n5,0,3,,,\n10,0,3,2,2,2\n",
                              "line 3 (x = 5 m)", "knife edge"},
                    FaultCase{"ZeroHeightSection", kHeader + "0,0,3,2,2,2\n10,1,1,,2,\n",
                              "line 3 (x = 10 m)", "deck edge"},
                    FaultCase{"FinOnTheCentrePlane", kHeader + "0,0,3,0,0,2\n10,0,3,2,2,2\n",
                              "line 2 (x = 0 m)", "must not touch"}),
    [](const testing::TestParamInfo<FaultCase>& info) { return info.param.name; });

TEST(Offsets, UnreadableFileIsAnInputError) {
  try {
    read_offsets_csv("/nonexistent/offsets.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/nonexistent/offsets.csv");
  }
}

// What the ASan fuzzer does, in small: random edits of the real table either parse and
// loft or stop with an InputError, and never anything else.
TEST(Offsets, MutatedTablesGiveAMeshOrAnInputError) {
  const std::string original = read_file(kOffsets);
  const std::string alphabet = "0123456789.,-+e#\n ";
  std::mt19937 rng(5415);
  int meshes = 0, errors = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::string text = original;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      const std::size_t at = rng() % text.size();
      switch (rng() % 3) {
        case 0:
          text[at] = alphabet[rng() % alphabet.size()];
          break;
        case 1:
          text.erase(at, 1 + rng() % 8);
          break;
        default:
          text.insert(at, 1, alphabet[rng() % alphabet.size()]);
      }
    }
    try {
      const TriangleMesh mesh = mesh_from_offsets(parse_offsets_csv(text, "mutant"), 9);
      EXPECT_GT(signed_volume(mesh), 0.0);
      ++meshes;
    } catch (const InputError&) {
      ++errors;
    }
  }
  EXPECT_GT(meshes, 0);
  EXPECT_GT(errors, 0);
}

}  // namespace
}  // namespace dissel
