#include "dissel/geometry/hydrostatics_results.h"
#include "dissel/core/units.h"

#include <cmath>
#include <numbers>

#include "dissel/core/error.h"
#include "dissel/io/text.h"

namespace dissel {
namespace {


nlohmann::json particulars(const Hydrostatics& h) {
  return {{"draft_m", h.condition.draft_m},
          {"heel_deg", h.condition.heel_rad / kDeg},
          {"trim_deg", h.condition.trim_rad / kDeg},
          {"draft_aft_m", h.draft_aft_m},
          {"draft_forward_m", h.draft_forward_m},
          {"volume_m3", h.volume_m3},
          {"displacement_t", h.displacement_kg / 1000.0},
          {"lcb_m", h.centre_of_buoyancy_m.x()},
          {"tcb_m", h.centre_of_buoyancy_m.y()},
          {"kb_m", h.centre_of_buoyancy_m.z()},
          {"wetted_area_m2", h.wetted_area_m2},
          {"waterplane_area_m2", h.waterplane_area_m2},
          {"lcf_m", h.centre_of_flotation_m.x()},
          {"tcf_m", h.centre_of_flotation_m.y()},
          {"bm_transverse_m", h.bm_transverse_m},
          {"bm_longitudinal_m", h.bm_longitudinal_m},
          {"km_transverse_m", h.km_transverse_m},
          {"km_longitudinal_m", h.km_longitudinal_m}};
}

double finite(double v, const std::string& source, const std::string& name, const std::string& what) {
  if (!std::isfinite(v)) throw InputError(source, name, what, format_number(v));
  return v;
}

}  // namespace

nlohmann::json hydrostatics_result(const Ship& ship, const HydrostaticsRequest& request, const ArgumentNames& names) {
  const double t = request.draft_m.value_or(ship.particulars.draft_m);
  if (!(std::isfinite(t) && t > 0.0))
    throw InputError(names.source, names.draft, "a positive draft above the baseline in m", format_number(t));
  const double heel = finite(request.heel_deg, names.source, names.heel, "a finite heel in degrees");
  const double trim = finite(request.trim_deg, names.source, names.trim, "a finite trim in degrees");
  const double kg_m = finite(request.kg_m.value_or(ship.centre_of_gravity_m.z()), names.source, names.kg,
                             "a finite KG above the baseline in m");
  const Hydrostatics h = compute_hydrostatics(ship.hull, ship.water, {t, heel * kDeg, trim * kDeg, 0.5 * ship.particulars.length_pp_m},
                                              ship.particulars.length_pp_m);
  nlohmann::json j = particulars(h);
  j["ship"] = ship.name;
  j["kg_m"] = kg_m;
  j["gm_transverse_m"] = h.km_transverse_m - kg_m;
  j["gm_m"] = h.km_transverse_m - kg_m;  // the transverse GM, under its usual name
  j["gm_longitudinal_m"] = h.km_longitudinal_m - kg_m;
  j["density_kg_m3"] = ship.water.density_kg_m3;
  return j;
}

nlohmann::json equilibrium_result(const Ship& ship) {
  const Equilibrium eq = solve_equilibrium(ship.hull, ship.water, ship.mass_kg, ship.centre_of_gravity_m,
                                           0.5 * ship.particulars.length_pp_m, ship.particulars.length_pp_m,
                                           ship.source_file);
  nlohmann::json j = particulars(eq.hydrostatics);
  j["ship"] = ship.name;
  j["converged"] = eq.summary.converged;
  j["iterations"] = eq.summary.iterations;
  j["message"] = eq.summary.message;
  j["sinkage_draft_m"] = eq.sinkage_draft_m;
  j["mass_t"] = ship.mass_kg / 1000.0;
  j["lcg_m"] = ship.centre_of_gravity_m.x();
  j["tcg_m"] = ship.centre_of_gravity_m.y();
  j["kg_m"] = ship.centre_of_gravity_m.z();
  j["gm_transverse_m"] = eq.gm_transverse_m;
  j["gm_m"] = eq.gm_transverse_m;
  j["gm_longitudinal_m"] = eq.gm_longitudinal_m;
  return j;
}

nlohmann::json gz_result(const Ship& ship, const GzRequest& request, const ArgumentNames& names) {
  if (request.heel_deg.empty())
    throw InputError(names.source, names.angles, "at least one heel angle in degrees", "none");
  std::vector<double> heels;
  for (const double a : request.heel_deg) heels.push_back(finite(a, names.source, names.angles, "finite heel angles in degrees") * kDeg);
  double mass = ship.mass_kg;
  if (request.displacement_t) {
    if (!(std::isfinite(*request.displacement_t) && *request.displacement_t > 0.0))
      throw InputError(names.source, names.displacement, "a positive displacement in tonnes",
                       format_number(*request.displacement_t));
    mass = *request.displacement_t * 1000.0;
  }
  Eigen::Vector3d cog = ship.centre_of_gravity_m;
  if (request.kg_m) cog.z() = finite(*request.kg_m, names.source, names.kg, "a finite KG above the baseline in m");
  if (request.lcg_m) cog.x() = finite(*request.lcg_m, names.source, names.lcg, "a finite LCG forward of the AP in m");
  const std::vector<GzPoint> curve =
      gz_curve(ship.hull, ship.water, mass, cog, 0.5 * ship.particulars.length_pp_m, heels, ship.source_file);
  nlohmann::json points = nlohmann::json::array();
  for (const GzPoint& p : curve)
    points.push_back({{"heel_deg", p.heel_rad / kDeg}, {"gz_m", p.gz_m}, {"draft_m", p.draft_m},
                      {"trim_deg", p.trim_rad / kDeg}, {"converged", p.converged}});
  return {{"ship", ship.name}, {"displacement_t", mass / 1000.0}, {"kg_m", cog.z()}, {"lcg_m", cog.x()}, {"points", points}};
}

}  // namespace dissel
