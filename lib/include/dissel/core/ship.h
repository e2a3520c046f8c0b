// The immutable description of a ship, in SI units, as read from a ship JSON file
// (docs/ship-file.md). Everything is expressed in the hull frame: x forward from the aft
// perpendicular, y to port, z up from the baseline. The hull mesh is built once when the
// ship is loaded.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "dissel/core/model_choices.h"
#include "dissel/geometry/mesh.h"

namespace dissel {

struct Water {
  double density_kg_m3 = 1026.0;              // sea water, 15 degC (ITTC)
  double kinematic_viscosity_m2_s = 1.1883e-6;
  double gravity_m_s2 = 9.81;
};

struct Particulars {
  double length_pp_m = 0.0;   // Lpp; the aft perpendicular is at x = 0
  double beam_m = 0.0;        // moulded beam at the waterline
  double draft_m = 0.0;       // reference draft at midships, above the baseline
  double depth_m = 0.0;       // moulded depth (to the deck at side)
};

struct OpenWaterCurve {
  // K_T(J) tabulated, J strictly increasing; linear interpolation between points.
  std::vector<double> advance_ratio;
  std::vector<double> thrust_coefficient;
  std::vector<double> torque_coefficient;  // may be empty
};

struct Rudder {
  std::string name;
  double area_m2 = 0.0;               // movable lateral area A0
  Eigen::Vector3d position_m{0, 0, 0};  // centre of pressure, hull frame
  double span_m = 0.0;
  double root_chord_m = 0.0;
  double tip_chord_m = 0.0;
  double max_angle_rad = 0.0;
  double max_rate_rad_s = 0.0;
};

struct Propeller {
  std::string name;
  double diameter_m = 0.0;
  Eigen::Vector3d position_m{0, 0, 0};  // hub centre, hull frame
  // Either a single thrust coefficient K_T (constant) or an open-water curve.
  std::optional<double> thrust_coefficient;
  std::optional<OpenWaterCurve> open_water;
};

// Constants of the model that calibration may fit; each is declared in the ship file.
struct BlockingConstants {
  std::vector<double> c;  // c1, c3, c5, ... of [BK4]; W_block = sum c_{2k+1} (theta omega)^{2k+1}
};

struct ModelConstants {
  BlockingConstants hull_blocking;
  BlockingConstants rudder_blocking;
  double slipstream_factor = 1.6;  // k_s in u_r = k_s u_s (spec section 5)
};

struct HullSource {
  // kNone: the ship file has no "hull" (allowed only with forces.hydrostatics.model
  // "linear"); Ship::hull is then empty.
  enum class Kind { kStl, kOffsets, kWigley, kNone } kind = Kind::kStl;
  std::string path;          // absolute path of the STL or offsets file (resolved at parse)
  int girth_points = 25;     // offsets: points per half-section after resampling
  // stl, offsets: every coordinate of the file is multiplied by this (a full-scale table
  // used for a model: 1 / 45.714 for the KVLCC2's L7). 1 = the file is in metres as it is.
  double scale = 1.0;
  // Wigley generator inputs.
  double wigley_length_m = 0, wigley_beam_m = 0, wigley_draft_m = 0, wigley_depth_m = 0;
  int wigley_stations = 41, wigley_waterlines = 17;
};

// ---- Force-model choices and their constants (issue 3). Each model is chosen by name in
// the ship file's "forces" section; see docs/ship-file.md and docs/simulator.md.

// MMG standard hull model (Yasukawa & Yoshimura 2015), non-dimensional as in MMG:
// X', Y' = F / (0.5 rho Lpp d U^2), N' = N / (0.5 rho Lpp^2 d U^2), v' = v_m / U, r' = r Lpp / U,
// with MMG axes (y starboard, z down) and origin at midships. Converted to dissel's frame
// inside the model only.
struct MmgHullCoefficients {
  double r0 = 0, x_vv = 0, x_vr = 0, x_rr = 0, x_vvvv = 0;
  double y_v = 0, y_r = 0, y_vvv = 0, y_vvr = 0, y_vrr = 0, y_rrr = 0;
  double n_v = 0, n_r = 0, n_vvv = 0, n_vvr = 0, n_vrr = 0, n_rrr = 0;
  double m_x = 0, m_y = 0, j_z = 0;  // added mass and added yaw inertia, non-dimensional
  double draft_m = 0;                // d of the non-dimensionalisation
  // Height above the baseline at which the hull side force acts (for the heel extension).
  double side_force_height_m = 0;
};

// The potential-flow hull model "dissel" (docs/dissel-hull.md): double-body panel
// solution precomputed at the rest waterline, Bernoulli pressure integrated over the
// instantaneous wetted surface, centreplane lifting surface with a Kutta wake, blocking-theory
// effect strip, and explicit viscous and wave resistance terms.
struct DisselHullOptions {
  bool lift = true;                // the centreplane vortex lattice (hull lift, Kutta wake)
  bool friction = true;            // ITTC-1957 skin friction in surge
  double form_factor = 0.0;        // k of (1 + k) on the friction line, declared, not fitted
  std::string wave_resistance = "none";  // "none" | "michell" (thin-ship table in Froude number)
  bool curvature_correction = true;      // the panel self-term correction (docs/panel-method.md)
  // The steady pressure integral of a first-order panel method carries a discretisation error
  // in its cross terms (docs/dissel-hull.md, table). When true, the integral's value over
  // the rest wetted surface is replaced by the exact steady force of the same unit solutions,
  // Kirchhoff's -Omega x P and -Omega x L - V x P with P, L = A nu; what the instantaneous
  // wetted surface adds (heel, heave, trim) is still the pressure integral.
  bool kirchhoff_anchor = true;
  // C_D of the cross-flow drag strips (forces/cross_flow.h); 0 switches them off. Carried into
  // ModelParameters::hull_cross_flow_drag, so that calibration can fit it.
  double cross_flow_drag = 0.0;
  // The fraction of the Kutta circulation the hull carries (a partial Kutta condition at the
  // stern, where the boundary layer is thick): the lift's share of the pressure times it, and
  // the Munk yaw moment of the flow without circulation times 1 - it. 1 is the full Kutta
  // condition, the lattice's lift. Carried into ModelParameters::hull_lift_fraction, so that
  // calibration can fit it. Needs `lift`.
  double lift_fraction = 1.0;
};

struct HullForceSpec {
  std::string model = "none";  // "none" | "mmg" | "dissel"
  MmgHullCoefficients mmg;
  DisselHullOptions dissel;
};

// MMG standard rudder and propeller-wake constants (Yasukawa & Yoshimura 2015).
struct MmgRudderConstants {
  double t_r = 0, a_h = 0, x_h_nd = 0;  // x_h_nd = x'_H (of Lpp, from midships, forward +)
  double f_alpha = 0;                   // lift gradient [1/rad]
  double epsilon = 1, kappa = 0.5;      // (1 - w_R)/(1 - w_P); u_R correction
  double l_r_nd = 0;                    // l'_R, effective longitudinal position for beta_R
  double gamma_r_minus = 0, gamma_r_plus = 0;
};

struct RudderModelSpec {
  // "blocking": the spec's rudder (A0' = A0 - A0e, [BK3]-[BK4], [10]-[12]);
  // "low_aspect_lift": the paper's empirical c_l = 5.7 alpha_deg pi/180;
  // "mmg": the MMG standard rudder model.
  RudderModel model = RudderModel::kBlocking;
  // Inflow to the rudder: "slipstream" (u_R = k_s u) or "actuator_disk" (momentum theory
  // from the propeller thrust loading).
  RudderInflow inflow = RudderInflow::kSlipstream;
  double actuator_disk_kappa = 0.5;  // share of the far-wake velocity increase at the rudder
  // "blocking" only: the normal force's slope. "flat_plate": the spec's N = q A0' sin(alpha)
  // ([10], slope 1 per rad); "aspect_ratio": N = q A0' C_N sin(alpha) with C_N the lift
  // slope of a wing of the blade's geometric aspect ratio (Helmbold's lifting-surface formula).
  NormalForceSlope normal_force_slope = NormalForceSlope::kFlatPlate;
  // "blocking" and "low_aspect_lift": the lateral inflow at the blade. "geometric": the
  // blade's own lateral velocity through the water (the spec's beta_R); "hull_flow": that
  // less the lateral velocity of the flow leaving the potential-flow hull's stern profile at
  // the blade's depth (Kutta: along the centreplane), times the lift fraction (the hull's
  // flow straightening, computed; needs forces.hull.model "dissel" with lift).
  RudderInflowAngle inflow_angle = RudderInflowAngle::kGeometric;
  // "blocking" and "low_aspect_lift": the hull's part in the rudder force, which neither the
  // potential-flow hull (its flow has no rudder in it) nor the blade computes, declared as
  // MMG measures it in captive tests with and without the rudder (MmgRudderConstants'
  // t_r, a_h, x_h_nd): the blade's surge force times (1 - t_R), and a side force a_H times
  // the blade's on the hull at x'_H of Lpp from midships, on the centreplane at the blade's
  // depth. All zero by default: the spec's rudder.
  struct HullInteraction {
    double t_r = 0, a_h = 0, x_h_nd = 0;
    bool declared() const { return t_r != 0.0 || a_h != 0.0; }
  } hull_interaction;
  MmgRudderConstants mmg;
};

struct PropulsionSpec {
  double wake_fraction = 0.0;      // w_P0, straight ahead
  double thrust_deduction = 0.0;   // t_P
  // The MMG standard wake model in drift: 1 - w_P = (1 - w_P0)(1 + (1 - exp(-C1 |b|))(C2 - 1)).
  double wake_c1 = 0.0, wake_c2_plus = 1.0, wake_c2_minus = 1.0;
  double propeller_x_nd = 0.0;     // x'_P for beta_P = beta - x'_P r'
};

struct RollDampingSpec {
  double linear_n_m_s = 0.0;       // K = -b1 p - b2 p |p|
  double quadratic_n_m_s2 = 0.0;
  // Adds to b1 a fraction of the critical roll damping, 2 zeta sqrt(C44 (Ixx + A44)), with C44
  // the rest hydrostatic stiffness (Delta g GM): the usual way to declare it from a decay test.
  double linear_damping_ratio = 0.0;
  // The turning roll moment [25], C_c1 = m R1 V dtheta*/dt; R1 is the roll lever arm [m]
  // (positive: the hydrodynamic side force acts below the centre of gravity).
  bool turning_roll_moment = false;
  double turning_roll_lever_m = 0.0;
};

struct HydrostaticsSpec {
  // "mesh": body-exact restoring from the clipped hull mesh on every step;
  // "linear": restoring from declared GM and waterplane area (ships without a hull mesh).
  HydrostaticsModel model = HydrostaticsModel::kMesh;
  double gm_transverse_m = 0.0, gm_longitudinal_m = 0.0, waterplane_area_m2 = 0.0;
};

struct AddedMassSpec {
  // Added mass at the centre of gravity, SI, in dissel's frame; zero entries mean none.
  // The hull model may supply its own (MMG: m_x, m_y, J_z); these add to it.
  double surge_kg = 0, sway_kg = 0, heave_kg = 0, roll_kg_m2 = 0, pitch_kg_m2 = 0, yaw_kg_m2 = 0;
};

// Linear heave and pitch damping as fractions of critical, 2 zeta sqrt(C (M + A)) at rest: a
// declared extra on top of the computed radiation damping (RadiationDampingSpec), for
// dissipation the model does not compute (docs/simulator.md, "Heave and pitch damping").
struct VerticalDampingSpec {
  double heave_damping_ratio = 0.0;
  double pitch_damping_ratio = 0.0;
};

// Wave-radiation damping of heave, roll and pitch (hydro/radiation_damping.h), computed from the
// hull mesh at each mode's natural frequency: "froude_krylov" (the Haskind relation with the
// Froude-Krylov exciting force) or "none". Default: "froude_krylov" for a ship with a hull mesh
// and body-exact hydrostatics, "none" for one without (docs/radiation-damping.md).
struct RadiationDampingSpec {
  RadiationDampingModel model = RadiationDampingModel::kFroudeKrylov;
};

struct ForcesSpec {
  HullForceSpec hull;
  RudderModelSpec rudder;
  PropulsionSpec propulsion;
  RollDampingSpec roll_damping;
  VerticalDampingSpec vertical_damping;
  RadiationDampingSpec radiation_damping;
  HydrostaticsSpec hydrostatics;
  AddedMassSpec added_mass;
};

struct Ship {
  std::string name;
  std::string source_file;  // the JSON file it came from
  std::vector<std::string> notes;  // the file's "notes", one string a line; written back
  Water water;
  Particulars particulars;
  HullSource hull_source;
  TriangleMesh hull;          // closed, outward, hull frame
  double mass_kg = 0.0;
  Eigen::Vector3d centre_of_gravity_m{0, 0, 0};  // (LCG from AP, TCG to port, KG above baseline)
  Eigen::Vector3d radii_of_gyration_m{0, 0, 0};  // roll, pitch, yaw, about the centre of gravity
  std::vector<Rudder> rudders;
  std::vector<Propeller> propellers;
  ModelConstants constants;
  ForcesSpec forces;
};

}  // namespace dissel
