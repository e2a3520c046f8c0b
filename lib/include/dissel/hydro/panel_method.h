// A constant-strength source panel method (Hess & Smith 1964) for a closed body in
// unbounded fluid: the six Kirchhoff unit potentials of rigid-body motion and the 6x6
// added-mass matrix. It is the first brick of the potential-flow hull model; free surface,
// lifting wake and symmetry planes come on top of it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <numbers>

#include "dissel/geometry/mesh.h"

namespace dissel {

// Potential and velocity induced at a field point by a source of unit strength spread
// uniformly over a flat triangle. The convention is phi = -1/(4 pi) * integral of 1/r dS,
// so a positive source sends fluid outward (unit volume flux per unit area).
struct SourceInfluence {
  double potential = 0.0;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

// The exact integrals over the flat triangle (v0, v1, v2), in the vector form of
// Newman (1986, J. Eng. Math. 20, 113-126) and Katz & Plotkin (2001, sec. 10.4): per edge, the
// logarithm of the line integral of 1/r, plus the signed solid angle of the triangle (Van
// Oosterom & Strackee 1983). The velocity is singular on the edges; a point on the panel
// plane inside the triangle gets the limit from the side the normal (v1-v0)x(v2-v0)
// points to, whose normal component is +1/2.
SourceInfluence source_triangle_exact(const std::array<Eigen::Vector3d, 3>& triangle,
                                      const Eigen::Vector3d& field_point);

// The far-field expansion about the centroid to quadrupole order (the dipole moment about
// the centroid vanishes); relative error of order (panel size / distance)^3.
SourceInfluence source_triangle_far(const std::array<Eigen::Vector3d, 3>& triangle,
                                    const Eigen::Vector3d& field_point);

// The exact form within `far_field_ratio` panel diameters of the centroid, the expansion
// beyond. At the default ratio the expansion is within 1e-3 of the exact value (6e-4 on
// a skewed test triangle), which moves the added mass of the test bodies by < 1e-5.
inline constexpr double kDefaultFarFieldRatio = 4.0;
SourceInfluence source_triangle(const std::array<Eigen::Vector3d, 3>& triangle,
                                const Eigen::Vector3d& field_point,
                                double far_field_ratio = kDefaultFarFieldRatio);

// A triangle with the parts of source_triangle that do not depend on the field point
// computed once (centroid, area, second moment, the far-field distance): the same values as
// source_triangle bit for bit, at a fraction of its cost in the influence loops, where each
// panel meets every collocation point.
struct SourcePanel {
  std::array<Eigen::Vector3d, 3> triangle;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();  // integral of d d^T dS about the centroid
  double area = 0.0, second_moment_trace = 0.0;
  double far_limit_squared = 0.0;  // (far_field_ratio * diameter)^2
};
SourcePanel source_panel(const std::array<Eigen::Vector3d, 3>& triangle,
                         double far_field_ratio = kDefaultFarFieldRatio);
SourceInfluence source_triangle(const SourcePanel& panel, const Eigen::Vector3d& field_point);

// The solution of the six radiation (Kirchhoff) problems dphi_j/dn = n_j, with n the
// outward normal of the body (into the fluid), n_{1..3} the normal itself and
// n_{4..6} = (x - reference_point) x n. Columns are the modes surge, sway, heave, roll,
// pitch, yaw; rows are panels in `mesh.triangles` order. Per unit velocity, SI units:
// phi_j in m^2/s per (m/s) for translations and m^3/s per (rad/s) for rotations.
struct PanelSolution {
  // N x 6, phi_j at the panel centroids. A triangle merged into a quadrilateral panel
  // (PanelOptions::merge_coplanar_pairs) carries its panel's value.
  Eigen::MatrixXd potential;
  // N x 6, sigma_j on each triangle: the source formulation only (empty for the direct one).
  Eigen::MatrixXd source_strength;
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();
  int unknowns = 0;  // panels solved for: triangles, less one per merged pair
};

// The generalised normals n_j (N x 6) of the panels about `reference_point`: the
// right-hand sides of the six problems and the weights of the added-mass integrals.
Eigen::MatrixXd generalised_normals(const TriangleMesh& mesh,
                                    const Eigen::Vector3d& reference_point);

// How solve_radiation sets up the boundary-integral equation (docs/panel-method.md):
// - kDirect: Green's third identity for the potential itself (the "direct" or potential
//   formulation of Morino and of Capytaine's default): on each panel i,
//   phi_i / 2 - sum_{j != i} D_ij phi_j = sum_j S_ij dphi/dn_j, with D_ij the double-layer
//   (solid-angle) influence of panel j at centroid i and S_ij its source potential. The
//   known normal velocity enters through the source integrals only, and no self-term
//   correction is needed: it converges at second order to the exact added mass.
// - kSource: Hess & Smith's source distribution, sigma/2 + sum_{j != i} n_i.v_ij sigma_j
//   = dphi/dn_i, then phi = S sigma. It is the formulation of the double body
//   (double_body.h), which needs the velocity at the centroids; first order.
enum class PanelFormulation { kDirect, kSource };

struct PanelOptions {
  PanelFormulation formulation = PanelFormulation::kDirect;
  // Pairs of facets that share an edge, lie in one plane (to 1e-5 of the shared edge's
  // length, which keeps a float STL file's quads) and form a convex quadrilateral become one
  // panel of constant strength, collocated at its centroid:
  // an offsets table or a UV sphere lofted into quads and split for the triangle mesh is
  // solved on its quads again, with half the unknowns and a smaller error (a quad's centroid
  // is a better collocation point than those of its two triangles). Facets without such a
  // partner stay triangles.
  bool merge_coplanar_pairs = true;
  // Panel diameters beyond which source_triangle switches to the far-field expansion.
  double far_field_ratio = kDefaultFarFieldRatio;
  // Flat panels inscribed in a curved body miss the normal velocity that the curvature of
  // the body under each panel induces at its own centroid; the resulting error in A is
  // first order in the panel size (+2.7 % for a 1280-panel sphere, +3.7 % in k2 for a
  // 1872-panel 6:1 spheroid). With the correction, the self term is
  // 1/2 + H * I_self / (8 pi), with H the panel's mean curvature from the dihedral angles
  // of its edges and I_self the integral of 1/r over the panel at its centroid (the
  // leading term for a paraboloidal patch, docs/panel-method.md). false gives the plain
  // Hess & Smith self term of exactly 1/2. The source formulation only: the direct one
  // needs no correction, and ignores it.
  bool curvature_correction = true;
  // Edges whose dihedral angle exceeds this are taken as real edges of the body (chine,
  // transom, deck edge), where the flat panels are exact, and add no curvature.
  double feature_angle_rad = std::numbers::pi / 6.0;  // 30 degrees
};

// Collocation at the panel centroids, all influences evaluated with source_triangle (a
// quadrilateral panel as the sum of its two triangles, or one far-field expansion of its
// moments), and one dense LU factorisation (LAPACK's dgetrf, core/dense_solve.h) for the six
// right-hand sides together; the influence passes on all hardware threads.
// Cost: N^2 influence evaluations and (2/3) N^3 flops; memory two N x N matrices, N the
// unknowns (PanelSolution::unknowns).
// The mesh must be closed and outward (validate_and_orient). Throws InputError for what is
// cheap to check: no facets, degenerate facets, non-positive enclosed volume.
PanelSolution solve_radiation(const TriangleMesh& mesh, const Eigen::Vector3d& reference_point,
                              const PanelOptions& options = {});

// Mean curvature (1/m, positive where the body is convex) of each panel, from the
// dihedral angles theta_e of its edges: H_k = sum over its edges of theta_e l_e / 4, over
// its area. Summed over a polyhedron, H dA gives Steiner's total mean curvature
// (1/2) sum theta_e l_e, which tends to the integral of H over the smooth surface. Edges
// sharper than `feature_angle_rad` (either sign) are left out: they are corners of the
// body, not a discretised curvature.
Eigen::VectorXd panel_mean_curvature(const TriangleMesh& mesh, double feature_angle_rad);

// The added-mass matrix A_ij = -rho * integral of phi_j n_i dS (Newman, Marine
// Hydrodynamics, 1977, ch. 4, with n out of the body), in kg, kg m and kg m^2, about the solution's
// reference point and axes of the mesh frame. The exact matrix is symmetric; the discrete one is
// not, and the symmetric part is returned.
Eigen::Matrix<double, 6, 6> added_mass(const TriangleMesh& mesh, const PanelSolution& solution,
                                       double rho);

// The discrete matrix before symmetrisation, A_ij = -rho * sum_k phi_j(k) n_i(k) area_k.
Eigen::Matrix<double, 6, 6> added_mass_unsymmetrised(const TriangleMesh& mesh,
                                                     const PanelSolution& solution, double rho);

// ||A - A^T||_F / ||A||_F of the unsymmetrised matrix: zero for the exact solution, so an
// indicator of the discretisation error, but a weak one: it vanishes on a mesh with the
// symmetries of the body (the icosphere), and on the 6:1 spheroid it ran 25 to 35 times
// below the actual error in A. Small asymmetry is necessary, not sufficient.
double added_mass_asymmetry(const TriangleMesh& mesh, const PanelSolution& solution);

}  // namespace dissel
