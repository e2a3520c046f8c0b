// Hydrostatics of a hull mesh from its exact submerged part: particulars at any draft,
// heel and trim; the free-floating equilibrium for a given mass and centre of gravity;
// and the GZ curve at constant displacement with the hull free to sink and trim.
// Results are in the hull frame (x from AP, y to port, z above the baseline) unless named
// otherwise; angles in radians.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dissel/core/ship.h"
#include "dissel/geometry/submerged.h"

namespace dissel {

struct HydrostaticCondition {
  double draft_m = 0.0;  // at x_ref (midships), above the baseline, measured in the hull frame
  double heel_rad = 0.0;  // positive: starboard down
  double trim_rad = 0.0;  // positive: bow down
  double x_ref_m = 0.0;   // longitudinal position where the draft is taken
};

struct Hydrostatics {
  HydrostaticCondition condition;
  double volume_m3 = 0.0;
  double displacement_kg = 0.0;
  Eigen::Vector3d centre_of_buoyancy_m = Eigen::Vector3d::Zero();  // hull frame (LCB, TCB, KB)
  double wetted_area_m2 = 0.0;
  double waterplane_area_m2 = 0.0;
  // Centre of flotation: the waterplane centroid, hull frame (on the waterplane).
  Eigen::Vector3d centre_of_flotation_m = Eigen::Vector3d::Zero();
  // Waterplane second moments about the centre of flotation, about the axes of the
  // inclined waterplane: transverse (roll) and longitudinal (pitch).
  double waterplane_inertia_transverse_m4 = 0.0;
  double waterplane_inertia_longitudinal_m4 = 0.0;
  double bm_transverse_m = 0.0;
  double bm_longitudinal_m = 0.0;
  double km_transverse_m = 0.0;  // KB + BM, above the baseline
  double km_longitudinal_m = 0.0;
  double draft_aft_m = 0.0;      // at the AP (x = 0) and the FP (x = Lpp)
  double draft_forward_m = 0.0;
};

// Hydrostatics of `mesh` at the condition (water density from `water`). `length_pp_m`
// places the forward perpendicular for draft_forward_m.
Hydrostatics compute_hydrostatics(const TriangleMesh& mesh, const Water& water,
                                  const HydrostaticCondition& condition, double length_pp_m);

// The level draft (no heel, no trim) at which the hull displaces `volume_m3`; throws
// InputError if the hull cannot displace that much.
double draft_for_volume(const TriangleMesh& mesh, double volume_m3, double x_ref_m,
                        const std::string& source);

struct SolverSummary {
  bool converged = false;
  int iterations = 0;
  std::string message;  // why it stopped
};

struct Equilibrium {
  SolverSummary summary;
  double sinkage_draft_m = 0.0;  // draft at x_ref
  double heel_rad = 0.0;
  double trim_rad = 0.0;
  Hydrostatics hydrostatics;       // at the equilibrium
  double gm_transverse_m = 0.0;    // KM - KG, upright-equivalent (from the inclined waterplane)
  double gm_longitudinal_m = 0.0;
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();  // volume [m3], lever x, lever y [m]
};

// Free-floating equilibrium of a body of `mass_kg` with centre of gravity `cog_hull_m`:
// Newton's method with exact derivatives (the integrals are evaluated on ceres::Jet).
Equilibrium solve_equilibrium(const TriangleMesh& mesh, const Water& water, double mass_kg,
                              const Eigen::Vector3d& cog_hull_m, double x_ref_m,
                              double length_pp_m, const std::string& source);

struct GzPoint {
  double heel_rad = 0.0;
  double gz_m = 0.0;  // righting lever, positive when it rights the ship
  double draft_m = 0.0;
  double trim_rad = 0.0;
  bool converged = false;
};

// GZ at constant displacement, free to sink and trim, at each heel angle.
std::vector<GzPoint> gz_curve(const TriangleMesh& mesh, const Water& water, double mass_kg,
                              const Eigen::Vector3d& cog_hull_m, double x_ref_m,
                              const std::vector<double>& heel_rad, const std::string& source);

}  // namespace dissel
