#include "dissel/geometry/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>

#include "dissel/core/error.h"
#include "dissel/io/text.h"

namespace dissel {
namespace {

// ---------------------------------------------------------------------------------------
// Welding

// Exact coordinates as a hashable key. -0.0 and +0.0 are the same point, so they are
// normalised before their bits are taken.
struct ExactKey {
  std::uint64_t x, y, z;
  bool operator==(const ExactKey&) const = default;
};

std::uint64_t bits_of(double v) {
  v += 0.0;  // turns -0.0 into +0.0
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

ExactKey exact_key(const Eigen::Vector3d& p) {
  return {bits_of(p.x()), bits_of(p.y()), bits_of(p.z())};
}

// splitmix64 finaliser: cheap and mixes all bits, so that regular grids do not collide.
std::uint64_t mix(std::uint64_t h) {
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  return h;
}

struct TripleHash {
  template <class T>
  std::size_t operator()(const T& k) const {
    std::uint64_t h = mix(static_cast<std::uint64_t>(k.x));
    h = mix(h ^ static_cast<std::uint64_t>(k.y));
    h = mix(h ^ static_cast<std::uint64_t>(k.z));
    return static_cast<std::size_t>(h);
  }
};

struct CellKey {
  std::int64_t x, y, z;
  bool operator==(const CellKey&) const = default;
};

// Cell indices beyond this are not representable without overflow in the neighbour search;
// points that far out (|p| > 2^52 tolerances) are only merged when exactly equal.
constexpr double kMaxCell = 4.0e15;

bool cell_of(const Eigen::Vector3d& p, double tolerance, CellKey& key) {
  std::int64_t c[3];
  for (int i = 0; i < 3; ++i) {
    const double f = std::floor(p[i] / tolerance);
    if (!(std::fabs(f) <= kMaxCell)) return false;  // also false for NaN
    c[i] = static_cast<std::int64_t>(f);
  }
  key = {c[0], c[1], c[2]};
  return true;
}

// ---------------------------------------------------------------------------------------
// Messages

std::string format_point(const Eigen::Vector3d& p) {
  return "(" + format_number(p.x()) + ", " + format_number(p.y()) + ", " + format_number(p.z()) +
         ")";
}

// Facets are numbered from 1 in messages, the way a person counts them in a file.
std::string facet_name(std::size_t index) { return "facet " + std::to_string(index + 1); }

std::string edge_name(const TriangleMesh& mesh, int a, int b) {
  return "edge between vertices " + format_point(mesh.vertices[a]) + " and " +
         format_point(mesh.vertices[b]);
}

// ---------------------------------------------------------------------------------------
// Connectivity

struct HalfEdge {
  int lo, hi;    // undirected key, lo < hi
  bool forward;  // true when the facet traverses it from lo to hi
  int facet;
};

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];  // path halving keeps the trees flat
      i = parent[i];
    }
    return i;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

double triangle_volume_term(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c) {
  return a.dot(b.cross(c)) / 6.0;
}

}  // namespace

TriangleMesh weld(const TriangleSoup& soup, double tolerance_m) {
  TriangleMesh mesh;
  mesh.triangles.reserve(soup.size());
  // A non-positive or non-finite tolerance means: merge exactly coincident points only.
  const bool use_grid = tolerance_m > 0.0 && std::isfinite(tolerance_m);
  const double tol2 = use_grid ? tolerance_m * tolerance_m : 0.0;

  std::unordered_map<ExactKey, int, TripleHash> exact;
  std::unordered_map<CellKey, std::vector<int>, TripleHash> grid;
  exact.reserve(soup.size() * 3 / 2 + 1);
  if (use_grid) grid.reserve(soup.size() * 3 / 2 + 1);

  auto index_of = [&](const Eigen::Vector3d& p) -> int {
    const ExactKey ek = exact_key(p);
    // A point with a NaN coordinate is never equal to anything: it stays a vertex of its
    // own, so that validate_and_orient can name the facet that holds it.
    const bool finite = p.allFinite();
    if (finite) {
      if (auto it = exact.find(ek); it != exact.end()) return it->second;
    }
    CellKey cell;
    const bool in_grid = use_grid && finite && cell_of(p, tolerance_m, cell);
    if (in_grid) {
      // A representative within the tolerance lies at most one cell away on each axis.
      int best = -1;
      double best_d2 = std::numeric_limits<double>::infinity();
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        for (std::int64_t dy = -1; dy <= 1; ++dy) {
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            auto it = grid.find({cell.x + dx, cell.y + dy, cell.z + dz});
            if (it == grid.end()) continue;
            for (int v : it->second) {
              const double d2 = (mesh.vertices[v] - p).squaredNorm();
              if (d2 <= tol2 && d2 < best_d2) {
                best = v;
                best_d2 = d2;
              }
            }
          }
        }
      }
      if (best >= 0) {
        exact.emplace(ek, best);
        return best;
      }
    }
    const int index = static_cast<int>(mesh.vertices.size());
    mesh.vertices.push_back(p);
    if (finite) exact.emplace(ek, index);
    if (in_grid) grid[cell].push_back(index);
    return index;
  };

  for (const auto& tri : soup) {
    const std::array<int, 3> t{index_of(tri[0]), index_of(tri[1]), index_of(tri[2])};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // collapsed by the weld
    mesh.triangles.push_back(t);
  }
  return mesh;
}

double signed_volume(const TriangleMesh& mesh) {
  double volume = 0.0;
  for (const auto& t : mesh.triangles) {
    volume += triangle_volume_term(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
  }
  return volume;
}

void flip_orientation(TriangleMesh& mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

void validate_and_orient(TriangleMesh& mesh, const std::string& source, double min_area_m2) {
  const std::size_t n_vertices = mesh.vertices.size();
  const std::size_t n_facets = mesh.triangles.size();
  if (n_facets == 0) {
    throw InputError(source, "", "a closed triangle mesh", "no facets");
  }
  if (n_facets > static_cast<std::size_t>(std::numeric_limits<int>::max() / 3)) {
    throw InputError(source, "",
                     "at most " + std::to_string(std::numeric_limits<int>::max() / 3) + " facets",
                     std::to_string(n_facets) + " facets");
  }

  // Per-facet checks come first: an edge report about a facet with a NaN corner would
  // point the user at the wrong fault.
  for (std::size_t f = 0; f < n_facets; ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= n_vertices) {
        throw InputError(source, facet_name(f),
                         "vertex indices in [0, " + std::to_string(n_vertices) + ")",
                         "index " + std::to_string(t[k]));
      }
    }
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = mesh.vertices[t[k]];
      if (!p.allFinite()) {
        throw InputError(source, facet_name(f), "finite vertex coordinates",
                         "vertex " + format_point(p));
      }
    }
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    // Repeated indices are degenerate whatever min_area_m2 is: they break the edge logic.
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(area >= min_area_m2)) {
      throw InputError(source, facet_name(f),
                       "a facet of area at least " + format_number(min_area_m2) + " m^2",
                       "area " + format_number(area) + " m^2, vertices " + format_point(a) + " " +
                           format_point(b) + " " + format_point(c));
    }
  }

  // Every directed edge, sorted by its undirected key: equal keys become neighbours, which
  // makes the closedness and orientation checks O(N log N).
  std::vector<HalfEdge> edges;
  edges.reserve(3 * n_facets);
  for (std::size_t f = 0; f < n_facets; ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int from = t[k], to = t[(k + 1) % 3];
      edges.push_back({std::min(from, to), std::max(from, to), from < to, static_cast<int>(f)});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const HalfEdge& l, const HalfEdge& r) {
    if (l.lo != r.lo) return l.lo < r.lo;
    if (l.hi != r.hi) return l.hi < r.hi;
    return l.facet < r.facet;
  });

  // Closedness is reported before orientation, since a flip is meaningless on a hole.
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    if (j - i != 2) {
      std::string facets;
      for (std::size_t k = i; k < j && k < i + 4; ++k) {
        facets += (k == i ? "" : ", ") + std::to_string(edges[k].facet + 1);
      }
      if (j - i > 4) facets += ", ...";
      throw InputError(source, edge_name(mesh, edges[i].lo, edges[i].hi),
                       "closed mesh: every edge shared by exactly 2 facets",
                       "edge used by " + std::to_string(j - i) + " facet(s) (" + facets + ")");
    }
    i = j;
  }

  UnionFind components(n_facets);
  for (std::size_t i = 0; i < edges.size(); i += 2) {
    const HalfEdge& e0 = edges[i];
    const HalfEdge& e1 = edges[i + 1];
    if (e0.forward == e1.forward) {
      const int from = e0.forward ? e0.lo : e0.hi;
      const int to = e0.forward ? e0.hi : e0.lo;
      throw InputError(source, edge_name(mesh, e0.lo, e0.hi),
                       "consistently oriented facets (neighbours traverse their common edge in "
                       "opposite directions)",
                       "facets " + std::to_string(e0.facet + 1) + " and " +
                           std::to_string(e1.facet + 1) + " both run from " +
                           format_point(mesh.vertices[from]) + " to " +
                           format_point(mesh.vertices[to]));
    }
    components.unite(e0.facet, e1.facet);
  }

  // Orientation is decided per connected body, so that a mesh holding several closed
  // bodies comes out with every one of them outward.
  std::vector<double> volume_of_component(n_facets, 0.0);
  for (std::size_t f = 0; f < n_facets; ++f) {
    const auto& t = mesh.triangles[f];
    volume_of_component[components.find(static_cast<int>(f))] +=
        triangle_volume_term(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
  }
  for (std::size_t f = 0; f < n_facets; ++f) {
    if (volume_of_component[components.find(static_cast<int>(f))] < 0.0) {
      std::swap(mesh.triangles[f][1], mesh.triangles[f][2]);
    }
  }
  const double volume = signed_volume(mesh);
  if (!(volume > 0.0)) {
    // Closed and consistent, yet flat: e.g. two facets glued back to back.
    throw InputError(source, "", "a closed surface enclosing a positive volume",
                     "volume " + format_number(volume) + " m^3");
  }
}

BoundingBox bounding_box(const TriangleMesh& mesh) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  BoundingBox box{Eigen::Vector3d::Constant(inf), Eigen::Vector3d::Constant(-inf)};
  for (const auto& v : mesh.vertices) {
    box.min = box.min.cwiseMin(v);
    box.max = box.max.cwiseMax(v);
  }
  return box;
}

}  // namespace dissel
