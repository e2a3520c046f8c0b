// The immutable description of a ship, in SI units, as read from a ship JSON file
// (docs/ship-file.md). Everything is expressed in the hull frame: x forward from the aft
// perpendicular, y to port, z up from the baseline. The hull mesh is built once when the
// ship is loaded.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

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
  enum class Kind { kStl, kOffsets, kWigley } kind = Kind::kStl;
  std::string path;          // absolute path of the STL or offsets file (resolved at parse)
  int girth_points = 25;     // offsets: points per half-section after resampling
  // Wigley generator inputs.
  double wigley_length_m = 0, wigley_beam_m = 0, wigley_draft_m = 0, wigley_depth_m = 0;
  int wigley_stations = 41, wigley_waterlines = 17;
};

struct Ship {
  std::string name;
  std::string source_file;  // the JSON file it came from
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
};

}  // namespace dissel
