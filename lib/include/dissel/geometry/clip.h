// The wetted surface of a hull mesh at a given placement, as explicit facets: every facet
// cut by the free surface is split exactly along the waterline. The free surface is either
// the calm plane z_earth = 0 or a general single-valued surface z_earth = eta(x, y) (waves,
// the ship's own wave system). Facets and waterline are returned in the hull frame, each
// piece tagged with the mesh triangle it came from, so that per-panel pressures can be
// integrated over the part that is wet at that instant.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <vector>

#include "dissel/core/frames.h"
#include "dissel/geometry/mesh.h"

namespace dissel {

struct WettedFacet {
  std::array<Eigen::Vector3d, 3> vertices;  // hull frame, same winding as the parent
  int parent_triangle = -1;
  double area_m2 = 0.0;
  Eigen::Vector3d centroid_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, outward, hull frame
};

struct WettedSurface {
  std::vector<WettedFacet> facets;
  // Closed waterline loops (hull frame), counter-clockwise seen from above (earth z); each
  // point lies on a mesh edge. A hull cut once by
  // the surface has one loop; a sonar dome or a bulb breaking the surface adds others.
  std::vector<std::vector<Eigen::Vector3d>> waterline_loops;

  double wetted_area_m2() const;
};

// Free surface z = eta(x, y), earth frame, metres.
using SurfaceElevation = std::function<double(double x_m, double y_m)>;

WettedSurface clip_below_plane(const TriangleMesh& mesh, const Placement<double>& placement);

// Crossings along each edge are found by safeguarded root finding on
// z(s) - eta(x(s), y(s)) to `tolerance_m`; for a plane eta this equals clip_below_plane.
// Inside a facet the cut is the straight line between its two edge crossings, so a surface
// curved on the scale of a facet is followed to within its sag over the facet.
WettedSurface clip_below_surface(const TriangleMesh& mesh, const Placement<double>& placement,
                                 const SurfaceElevation& eta, double tolerance_m = 1e-9);

}  // namespace dissel
