// The DiSSEL hull force (spec sections 2, 4 and 6): the potential-flow pressure integrated
// over the instantaneous wetted surface of the hull mesh.
//
//   precompute (once per geometry, solve_double_body): the six Kirchhoff unit solutions of the
//     double body at the rest waterline, their velocity at every wetted panel, and (with
//     "lift") the centreplane lifting-surface unit solutions for sway, roll and yaw, whose sheet
//     strength is put as +/- half a tangential velocity jump on the two sides of the hull;
//   every evaluation: the mesh is clipped at the instantaneous waterline in its current
//     attitude and heave (exactly, facet by facet, as the hydrostatics is), and on each wetted
//     piece the quasi-steady Bernoulli pressure
//         p = rho/2 (|V_b|^2 - |q|^2),  q = P_t (sum_j nu_j grad phi_j + lift - V_b)     [2]
//     (V_b = V + Omega x r the velocity of the hull point, P_t the tangential projection, nu
//     the six body velocities about the centre of gravity) is integrated, minus the pressure
//     of the blocking-theory effect strip [BK1]-[BK4], [11a]. The time-derivative term of
//     Bernoulli is the added-mass matrix, which the simulator moves to the left-hand side
//     ([8], [9]); the steady terms give the added-mass Coriolis forces and the Munk moment.
//     The time loop evaluates this integral through DisselPressureTables (quadratic forms of
//     the wholly wet triangles in a bounding-box tree; only the waterline triangles are
//     clipped); evaluate_reference keeps the plain loop, and the two agree to round-off.
//     The two integrals are in forces/dissel_hull_pressure.h, the evaluation that combines
//     them with the strip, the lift fraction and the resistance in forces/dissel_hull_evaluate.h;
//     this header holds the data, the model and its builders.
//   plus the explicit, switchable surge terms: ITTC-1957 friction with a declared form
//     factor over the instantaneous wetted area, and a wave resistance table.
// Decisions and their reasons: docs/dissel-hull.md.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include "dissel/core/interpolation.h"
#include "dissel/core/ship.h"
#include "dissel/dynamics/state.h"
#include "dissel/forces/cross_flow.h"
#include "dissel/forces/kinematics.h"
#include "dissel/geometry/quad_split.h"
#include "dissel/forces/rudder.h"
#include "dissel/hydro/double_body.h"
#include "dissel/hydro/lifting_surface.h"

namespace dissel {

// Tables of the fast per-step pressure integration (docs/dissel-hull.md, "Speed"). On a
// wholly wet triangle the pressure wrench is a quadratic form in nu with constant
// coefficients: (force, moment about G) = h (k . m(nu)), m(nu) the 21 products nu_a nu_b
// (a <= b, in the order of rest_quadratic). The triangles are grouped in a bounding-box tree
// whose nodes hold the sum of h k^T of their triangles; a node whose box is below the
// instantaneous waterline is added as one 6 x 21 form, one above it is skipped, and only
// the triangles of the leaves that the waterline may cut are clipped. The "deep" nodes
// (every vertex more than `margin_m` below the rest waterline; default 0) are summed once in
// `deep_form`: per step the largest of them (the frontier) cost one box test each, and one
// that is not wholly wet any more is taken out of the sum and walked like the others. Exact
// at every attitude; the margin and the leaf size change the speed only.
struct DisselPressureTables {
  static constexpr int kPlain = 0, kDeep = 1, kMixed = 2;
  static constexpr int kMaxLeaf = 64;  // triangles per leaf at most
  struct Node {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero(), half = Eigen::Vector3d::Zero();  // box of its vertices
    int begin = 0, end = 0;     // its triangles: order[begin, end)
    int left = -1, right = -1;  // children; a leaf: left = -1 - (its number among the leaves)
    int kind = kPlain;          // kDeep: all its triangles in deep_form; kMixed: some
    double area_m2 = 0;
    int left_or_leaf() const { return -1 - left; }  // a leaf's number
  };
  std::vector<Vector6<double>> facet_h;                 // -A (n, r x n)
  std::vector<Eigen::Vector3d> facet_h_lateral;         // -A n_y (1, -r_z, r_x): (Y, K, N) of n_l = n_y e_y
  std::vector<Eigen::Matrix<double, 21, 1>> facet_k;    // p0 = k . m(nu): without the lift
  // p - p0, the lift's part: nonzero only on the 15 pairs with sway, roll or yaw (kLiftPairs).
  static constexpr int kLiftPairCount = 15;
  static constexpr std::array<int, kLiftPairCount> kLiftPairs = {1, 3, 5, 6, 7, 8, 9, 10, 12, 14, 15, 16, 17, 19, 20};
  std::vector<Eigen::Matrix<double, kLiftPairCount, 1>> facet_k_lift;
  std::vector<double> facet_area_m2;
  std::vector<Eigen::Matrix<double, 3, 6>> facet_mode_t;  // P_t (mode_velocity + lift along x)
  std::vector<Eigen::Vector3d> facet_tangent_x;           // P_t e_x: the lift's direction on the triangle
  // A wholly wet triangle's forms. With the lift at the full Kutta circulation: the wrench is
  // facet_form(t) m(nu). The lift's part alone, (Y, K, N) = facet_form_lift(t) m_lift(nu), m_lift
  // the products of kLiftPairs: with a lift fraction kappa other than 1 (ModelParameters::
  // hull_lift_fraction) the sums add (kappa - 1) times its sum.
  Eigen::Matrix<double, 6, 21> facet_form(int t) const {
    Eigen::Matrix<double, 6, 21> form = facet_h[t] * facet_k[t].transpose();
    add_lateral(t, form);
    return form;
  }
  void add_lateral(int t, Eigen::Matrix<double, 6, 21>& form) const {
    const Eigen::Vector3d& hl = facet_h_lateral[t];
    for (int i = 0; i < kLiftPairCount; ++i) {
      const double k = facet_k_lift[t][i];
      form(1, kLiftPairs[i]) += hl[0] * k;
      form(3, kLiftPairs[i]) += hl[1] * k;
      form(5, kLiftPairs[i]) += hl[2] * k;
    }
  }
  Eigen::Matrix<double, 3, kLiftPairCount> facet_form_lift(int t) const {
    return facet_h_lateral[t] * facet_k_lift[t].transpose();
  }
  // The wrench of facet_form(t); `lift_pressure` receives the lift's pressure p - p0, whose
  // (Y, K, N) is facet_h_lateral(t) times it.
  Vector6<double> facet_wrench(int t, const Eigen::Matrix<double, 21, 1>& m, double& lift_pressure) const {
    Vector6<double> w = facet_h[t] * facet_k[t].dot(m);
    double pl = 0.0;
    for (int i = 0; i < kLiftPairCount; ++i) pl += facet_k_lift[t][i] * m[kLiftPairs[i]];
    w[1] += facet_h_lateral[t][0] * pl;
    w[3] += facet_h_lateral[t][1] * pl;
    w[5] += facet_h_lateral[t][2] * pl;
    lift_pressure = pl;
    return w;
  }
  std::vector<Eigen::Vector3d> vertex_rel;                // hull vertex less G
  std::vector<int> order;                               // triangles in tree order
  std::vector<std::array<int, 3>> facet_local;          // in tree order: vertices in their leaf's list
  std::vector<int> leaf_vertex_begin;                   // per leaf, into leaf_vertex_rel (and one past)
  std::vector<Eigen::Vector3d> leaf_vertex_rel;         // each leaf's vertices less G
  std::vector<int> frontier;                            // the largest nodes that are not kMixed
  std::vector<Node> nodes;                              // nodes[0]: the root
  std::vector<Eigen::Matrix<double, 6, 21>> node_form;  // sum of facet_form over the node
  std::vector<Eigen::Matrix<double, 3, kLiftPairCount>> node_form_lift;  // sum of h_lateral k_lift^T
  Eigen::Matrix<double, 6, 21> deep_form = Eigen::Matrix<double, 6, 21>::Zero();
  Eigen::Matrix<double, 3, kLiftPairCount> deep_form_lift = Eigen::Matrix<double, 3, kLiftPairCount>::Zero();
  double deep_area_m2 = 0, margin_m = 0;
  int leaf_facets = 0;
  // Candidates of the blocking strip per side (0 starboard, 1 port), by the lower end of
  // their girth extent, bilge_distance - strip_ramp / 2.
  std::array<std::vector<int>, 2> strip_facets;
  std::array<std::vector<double>, 2> strip_lower_m;
  bool ready = false;
};

// Everything the time loop reads, in the hull frame, per hull-mesh triangle.
struct DisselHullData {
  TriangleMesh hull;                     // the ship's mesh (closed, outward)
  DoubleBody body;                       // the unit solutions at rest
  Eigen::Vector3d cog_hull_m = Eigen::Vector3d::Zero();
  double density_kg_m3 = 0, kinematic_viscosity_m2_s = 0, length_m = 0, gravity_m_s2 = 9.81;
  // Per hull triangle: velocity of the six modes at it (3 x 6; above the rest waterline the
  // image of the nearest wetted panel's, by the double body's symmetry), its outward normal,
  // the lift's tangential velocity per unit sway velocity, roll rate and yaw rate (m/s per m/s,
  // m/s per rad/s, along the hull's x axis, with the sign of the side), and its place on the
  // bilge strip of its side.
  std::vector<Eigen::Matrix<double, 3, 6>> mode_velocity;
  std::vector<Eigen::Vector3d> normal;
  std::vector<double> lift_per_sway, lift_per_roll_rate, lift_per_yaw_rate;
  std::vector<double> side;              // +1 port, -1 starboard (0 on the centreplane)
  std::vector<double> bilge_distance_m;  // from the bilge line of its side, in the section plane
  std::vector<double> strip_ramp_m;      // girth extent of the triangle across the strip
  std::vector<PlanformStation> lift_planform;  // the centreplane profile (s = depth)
  // Per rudder of the ship: the hull-frame x of the lattice's trailing edge (the stern
  // profile) at the rudder's depth, where the Kutta condition makes the flow leave along the
  // centreplane. Empty without lift. rudder.h ("inflow_angle": "hull_flow").
  std::vector<double> rudder_trailing_edge_x_m;
  double strip_length_m = 0;             // L_object of [BK3]: the wetted length at rest
  double roll_natural_frequency_rad_s = 0;  // omega of [BK4] for roll
  double rest_heel_rad = 0;
  DisselHullOptions options;
  // The steady pressure integral over the rest wetted surface without lift, as a quadratic
  // form in nu: W_i = sum over pairs a <= b of rest_quadratic(i, pair) nu_a nu_b, over the
  // pairs that the Kirchhoff anchor takes out (two in-plane or two vertical motions); the
  // columns of the mixed pairs are zero.
  Eigen::Matrix<double, 6, 21> rest_quadratic = Eigen::Matrix<double, 6, 21>::Zero();
  // The added mass of the steady Kirchhoff terms: that of the double body without the rows
  // and columns of heave and pitch.
  Matrix6d steady_added_mass = Matrix6d::Zero();
  bool anchored = false;
  DisselPressureTables fast;  // the fast pressure integration (build_pressure_tables)
  // Wave resistance coefficient table C_w(Fn) on the rest wetted area (empty: none).
  std::vector<double> wave_froude, wave_cw;
  double rest_wetted_area_m2 = 0;
  // Cross-flow drag strips along the wetted length at rest (forces/cross_flow.h); the drag
  // coefficient is ModelParameters::hull_cross_flow_drag, not part of these cached data.
  std::vector<CrossFlowStation> cross_flow_stations;
};

// Per-call diagnostics of the pressure integration (for pictures and tests). Forces and
// moments in the ship frame about the centre of gravity.
template <typename T>
struct DisselHullBreakdown {
  Wrench<T> pressure;  // potential-flow pressure over the wetted surface, strip removed
  Wrench<T> blocked;   // the pressure force of the effect strip that was removed
  Wrench<T> resistance;  // friction plus wave resistance
  Wrench<T> cross_flow;  // cross-flow drag (forces/cross_flow.h)
  T wetted_area_m2 = T(0.0), effect_area_m2 = T(0.0);
};

// The caller's scratch space for the reference pressure integration (the instantaneous height
// of every hull vertex), so that a call allocates nothing once it has grown: the right-hand
// side's workspace holds one (dynamics/rhs.h). Without one, each call makes its own.
template <typename T>
struct DisselHullWorkspace {
  std::vector<T> vertex_height;
};

struct DisselHullModel {
  static constexpr const char* kName = "dissel";
  std::shared_ptr<const DisselHullData> data;

  // About the centre of gravity, from the double-body unit solutions.
  Matrix6d added_mass() const { return data->body.added_mass; }

  // How the pressure over the wetted surface is integrated: kFast with the precomputed
  // quadratic forms (DisselPressureTables), kReference facet by facet over the whole mesh.
  // The two agree to round-off (tests/forces/dissel_hull_test.cpp); the reference is used
  // when `pressure_pa` is asked for, and for scalar types other than double and
  // ceres::Jet<double, N>.
  enum class PressurePath { kFast, kReference };

  // `pressure_pa`, when given, receives the pressure on each hull triangle (0 where dry).
  template <typename T>
  Wrench<T> evaluate_detailed(const KinematicState<T>& k, const ModelParameters<T>& params,
                              DisselHullBreakdown<T>* breakdown = nullptr,
                              std::vector<double>* pressure_pa = nullptr,
                              PressurePath path = PressurePath::kFast,
                              DisselHullWorkspace<T>* workspace = nullptr) const;

  // The same with the straightforward full loop (the reference of the fast path).
  template <typename T>
  Wrench<T> evaluate_reference(const KinematicState<T>& k, const ModelParameters<T>& params,
                               DisselHullBreakdown<T>* breakdown = nullptr) const {
    return evaluate_detailed(k, params, breakdown, nullptr, PressurePath::kReference);
  }
};

// Builds the data: solves the double body at `rest`, maps every hull triangle to its unit
// velocities, and lays out the lift and the bilge strip. Results are cached per geometry
// within the process, so rebuilding a model with other constants costs nothing.
std::shared_ptr<const DisselHullData> build_dissel_hull(const Ship& ship, const Eigen::Vector3d& cog_hull_m,
                                                        const Placement<double>& rest);

// (Re)builds data.fast from the rest of the data: the per-triangle quadratic forms and a
// bounding-box tree of leaves of at most `leaf_facets` triangles (1 to 64); triangles whose
// vertices are all deeper than `margin_m` below the rest waterline go into the precomputed
// deep sum. build_dissel_hull calls it with the defaults (margin 0: the deep sum is the
// triangles wholly wet at rest; measured fastest, docs/dissel-hull.md "Speed"). The margin
// and the leaf size change the speed only, never the result.
void build_pressure_tables(DisselHullData& data, const Placement<double>& rest, double margin_m = 0.0,
                           int leaf_facets = 8);

// Compiled once, in the library (lib/src/forces/dissel_hull_double.cpp, dissel_hull_jet13.cpp),
// for double and for the inverse's Jet13; other scalars instantiate it where they use it, from
// forces/dissel_hull_evaluate.h.
#define DISSEL_HULL_INSTANCES(PREFIX, T)                                                       \
  PREFIX template Wrench<T> DisselHullModel::evaluate_detailed<T>(                             \
      const KinematicState<T>&, const ModelParameters<T>&, DisselHullBreakdown<T>*,            \
      std::vector<double>*, DisselHullModel::PressurePath, DisselHullWorkspace<T>*) const;
DISSEL_HULL_INSTANCES(extern, double)
DISSEL_HULL_INSTANCES(extern, Jet13)

}  // namespace dissel
