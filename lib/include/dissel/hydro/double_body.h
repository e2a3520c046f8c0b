// The double-body flow of a hull at its rest waterline: the Hess & Smith source panel method
// of panel_method.h on the wetted part of the hull, with the image of every panel in the
// undisturbed free surface (the rigid-wall, zero-Froude-number limit of the free-surface
// condition, spec section 2, "Decision" in docs/dissel-hull.md). The solution is
// precomputed once per geometry: for each of the six rigid-body modes (the Kirchhoff unit
// problems, surge ... yaw about a reference point) the source strengths, the potential and
// the full velocity at every panel centroid. The time-domain hull model takes its Bernoulli
// pressure from these unit solutions (forces/dissel_hull.h).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "dissel/core/frames.h"
#include "dissel/geometry/mesh.h"
#include "dissel/hydro/kelvin.h"
#include "dissel/hydro/panel_method.h"

namespace dissel {

struct DoubleBodyOptions {
  // Of these the double body uses far_field_ratio, curvature_correction and feature_angle_rad.
  // It is the source formulation on the triangles whatever `panel.formulation` and
  // `panel.merge_coplanar_pairs` say: the hull model needs the fluid velocity at the
  // centroids, which the source strengths give directly (docs/panel-method.md, "Two
  // formulations", on what the direct one would need).
  PanelOptions panel;
  // Pieces that the waterline cut leaves smaller than this fraction of the median panel area
  // are dropped: a sliver's centroid sits on its neighbour's edge, where the collocation is
  // ill-posed, and its area is negligible.
  double sliver_area_ratio = 1e-3;
  // Threads for the influence loops; 0 = all hardware threads.
  int threads = 0;
  // Solve a wetted surface that is its own mirror image in y = 0 (every panel has a mirror
  // partner, the reference point on y = 0) as two half systems, the symmetric modes (surge,
  // heave, pitch) and the antisymmetric ones (sway, roll, yaw), with the mirror panels'
  // influence folded in: a quarter of the LU work, and the symmetry exact. Any other
  // surface is solved whole.
  bool use_symmetry = true;
};

struct DoubleBody {
  // Solved as two mirror half systems (DoubleBodyOptions::use_symmetry), not whole.
  bool mirrored = false;
  // The wetted hull at rest (the lower half of the double body), hull frame, outward.
  std::vector<std::array<Eigen::Vector3d, 3>> panels;
  std::vector<int> parent_triangle;  // index into the hull mesh's triangles
  std::vector<Eigen::Vector3d> centroids, normals;
  std::vector<double> areas;
  // The rest waterplane in the hull frame: points p with up . p + offset = 0; up points out
  // of the water. The image of p is p - 2 (up . p + offset) up.
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();
  // Per unit velocity of each mode (columns surge, sway, heave, roll, pitch, yaw about the
  // reference point): source strength (m/s per m/s), potential at the centroid (m^2/s per
  // m/s), and the full fluid velocity at the centroid, on the fluid side (3 x 6 each).
  Eigen::MatrixXd source_strength, potential;
  std::vector<Eigen::Matrix<double, 3, 6>> velocity;
  // Added mass of the wetted hull, A_ij = -rho * sum_k phi_j n_i a_k over the lower half
  // (half that of the double body), symmetric part, about the reference point. kg, kg m, kg m^2.
  Eigen::Matrix<double, 6, 6> added_mass = Eigen::Matrix<double, 6, 6>::Zero();
  double density_kg_m3 = 0.0;

  Eigen::Vector3d image(const Eigen::Vector3d& p) const { return p - 2.0 * (up.dot(p) + offset) * up; }
  double height_above_waterplane(const Eigen::Vector3d& p) const { return up.dot(p) + offset; }
};

// Clips `hull` (closed, outward, hull frame) at the calm waterline of `rest` and solves the
// six unit problems on the wetted part with images. Cost: 4 N^2 exact or far-field triangle
// influences and one N x N LU with six right-hand sides (N wetted panels). Throws InputError
// for a hull with nothing under water.
DoubleBody solve_double_body(const TriangleMesh& hull, const Placement<double>& rest,
                             const Eigen::Vector3d& reference_point, double density_kg_m3,
                             const DoubleBodyOptions& options = {});

// The closed double-body mesh (the wetted hull and its image, welded along the waterline):
// for pictures, and for the curvature estimate of the self term.
TriangleMesh double_body_mesh(const DoubleBody& body);

// The steady double-body flow of the hull moving ahead at `speed_m_s` (+x) as point sources
// for the Havelock/Kochin wave resistance (hydro/kelvin.h): one source per wetted panel, at its
// centroid, of volume flux Q_k = U sigma_k,surge A_k (the surge unit solution; the images above
// the waterplane are left out, the Kelvin source carries the free surface), in the wave frame
// (x, y of the hull frame, z = height above the rest waterplane). This is the "panel" source
// mode of `dissel wave-resistance`; for a thin hull it tends to Michell's distribution
// (docs/far-field.md). Needs a level rest placement (up = +z).
SourceDistribution double_body_wave_sources(const DoubleBody& body, double speed_m_s);

}  // namespace dissel
