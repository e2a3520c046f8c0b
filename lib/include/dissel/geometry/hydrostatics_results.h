// The hydrostatic particulars, the free-floating equilibrium and the GZ curve of a ship as the
// program prints them with --json (`dissel hydrostatics | equilibrium | gz`) and the Python
// module returns them (docs/python.md): one place that computes them from a ship and builds
// the result, so that the two agree to the last digit. SI units, angles in degrees,
// displacements in tonnes, as every key's suffix says.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dissel/core/ship.h"
#include "dissel/geometry/hydrostatics.h"

namespace dissel {

// At the draft at midships (default: the ship's draft), heel and trim in degrees; GM from
// `kg_m` (default: the ship's KG). `source` and the names in `where` label a bad argument in
// the InputError (non-finite or non-positive draft, non-finite angles or KG).
struct HydrostaticsRequest {
  std::optional<double> draft_m;
  double heel_deg = 0.0, trim_deg = 0.0;
  std::optional<double> kg_m;
};
struct ArgumentNames {
  std::string source = "command line";
  std::string draft = "--draft-m", heel = "--heel-deg", trim = "--trim-deg", kg = "--kg-m";
  std::string displacement = "--displacement-t", lcg = "--lcg-m", angles = "--angles-deg";
};
nlohmann::json hydrostatics_result(const Ship& ship, const HydrostaticsRequest& request,
                                   const ArgumentNames& names = {});

// The free-floating equilibrium at the ship's mass and centre of gravity; "converged" says
// whether Newton met its tolerance (the program exits 3 when it did not).
nlohmann::json equilibrium_result(const Ship& ship);

// The GZ curve at constant displacement (default: the ship's mass), free to sink and trim, at
// the heel angles in degrees; KG and LCG default to the ship's. Each point carries its own
// "converged".
struct GzRequest {
  std::vector<double> heel_deg;
  std::optional<double> displacement_t, kg_m, lcg_m;
};
nlohmann::json gz_result(const Ship& ship, const GzRequest& request, const ArgumentNames& names = {});

}  // namespace dissel
