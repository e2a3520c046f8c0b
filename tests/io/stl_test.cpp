// Tests of the STL reader: ASCII and binary files of the same cube written here give the
// same welded mesh, every kind of malformed file gives an InputError naming the place,
// and the real DTMB 5415 hull loads as a closed outward surface.
#include "dissel/io/stl.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "dissel/core/error.h"

namespace dissel {
namespace {

namespace fs = std::filesystem;

// The unit cube as 12 outward triangles.
TriangleSoup cube_soup() {
  auto v = [](int i) { return Eigen::Vector3d(i & 1, (i >> 1) & 1, (i >> 2) & 1); };
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  TriangleSoup soup;
  for (const auto& f : faces) soup.push_back({v(f[0]), v(f[1]), v(f[2])});
  return soup;
}

std::string ascii_stl(const TriangleSoup& soup, const std::string& name = "cube") {
  std::string s = "solid " + name + "\n";
  for (const auto& t : soup) {
    s += "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& p : t) {
      s += "      vertex " + std::to_string(p.x()) + " " + std::to_string(p.y()) + " " +
           std::to_string(p.z()) + "\n";
    }
    s += "    endloop\n  endfacet\n";
  }
  return s + "endsolid " + name + "\n";
}

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
}
void put_float(std::string& s, float f) { put_u32(s, std::bit_cast<std::uint32_t>(f)); }

std::string binary_stl(const TriangleSoup& soup, const std::string& header = "binary cube") {
  std::string s = header;
  s.resize(80, '\0');
  put_u32(s, static_cast<std::uint32_t>(soup.size()));
  for (const auto& t : soup) {
    for (int i = 0; i < 3; ++i) put_float(s, 0.0f);
    for (const auto& p : t) {
      for (int i = 0; i < 3; ++i) put_float(s, static_cast<float>(p[i]));
    }
    s += std::string(2, '\0');
  }
  return s;
}

class StlFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dissel_stl_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& bytes) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << bytes;
    return p.string();
  }
  fs::path dir_;
};

std::string error_of_parse(const std::string& bytes) {
  try {
    parse_stl(bytes, "mem.stl");
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "mem.stl");
    return e.what();
  }
  ADD_FAILURE() << "parse_stl accepted a bad file";
  return "";
}

std::string error_of_load(const std::string& path) {
  try {
    load_stl_mesh(path);
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), path);
    return e.what();
  }
  ADD_FAILURE() << "load_stl_mesh accepted a bad file";
  return "";
}

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

TEST_F(StlFiles, AsciiAndBinaryCubeGiveTheSameMesh) {
  const TriangleSoup soup = cube_soup();
  const TriangleMesh a = load_stl_mesh(write("a.stl", ascii_stl(soup)));
  const TriangleMesh b = load_stl_mesh(write("b.stl", binary_stl(soup)));
  ASSERT_EQ(a.vertices.size(), 8u);
  ASSERT_EQ(b.vertices.size(), 8u);
  ASSERT_EQ(a.triangles, b.triangles);
  for (std::size_t i = 0; i < a.vertices.size(); ++i) EXPECT_EQ(a.vertices[i], b.vertices[i]);
  EXPECT_DOUBLE_EQ(signed_volume(a), 1.0);
  EXPECT_DOUBLE_EQ(signed_volume(b), 1.0);
}

TEST_F(StlFiles, BinaryWhoseHeaderStartsWithSolidIsBinary) {
  const TriangleSoup soup = cube_soup();
  const TriangleSoup parsed = parse_stl(binary_stl(soup, "solid cube exported by CAD"), "b.stl");
  ASSERT_EQ(parsed.size(), 12u);
  for (std::size_t i = 0; i < soup.size(); ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(parsed[i][k], soup[i][k]);
  }
}

TEST_F(StlFiles, InwardCubeIsFlippedOutward) {
  TriangleSoup soup = cube_soup();
  for (auto& t : soup) std::swap(t[1], t[2]);
  const TriangleMesh m = load_stl_mesh(write("inward.stl", ascii_stl(soup)));
  EXPECT_DOUBLE_EQ(signed_volume(m), 1.0);
}

TEST_F(StlFiles, MissingFacetIsNamedByEdge) {
  TriangleSoup soup = cube_soup();
  soup.erase(soup.begin() + 3);
  const std::string what = error_of_load(write("open.stl", binary_stl(soup)));
  EXPECT_TRUE(Contains(what, "edge between vertices ("));
  EXPECT_TRUE(Contains(what, "edge used by 1 facet(s)"));
}

TEST_F(StlFiles, FlippedFacetIsNamedByEdge) {
  TriangleSoup soup = cube_soup();
  std::swap(soup[6][0], soup[6][1]);
  const std::string what = error_of_load(write("flipped.stl", ascii_stl(soup)));
  EXPECT_TRUE(Contains(what, "edge between vertices ("));
  EXPECT_TRUE(Contains(what, "consistently oriented"));
  EXPECT_TRUE(Contains(what, " 7 "));  // facets "N and 7" or "7 and N"
}

TEST_F(StlFiles, DegenerateFacetIsNamed) {
  TriangleSoup soup = cube_soup();
  // Two facets back to back on three collinear points: closed, consistent, zero area.
  const Eigen::Vector3d a(3, 0, 0), b(4, 0, 0), c(5, 0, 0);
  soup.push_back({a, b, c});
  soup.push_back({a, c, b});
  const std::string what = error_of_load(write("degenerate.stl", ascii_stl(soup)));
  EXPECT_TRUE(Contains(what, "facet 13: expected a facet of area at least"));
}

TEST_F(StlFiles, NanVertexIsNamedByLineOrFacet) {
  TriangleSoup soup = cube_soup();
  soup[2][1].y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(
      Contains(error_of_parse(binary_stl(soup)),
               "mem.stl: facet 3: expected finite vertex coordinates, found vertex (1, nan, 1)"));
  // ASCII: facet 3 starts on line 2 + 2 * 7 = 16; its second vertex is on line 19.
  EXPECT_TRUE(Contains(error_of_parse(ascii_stl(soup)),
                       "mem.stl: line 19: expected finite vertex coordinates, found '"));
}

TEST(ParseStl, TruncatedBinaryGivesSizes) {
  std::string bytes = binary_stl(cube_soup());
  ASSERT_EQ(bytes.size(), 684u);
  bytes.pop_back();
  EXPECT_TRUE(
      Contains(error_of_parse(bytes),
               "expected 84 + 50*N = 684 bytes for N = 12 facets (binary STL), found 683 bytes"));
}

TEST(ParseStl, TruncatedBinaryWithSolidHeaderIsStillBinary) {
  std::string bytes = binary_stl(cube_soup(), "solid cube");
  bytes.resize(500);
  EXPECT_TRUE(Contains(error_of_parse(bytes), "found 500 bytes"));
}

TEST(ParseStl, HugeFacetCountDoesNotAllocate) {
  std::string bytes(80, ' ');
  put_u32(bytes, 0xffffffffu);
  EXPECT_TRUE(Contains(error_of_parse(bytes), "= 214748364834 bytes for N = 4294967295 facets"));
}

TEST(ParseStl, EmptyAndTinyFiles) {
  EXPECT_TRUE(Contains(error_of_parse(""), "mem.stl: expected an STL file, found an empty file"));
  EXPECT_TRUE(Contains(error_of_parse("xyz"), "found 3 bytes"));
}

TEST(ParseStl, AsciiSyntaxErrorHasLineNumber) {
  std::string text = ascii_stl(cube_soup());
  const std::size_t at = text.find("vertex", text.find("vertex", text.find("vertex") + 1) + 1);
  text.replace(at, 6, "vertx");  // third vertex of facet 1, line 6
  EXPECT_TRUE(Contains(
      error_of_parse(text),
      "mem.stl: line 6: expected 'vertex x y z', found 'vertx 1.000000 0.000000 0.000000'"));
}

TEST(ParseStl, AsciiBadNumberAndMissingEnd) {
  EXPECT_TRUE(Contains(error_of_parse("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n"),
                       "line 4: expected a number in 'vertex x y z', found 'zero'"));
  EXPECT_TRUE(Contains(error_of_parse("solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"),
                       "line 4: expected 'vertex x y z', found end of file"));
  EXPECT_TRUE(
      Contains(error_of_parse("solid t\n"),
               "line 1: expected 'facet normal ni nj nk' or 'endsolid', found end of file"));
  EXPECT_TRUE(Contains(error_of_parse("solid t\nendsolid t\ngarbage\n"),
                       "line 3: expected end of file or another 'solid name', found 'garbage'"));
}

TEST(ParseStl, AsciiAcceptsUppercaseCrlfAndSeveralSolids) {
  const std::string one =
      "SOLID a\r\nFACET NORMAL 0 0 1\r\nOUTER LOOP\r\nVERTEX 0 0 0\r\nVERTEX +1 0 0\r\n"
      "VERTEX 0 1e0 0\r\nENDLOOP\r\nENDFACET\r\nENDSOLID a\r\n";
  const TriangleSoup soup = parse_stl(one + one, "mem.stl");
  ASSERT_EQ(soup.size(), 2u);
  EXPECT_EQ(soup[1][1], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(soup[1][2], Eigen::Vector3d(0, 1, 0));
}

TEST(ParseStl, AsciiWithBinaryBytesIsRejectedWithoutCrash) {
  std::string text = "solid x\nfacet normal 0 0 1\n";
  text += std::string("\0\x01\xff", 3);
  EXPECT_TRUE(Contains(error_of_parse(text), "found 30 bytes"));
}

TEST(ReadStl, MissingFileIsAnInputError) {
  try {
    read_stl("/nonexistent/dir/hull.stl");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/nonexistent/dir/hull.stl");
    EXPECT_TRUE(Contains(e.what(), "expected a readable file, found No such file or directory"));
  }
}

TEST(ReadStl, RealDtmb5415Hull) {
  const std::string path = std::string(DISSEL_SHARED_DATA_DIR) + "/hulls/dtmb5415.stl";
  if (!fs::exists(path)) GTEST_SKIP() << "reference hull not found at " << path;
  EXPECT_EQ(read_stl(path).size(), 3436u);
  const TriangleMesh m = load_stl_mesh(path);
  EXPECT_EQ(m.triangles.size(), 3436u);
  // A closed triangle mesh of genus 0 has V = F/2 + 2.
  EXPECT_EQ(m.vertices.size(), 3436u / 2 + 2);
  const BoundingBox box = bounding_box(m);
  // Full-scale 5415: transom 1.43 m aft of the AP, bulb 9.8 m forward of the FP (Lpp
  // 142 m), sonar dome down to z = -3.02 m below the keel, symmetric in y, deck at sides
  // up to 16.17 m. The reference values were read from the file's vertex lines.
  EXPECT_NEAR(box.min.x(), -1.4282, 1e-4);
  EXPECT_NEAR(box.max.x(), 151.8018, 1e-4);
  EXPECT_NEAR(box.min.y(), -10.2760, 1e-4);
  EXPECT_NEAR(box.max.y(), 10.2760, 1e-4);
  EXPECT_NEAR(box.min.z(), -3.0232, 1e-4);
  EXPECT_NEAR(box.max.z(), 16.1747, 1e-4);
  // Volume enclosed up to the deck, by the divergence theorem evaluated independently
  // (in double precision from the ASCII vertices); well above the 8424 m^3 below the
  // 6.15 m waterline, as it must be.
  EXPECT_NEAR(signed_volume(m), 20739.07, 0.01);
}

}  // namespace
}  // namespace dissel
