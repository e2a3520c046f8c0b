#include "dissel/io/stl.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "dissel/core/error.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/csv.h"
#include "dissel/io/text.h"

namespace dissel {
namespace {

constexpr std::size_t kBinaryHeaderBytes = 84;  // 80-byte header + uint32 facet count
constexpr std::size_t kBinaryFacetBytes = 50;   // normal, 3 vertices (12 floats) + uint16

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

std::string format_float(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// ---------------------------------------------------------------------------------------
// ASCII

class AsciiParser {
 public:
  AsciiParser(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  TriangleSoup parse() {
    TriangleSoup soup;
    Token token;
    if (!next(token) || !iequals(token.text, "solid")) fail(token, "'solid name'");
    for (;;) {
      skip_rest_of_line();  // the solid's name
      for (;;) {
        if (!next(token)) fail(token, "'facet normal ni nj nk' or 'endsolid'");
        if (iequals(token.text, "endsolid")) break;
        if (!iequals(token.text, "facet")) fail(token, "'facet normal ni nj nk' or 'endsolid'");
        soup.push_back(parse_facet_body());
      }
      skip_rest_of_line();  // the name after endsolid
      // Some exporters write several solids into one file; they all belong to the hull.
      if (!next(token)) break;
      if (!iequals(token.text, "solid")) fail(token, "end of file or another 'solid name'");
    }
    return soup;
  }

 private:
  struct Token {
    std::string_view text;
    std::size_t start = 0;
    int line = 0;
    bool end = true;  // the end of the file was reached instead
  };

  // Moves to the next whitespace-separated token; false at the end of the text.
  bool next(Token& token) {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    token.line = line_;
    token.start = pos_;
    if (pos_ == text_.size()) {
      // The end of the file belongs to the last line, not to the empty one after its '\n'.
      if (line_ > 1 && text_.back() == '\n') token.line = line_ - 1;
      token.text = {};
      token.end = true;
      return false;
    }
    const std::size_t begin = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    token.text = text_.substr(begin, pos_ - begin);
    token.end = false;
    return true;
  }

  void skip_rest_of_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }

  // The whole line holding the token, without its leading and trailing blanks.
  std::string_view line_of(const Token& token) const {
    std::size_t begin = token.start;
    while (begin > 0 && text_[begin - 1] != '\n') --begin;
    std::size_t end = token.start;
    while (end < text_.size() && text_[end] != '\n') ++end;
    while (begin < end && is_space(text_[begin])) ++begin;
    while (end > begin && is_space(text_[end - 1])) --end;
    return text_.substr(begin, end - begin);
  }

  [[noreturn]] void fail(const Token& token, const std::string& expected) const {
    throw InputError(source_, "line " + std::to_string(token.line), expected,
                     token.end ? "end of file" : quote_for_message(line_of(token), true));
  }

  void expect(const char* keyword, const char* form) {
    Token token;
    if (!next(token) || !iequals(token.text, keyword)) fail(token, form);
  }

  double number(const char* form, bool must_be_finite) {
    Token token;
    if (!next(token)) fail(token, form);
    const std::optional<double> value = parse_number(token.text);
    if (!value) {
      throw InputError(source_, "line " + std::to_string(token.line),
                       std::string("a number in ") + form, quote_for_message(token.text, true));
    }
    if (must_be_finite && !std::isfinite(*value)) {
      throw InputError(source_, "line " + std::to_string(token.line), "finite vertex coordinates",
                       quote_for_message(token.text, true));
    }
    return *value;
  }

  std::array<Eigen::Vector3d, 3> parse_facet_body() {
    constexpr const char* kNormal = "'facet normal ni nj nk'";
    constexpr const char* kVertex = "'vertex x y z'";
    expect("normal", kNormal);
    // The normal is read for syntax only: the vertex order defines the orientation.
    for (int i = 0; i < 3; ++i) number(kNormal, false);
    expect("outer", "'outer loop'");
    expect("loop", "'outer loop'");
    std::array<Eigen::Vector3d, 3> triangle;
    for (auto& vertex : triangle) {
      expect("vertex", kVertex);
      for (int i = 0; i < 3; ++i) vertex[i] = number(kVertex, true);
    }
    expect("endloop", "'endloop'");
    expect("endfacet", "'endfacet'");
    return triangle;
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

// ---------------------------------------------------------------------------------------
// Binary

std::uint32_t read_u32_le(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

float read_float_le(const char* p) { return std::bit_cast<float>(read_u32_le(p)); }

TriangleSoup parse_binary(std::string_view bytes, std::uint32_t n_facets,
                          const std::string& source) {
  TriangleSoup soup;
  soup.reserve(n_facets);
  for (std::uint32_t f = 0; f < n_facets; ++f) {
    // Skip the stored normal (12 bytes); the attribute word after the vertices is unused.
    const char* p = bytes.data() + kBinaryHeaderBytes + kBinaryFacetBytes * f + 12;
    std::array<Eigen::Vector3d, 3> triangle;
    for (int v = 0; v < 3; ++v) {
      for (int i = 0; i < 3; ++i) triangle[v][i] = read_float_le(p + 12 * v + 4 * i);
      if (!triangle[v].allFinite()) {
        throw InputError(source, "facet " + std::to_string(f + 1), "finite vertex coordinates",
                         "vertex (" + format_float(triangle[v].x()) + ", " +
                             format_float(triangle[v].y()) + ", " + format_float(triangle[v].z()) +
                             ")");
      }
    }
    soup.push_back(triangle);
  }
  return soup;
}

bool begins_with_solid(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && is_space(bytes[i])) ++i;
  return bytes.size() - i >= 5 && iequals(bytes.substr(i, 5), "solid") &&
         (bytes.size() - i == 5 || is_space(bytes[i + 5]));
}

// An ASCII STL holds no control characters other than white space; a binary header that
// begins with "solid" is followed by raw floats, which almost always do.
bool looks_like_text(std::string_view bytes) {
  for (char ch : bytes) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && !is_space(ch)) || c == 0x7f) return false;
  }
  return true;
}

}  // namespace

TriangleSoup parse_stl(std::string_view bytes, const std::string& source) {
  if (bytes.empty()) throw InputError(source, "", "an STL file", "an empty file");
  std::uint32_t n_facets = 0;
  std::uint64_t binary_size = 0;
  if (bytes.size() >= kBinaryHeaderBytes) {
    n_facets = read_u32_le(bytes.data() + 80);
    binary_size = kBinaryHeaderBytes + std::uint64_t{kBinaryFacetBytes} * n_facets;
    // The size test comes first because many binary exporters start the header with
    // "solid" too; an ASCII file of exactly that size is practically impossible.
    if (binary_size == bytes.size()) return parse_binary(bytes, n_facets, source);
  }
  if (begins_with_solid(bytes) && looks_like_text(bytes)) {
    return AsciiParser(bytes, source).parse();
  }
  if (bytes.size() < kBinaryHeaderBytes) {
    throw InputError(source, "",
                     "an STL file (ASCII beginning with 'solid', or binary with an 84-byte header)",
                     std::to_string(bytes.size()) + " bytes");
  }
  throw InputError(source, "",
                   "84 + 50*N = " + std::to_string(binary_size) +
                       " bytes for N = " + std::to_string(n_facets) + " facets (binary STL)",
                   std::to_string(bytes.size()) + " bytes");
}

TriangleSoup read_stl(const std::string& path) { return parse_stl(read_file(path), path); }

TriangleMesh load_stl_mesh(const std::string& path, double weld_tolerance_m) {
  TriangleMesh mesh = weld(read_stl(path), weld_tolerance_m);
  validate_and_orient(mesh, path);
  return mesh;
}

}  // namespace dissel
