#include "dissel/geometry/clip.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "dissel/geometry/quad_split.h"

namespace dissel {
namespace {

std::uint64_t edge_key(int i, int j) {
  const auto lo = static_cast<std::uint64_t>(std::min(i, j));
  const auto hi = static_cast<std::uint64_t>(std::max(i, j));
  return (hi << 32) | lo;
}

// Signed height above the free surface of every vertex, and the crossing parameter of an edge.
class Clipper {
 public:
  Clipper(const TriangleMesh& mesh, const Placement<double>& placement, const SurfaceElevation* eta,
          double tolerance_m)
      : mesh_(mesh), eta_(eta), tolerance_m_(tolerance_m) {
    earth_.resize(mesh.vertices.size());
    height_.resize(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      earth_[i] = placement.to_earth(mesh.vertices[i]);
      height_[i] = height_at(earth_[i]);
    }
  }

  WettedSurface run() {
    WettedSurface out;
    for (std::size_t t = 0; t < mesh_.triangles.size(); ++t) clip_triangle(int(t), out);
    out.waterline_loops = chain_segments();
    return out;
  }

 private:
  double height_at(const Eigen::Vector3d& p_earth) const {
    return eta_ ? p_earth.z() - (*eta_)(p_earth.x(), p_earth.y()) : p_earth.z();
  }

  // Hull-frame crossing point of edge (i, j), i wet and j dry (or the reverse).
  Eigen::Vector3d crossing(int i, int j) {
    const std::uint64_t key = edge_key(i, j);
    if (auto it = crossings_.find(key); it != crossings_.end()) return it->second;
    // Always parametrise from the lower index so both facets of an edge get the same point.
    const int a = std::min(i, j), b = std::max(i, j);
    const double ha = height_[a], hb = height_[b];
    double s = ha / (ha - hb);
    if (eta_) s = refine(a, b, ha, hb, s);
    const Eigen::Vector3d p = mesh_.vertices[a] + s * (mesh_.vertices[b] - mesh_.vertices[a]);
    crossings_.emplace(key, p);
    return p;
  }

  // Illinois-type regula falsi on h(s), bracketed in [0, 1]: robust and superlinear.
  double refine(int a, int b, double ha, double hb, double s) const {
    double s_lo = 0.0, h_lo = ha, s_hi = 1.0, h_hi = hb;
    const Eigen::Vector3d& pa = earth_[a];
    const Eigen::Vector3d d = earth_[b] - earth_[a];
    int side = 0;
    for (int iter = 0; iter < 60; ++iter) {
      const double h = height_at(pa + s * d);
      if (std::abs(h) < tolerance_m_) break;
      if ((h < 0.0) == (h_lo < 0.0)) {
        s_lo = s, h_lo = h;
        if (side == -1) h_hi *= 0.5;
        side = -1;
      } else {
        s_hi = s, h_hi = h;
        if (side == 1) h_lo *= 0.5;
        side = 1;
      }
      s = (s_lo * h_hi - s_hi * h_lo) / (h_hi - h_lo);
      if (!(s > s_lo && s < s_hi)) s = 0.5 * (s_lo + s_hi);
    }
    return s;
  }

  void emit(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, int parent,
            WettedSurface& out) const {
    WettedFacet f;
    f.vertices = {a, b, c};
    f.parent_triangle = parent;
    const Eigen::Vector3d area_vector = 0.5 * (b - a).cross(c - a);
    f.area_m2 = area_vector.norm();
    if (f.area_m2 == 0.0) return;  // a corner exactly on the surface
    f.normal = area_vector / f.area_m2;
    f.centroid_m = (a + b + c) / 3.0;
    out.facets.push_back(f);
  }

  void clip_triangle(int t, WettedSurface& out) {
    const auto& tri = mesh_.triangles[t];
    const bool wet[3] = {height_[tri[0]] < 0.0, height_[tri[1]] < 0.0, height_[tri[2]] < 0.0};
    const int wet_count = int(wet[0]) + int(wet[1]) + int(wet[2]);
    if (wet_count == 0) return;
    const auto& v = mesh_.vertices;
    if (wet_count == 3) {
      emit(v[tri[0]], v[tri[1]], v[tri[2]], t, out);
      return;
    }
    const bool odd_is_wet = wet_count == 1;
    int k = 0;
    while (wet[k] != odd_is_wet) ++k;
    const int ia = tri[k], ib = tri[(k + 1) % 3], ic = tri[(k + 2) % 3];
    const Eigen::Vector3d ab = crossing(ia, ib), ac = crossing(ia, ic);
    // Each segment is the waterline part of the counter-clockwise boundary (seen from
    // outside) of the facet's wet part: ab -> ac when the odd vertex is wet, ac -> ab when it
    // is dry. Neighbouring facets then chain head to tail into closed loops.
    const std::uint64_t key_ab = edge_key(ia, ib), key_ac = edge_key(ia, ic);
    if (odd_is_wet) {
      emit(v[ia], ab, ac, t, out);
      segments_.push_back({key_ab, key_ac, ab, ac});
    } else {
      if (split_quad_along_ab_c(v[ib], v[ic])) {
        emit(ab, v[ib], v[ic], t, out);
        emit(ab, v[ic], ac, t, out);
      } else {
        emit(ab, v[ib], ac, t, out);
        emit(v[ib], v[ic], ac, t, out);
      }
      segments_.push_back({key_ac, key_ab, ac, ab});
    }
  }

  struct Segment {
    std::uint64_t from_key, to_key;
    Eigen::Vector3d from, to;
  };

  std::vector<std::vector<Eigen::Vector3d>> chain_segments() const {
    std::unordered_map<std::uint64_t, std::size_t> starting_at;
    starting_at.reserve(segments_.size());
    for (std::size_t i = 0; i < segments_.size(); ++i) starting_at[segments_[i].from_key] = i;
    std::vector<bool> used(segments_.size(), false);
    std::vector<std::vector<Eigen::Vector3d>> loops;
    for (std::size_t first = 0; first < segments_.size(); ++first) {
      if (used[first]) continue;
      std::vector<Eigen::Vector3d> loop;
      std::size_t i = first;
      while (!used[i]) {
        used[i] = true;
        if (loop.empty() || (loop.back() - segments_[i].from).norm() > 0.0)
          loop.push_back(segments_[i].from);
        auto next = starting_at.find(segments_[i].to_key);
        if (next == starting_at.end()) break;  // open chain: only on a mesh that is not closed
        i = next->second;
      }
      if (loop.size() > 1 && (loop.front() - loop.back()).norm() == 0.0) loop.pop_back();
      // The chain runs clockwise seen from above; the waterplane is reported counter-clockwise.
      std::reverse(loop.begin(), loop.end());
      if (loop.size() >= 3) loops.push_back(std::move(loop));
    }
    return loops;
  }

  const TriangleMesh& mesh_;
  const SurfaceElevation* eta_;
  double tolerance_m_;
  std::vector<Eigen::Vector3d> earth_;
  std::vector<double> height_;
  std::unordered_map<std::uint64_t, Eigen::Vector3d> crossings_;
  std::vector<Segment> segments_;
};

}  // namespace

double WettedSurface::wetted_area_m2() const {
  double a = 0.0;
  for (const auto& f : facets) a += f.area_m2;
  return a;
}

WettedSurface clip_below_plane(const TriangleMesh& mesh, const Placement<double>& placement) {
  return Clipper(mesh, placement, nullptr, 0.0).run();
}

WettedSurface clip_below_surface(const TriangleMesh& mesh, const Placement<double>& placement,
                                 const SurfaceElevation& eta, double tolerance_m) {
  return Clipper(mesh, placement, &eta, tolerance_m).run();
}

}  // namespace dissel
