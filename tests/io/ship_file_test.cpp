#include "dissel/io/ship_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <string>

#include "dissel/core/error.h"
#include "dissel/geometry/mesh.h"

namespace dissel {
namespace {

using Json = nlohmann::json;

const std::filesystem::path kShips = std::filesystem::path(DISSEL_SOURCE_DIR) / "data" / "ships";
const std::filesystem::path kOffsets =
    std::filesystem::path(DISSEL_SOURCE_DIR) / "data" / "hulls" / "dtmb5415_offsets.csv";

// A ship that uses every part of the schema: two rudders, two propellers (a constant K_T
// and an open-water curve), the offsets hull of 5415, model constants.
Json full_ship() {
  return Json::parse(R"({
    "name": "5514 test",
    "water": {"density_kg_m3": 1025.0, "kinematic_viscosity_m2_s": 1.19e-6, "gravity_m_s2": 9.80665},
    "hull": {"offsets": "../hulls/dtmb5415_offsets.csv", "girth_points": 17},
    "particulars": {"length_pp_m": 142.0, "beam_m": 19.06, "draft_m": 6.15, "depth_m": 12.47},
    "mass": {"displacement_t": 8636.0},
    "centre_of_gravity": {"lcg_m": 70.074, "tcg_m": 0.0, "kg_m": 7.55},
    "radii_of_gyration": {"roll_of_beam": 0.37, "pitch_m": 35.5, "yaw_of_lpp": 0.25},
    "rudders": [
      {"name": "port", "area_m2": 7.1, "position_m": [3.1, 3.65, 3.2], "span_m": 4.1,
       "root_chord_m": 2.0, "tip_chord_m": 1.46, "max_angle_deg": 35, "max_rate_deg_s": 9.0},
      {"name": "starboard", "area_m2": 7.1, "position_m": [3.1, -3.65, 3.2], "span_m": 4.1,
       "root_chord_m": 2.0, "tip_chord_m": 1.46, "max_angle_deg": 35, "max_rate_deg_s": 9.0}
    ],
    "propellers": [
      {"name": "port", "diameter_m": 6.15, "position_m": [7.0, 3.65, 2.9],
       "thrust_coefficient": 0.21},
      {"name": "starboard", "diameter_m": 6.15, "position_m": [7.0, -3.65, 2.9],
       "open_water": {"advance_ratio": [0.0, 0.4, 0.8, 1.0],
                      "thrust_coefficient": [0.42, 0.31, 0.16, 0.07],
                      "torque_coefficient": [0.072, 0.058, 0.037, 0.023]}}
    ],
    "model_constants": {"hull_blocking": {"c": [0.12, -0.03]},
                        "rudder_blocking": {"c": [0.5]},
                        "slipstream_factor": 1.45}
  })");
}

// A "forces" section with every key: MMG hull and rudder (the KVLCC2 values of Yasukawa &
// Yoshimura 2015, some changed so that no two are equal), linear hydrostatics.
Json full_forces() {
  return Json::parse(R"({
    "hull": {"model": "mmg", "mmg": {
      "r0": 0.022, "x_vv": -0.04, "x_vr": 0.002, "x_rr": 0.011, "x_vvvv": 0.771,
      "y_v": -0.315, "y_r": 0.083, "y_vvv": -1.607, "y_vvr": 0.379, "y_vrr": -0.391, "y_rrr": 0.008,
      "n_v": -0.137, "n_r": -0.049, "n_vvv": -0.03, "n_vvr": -0.294, "n_vrr": 0.055, "n_rrr": -0.013,
      "m_x": 0.0221, "m_y": 0.223, "j_z": 0.011, "draft_m": 0.46, "side_force_height_m": 0.23}},
    "rudder": {"model": "mmg", "mmg": {
      "t_r": 0.387, "a_h": 0.312, "x_h_nd": -0.464, "f_alpha": 2.747, "epsilon": 1.09,
      "kappa": 0.5, "l_r_nd": -0.71, "gamma_r_minus": 0.395, "gamma_r_plus": 0.64}},
    "propulsion": {"wake_fraction": 0.4, "thrust_deduction": 0.22, "wake_c1": 2.0,
                   "wake_c2_plus": 1.6, "wake_c2_minus": 1.1, "propeller_x_nd": -0.48},
    "roll_damping": {"linear_n_m_s": 368.0, "quadratic_n_m_s2": 12.5, "linear_damping_ratio": 0.05,
                     "turning_roll_moment": true, "turning_roll_lever_m": -0.05},
    "vertical_damping": {"heave_damping_ratio": 0.25, "pitch_damping_ratio": 0.35},
    "radiation_damping": {"model": "none"},
    "hydrostatics": {"model": "linear", "gm_transverse_m": 0.125, "gm_longitudinal_m": 10.0,
                     "waterplane_area_m2": 8.0},
    "added_mass": {"surge_kg": 1.5, "sway_kg": 2.5, "heave_kg": 3.5, "roll_kg_m2": 4.5,
                   "pitch_kg_m2": 5.5, "yaw_kg_m2": 6.5}
  })");
}

Json full_ship_with_forces() {
  Json j = full_ship();
  j["forces"] = full_forces();
  return j;
}

Ship parse(const Json& j, bool build_hull = false) {
  return parse_ship_text(j.dump(2), "ship.json", kShips, {build_hull});
}

// Field by field, defined with the writing tests below.
void expect_same_ship(const Ship& a, const Ship& b);

InputError error_of(const std::string& text) {
  try {
    parse_ship_text(text, "ship.json", kShips, {false});
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for " << text;
  return InputError("", "", "", "");
}

TEST(ShipFile, ReadsEveryPartOfTheSchemaInSi) {
  const Ship s = parse(full_ship());
  EXPECT_EQ(s.name, "5514 test");
  EXPECT_EQ(s.source_file, "ship.json");
  EXPECT_EQ(s.water.density_kg_m3, 1025.0);
  EXPECT_EQ(s.water.kinematic_viscosity_m2_s, 1.19e-6);
  EXPECT_EQ(s.water.gravity_m_s2, 9.80665);
  EXPECT_EQ(s.hull_source.kind, HullSource::Kind::kOffsets);
  EXPECT_EQ(std::filesystem::path(s.hull_source.path), kOffsets.lexically_normal());
  EXPECT_EQ(s.hull_source.girth_points, 17);
  EXPECT_EQ(s.particulars.length_pp_m, 142.0);
  EXPECT_EQ(s.particulars.depth_m, 12.47);
  EXPECT_EQ(s.mass_kg, 8636.0e3);
  EXPECT_EQ(s.centre_of_gravity_m, Eigen::Vector3d(70.074, 0.0, 7.55));
  EXPECT_DOUBLE_EQ(s.radii_of_gyration_m.x(), 0.37 * 19.06);
  EXPECT_EQ(s.radii_of_gyration_m.y(), 35.5);
  EXPECT_DOUBLE_EQ(s.radii_of_gyration_m.z(), 0.25 * 142.0);
  ASSERT_EQ(s.rudders.size(), 2u);
  EXPECT_EQ(s.rudders[1].name, "starboard");
  EXPECT_EQ(s.rudders[1].position_m, Eigen::Vector3d(3.1, -3.65, 3.2));
  EXPECT_DOUBLE_EQ(s.rudders[0].max_angle_rad, 35.0 * std::numbers::pi / 180.0);
  EXPECT_DOUBLE_EQ(s.rudders[0].max_rate_rad_s, 9.0 * std::numbers::pi / 180.0);
  EXPECT_EQ(s.rudders[0].tip_chord_m, 1.46);
  ASSERT_EQ(s.propellers.size(), 2u);
  EXPECT_EQ(s.propellers[0].thrust_coefficient, 0.21);
  EXPECT_FALSE(s.propellers[0].open_water);
  ASSERT_TRUE(s.propellers[1].open_water);
  EXPECT_FALSE(s.propellers[1].thrust_coefficient);
  EXPECT_EQ(s.propellers[1].open_water->advance_ratio, (std::vector<double>{0.0, 0.4, 0.8, 1.0}));
  EXPECT_EQ(s.propellers[1].open_water->torque_coefficient.size(), 4u);
  EXPECT_EQ(s.constants.hull_blocking.c, (std::vector<double>{0.12, -0.03}));
  EXPECT_EQ(s.constants.rudder_blocking.c, (std::vector<double>{0.5}));
  EXPECT_EQ(s.constants.slipstream_factor, 1.45);
  EXPECT_TRUE(s.hull.triangles.empty());  // build_hull = false
}

TEST(ShipFile, OptionalSectionsTakeTheirDefaults) {
  Json j = full_ship();
  j.erase("water");
  j.erase("rudders");
  j.erase("propellers");
  j.erase("model_constants");
  j["hull"].erase("girth_points");
  const Ship s = parse(j);
  const Water sea;
  EXPECT_EQ(s.water.density_kg_m3, sea.density_kg_m3);
  EXPECT_EQ(s.water.kinematic_viscosity_m2_s, sea.kinematic_viscosity_m2_s);
  EXPECT_TRUE(s.rudders.empty());
  EXPECT_TRUE(s.propellers.empty());
  EXPECT_EQ(s.constants.slipstream_factor, ModelConstants{}.slipstream_factor);
  EXPECT_EQ(s.hull_source.girth_points, HullSource{}.girth_points);
  EXPECT_TRUE(s.notes.empty());
  // No "forces": the struct defaults, a ship with a hull mesh.
  const ForcesSpec none;
  EXPECT_EQ(s.forces.hull.model, "none");
  EXPECT_EQ(s.forces.rudder.model, none.rudder.model);
  EXPECT_EQ(s.forces.rudder.inflow, none.rudder.inflow);
  EXPECT_EQ(s.forces.rudder.actuator_disk_kappa, none.rudder.actuator_disk_kappa);
  EXPECT_EQ(s.forces.propulsion.wake_c2_plus, none.propulsion.wake_c2_plus);
  EXPECT_EQ(s.forces.hydrostatics.model, HydrostaticsModel::kMesh);
  EXPECT_EQ(s.forces.radiation_damping.model, RadiationDampingModel::kFroudeKrylov);  // computed from the mesh
  EXPECT_FALSE(s.forces.roll_damping.turning_roll_moment);
}

TEST(ShipFile, ForcesSubObjectsAndKeysAreOptional) {
  Json j = full_ship();
  j["forces"] = Json::object();
  EXPECT_EQ(parse(j).forces.rudder.model, RudderModel::kBlocking);
  j["forces"] = {{"rudder", {{"inflow", "actuator_disk"}}},
                 {"propulsion", {{"wake_fraction", 0.25}}},
                 {"roll_damping", Json::object()},
                 {"hydrostatics", {{"model", "mesh"}}},
                 {"added_mass", {{"yaw_kg_m2", 7.0}}}};
  const Ship s = parse(j);
  EXPECT_EQ(s.forces.rudder.model, RudderModel::kBlocking);
  EXPECT_EQ(s.forces.rudder.inflow, RudderInflow::kActuatorDisk);
  EXPECT_EQ(s.forces.rudder.actuator_disk_kappa, RudderModelSpec{}.actuator_disk_kappa);
  EXPECT_EQ(s.forces.propulsion.wake_fraction, 0.25);
  EXPECT_EQ(s.forces.propulsion.thrust_deduction, 0.0);
  EXPECT_EQ(s.forces.propulsion.wake_c2_minus, 1.0);
  EXPECT_EQ(s.forces.added_mass.yaw_kg_m2, 7.0);
  EXPECT_EQ(s.forces.added_mass.surge_kg, 0.0);
  EXPECT_EQ(s.forces.hydrostatics.model, HydrostaticsModel::kMesh);
  EXPECT_EQ(s.hull_source.kind, HullSource::Kind::kOffsets);

  j["forces"] = {
      {"rudder",
       {{"model", "low_aspect_lift"}, {"inflow", "actuator_disk"}, {"actuator_disk_kappa", 1.0}}}};
  const Ship lift = parse(j);
  EXPECT_EQ(lift.forces.rudder.model, RudderModel::kLowAspectLift);
  EXPECT_EQ(lift.forces.rudder.actuator_disk_kappa, 1.0);
}

TEST(ShipFile, ReadsAFullForcesSection) {
  const Ship s = parse(full_ship_with_forces());
  const ForcesSpec& f = s.forces;
  EXPECT_EQ(f.hull.model, "mmg");
  EXPECT_EQ(f.hull.mmg.r0, 0.022);
  EXPECT_EQ(f.hull.mmg.x_vvvv, 0.771);
  EXPECT_EQ(f.hull.mmg.y_vvv, -1.607);
  EXPECT_EQ(f.hull.mmg.y_rrr, 0.008);
  EXPECT_EQ(f.hull.mmg.n_vvr, -0.294);
  EXPECT_EQ(f.hull.mmg.n_rrr, -0.013);
  EXPECT_EQ(f.hull.mmg.m_x, 0.0221);
  EXPECT_EQ(f.hull.mmg.m_y, 0.223);
  EXPECT_EQ(f.hull.mmg.j_z, 0.011);
  EXPECT_EQ(f.hull.mmg.draft_m, 0.46);
  EXPECT_EQ(f.hull.mmg.side_force_height_m, 0.23);
  EXPECT_EQ(f.rudder.model, RudderModel::kMmg);
  EXPECT_EQ(f.rudder.mmg.t_r, 0.387);
  EXPECT_EQ(f.rudder.mmg.a_h, 0.312);
  EXPECT_EQ(f.rudder.mmg.x_h_nd, -0.464);
  EXPECT_EQ(f.rudder.mmg.f_alpha, 2.747);
  EXPECT_EQ(f.rudder.mmg.epsilon, 1.09);
  EXPECT_EQ(f.rudder.mmg.kappa, 0.5);
  EXPECT_EQ(f.rudder.mmg.l_r_nd, -0.71);
  EXPECT_EQ(f.rudder.mmg.gamma_r_minus, 0.395);
  EXPECT_EQ(f.rudder.mmg.gamma_r_plus, 0.64);
  EXPECT_EQ(f.propulsion.wake_fraction, 0.4);
  EXPECT_EQ(f.propulsion.thrust_deduction, 0.22);
  EXPECT_EQ(f.propulsion.wake_c1, 2.0);
  EXPECT_EQ(f.propulsion.wake_c2_plus, 1.6);
  EXPECT_EQ(f.propulsion.wake_c2_minus, 1.1);
  EXPECT_EQ(f.propulsion.propeller_x_nd, -0.48);
  EXPECT_EQ(f.roll_damping.linear_n_m_s, 368.0);
  EXPECT_EQ(f.roll_damping.quadratic_n_m_s2, 12.5);
  EXPECT_TRUE(f.roll_damping.turning_roll_moment);
  EXPECT_EQ(f.roll_damping.turning_roll_lever_m, -0.05);
  EXPECT_EQ(f.hydrostatics.model, HydrostaticsModel::kLinear);
  EXPECT_EQ(f.hydrostatics.gm_transverse_m, 0.125);
  EXPECT_EQ(f.hydrostatics.gm_longitudinal_m, 10.0);
  EXPECT_EQ(f.hydrostatics.waterplane_area_m2, 8.0);
  EXPECT_EQ(f.added_mass.surge_kg, 1.5);
  EXPECT_EQ(f.added_mass.sway_kg, 2.5);
  EXPECT_EQ(f.added_mass.heave_kg, 3.5);
  EXPECT_EQ(f.added_mass.roll_kg_m2, 4.5);
  EXPECT_EQ(f.added_mass.pitch_kg_m2, 5.5);
  EXPECT_EQ(f.added_mass.yaw_kg_m2, 6.5);
  // A hull may still be given with linear hydrostatics.
  EXPECT_EQ(s.hull_source.kind, HullSource::Kind::kOffsets);
}

TEST(ShipFile, HullMayBeAbsentOnlyWithLinearHydrostatics) {
  Json j = full_ship_with_forces();
  j.erase("hull");
  const Ship s = parse(j, true);
  EXPECT_EQ(s.hull_source.kind, HullSource::Kind::kNone);
  EXPECT_TRUE(s.hull_source.path.empty());
  EXPECT_TRUE(s.hull.triangles.empty());
  EXPECT_TRUE(s.hull.vertices.empty());

  j["forces"]["hydrostatics"] = {{"model", "mesh"}};
  const InputError e = error_of(j.dump());
  EXPECT_STREQ(e.what(),
               "ship.json: /hull: expected a hull (stl, offsets or wigley), which body-exact "
               "hydrostatics needs, found none (set forces.hydrostatics.model to \"linear\" for "
               "a ship without a hull mesh)");
  j["forces"].erase("hydrostatics");
  EXPECT_EQ(error_of(j.dump()).location(), "/hull");
  j.erase("forces");
  EXPECT_EQ(error_of(j.dump()).location(), "/hull");
}

TEST(ShipFile, KeepsTheNotes) {
  Json j = full_ship();
  j["notes"] = "one line";
  EXPECT_EQ(parse(j).notes, (std::vector<std::string>{"one line"}));
  j["notes"] = {"first", "", "third"};
  EXPECT_EQ(parse(j).notes, (std::vector<std::string>{"first", "", "third"}));
}

TEST(ShipFile, LoadsTheKvlcc2ShipFileWithoutAHull) {
  const std::string path = (kShips / "kvlcc2-l7.json").string();
  const Ship s = load_ship(path);
  EXPECT_EQ(s.hull_source.kind, HullSource::Kind::kNone);
  EXPECT_TRUE(s.hull.triangles.empty());
  EXPECT_EQ(s.forces.radiation_damping.model, RadiationDampingModel::kNone);  // no mesh to compute it from
  EXPECT_EQ(s.water.density_kg_m3, 999.1);
  EXPECT_EQ(s.particulars.length_pp_m, 7.0);
  EXPECT_EQ(s.particulars.draft_m, 0.46);
  EXPECT_EQ(s.mass_kg, 3267.06);
  EXPECT_DOUBLE_EQ(s.radii_of_gyration_m.x(), 0.4 * 1.27);
  EXPECT_DOUBLE_EQ(s.radii_of_gyration_m.z(), 0.25 * 7.0);
  EXPECT_EQ(s.notes.size(), 8u);
  ASSERT_EQ(s.rudders.size(), 1u);
  ASSERT_EQ(s.propellers.size(), 1u);
  ASSERT_TRUE(s.propellers[0].open_water);
  EXPECT_EQ(s.propellers[0].open_water->advance_ratio.size(), 25u);
  const ForcesSpec& f = s.forces;
  EXPECT_EQ(f.hull.model, "mmg");
  EXPECT_EQ(f.hull.mmg.r0, 0.022);
  EXPECT_EQ(f.hull.mmg.x_vvvv, 0.771);
  EXPECT_EQ(f.hull.mmg.y_v, -0.315);
  EXPECT_EQ(f.hull.mmg.y_vvv, -1.607);
  EXPECT_EQ(f.hull.mmg.n_r, -0.049);
  EXPECT_EQ(f.hull.mmg.n_vvr, -0.294);
  EXPECT_EQ(f.hull.mmg.m_y, 0.223);
  EXPECT_EQ(f.hull.mmg.j_z, 0.011);
  EXPECT_EQ(f.hull.mmg.draft_m, 0.46);
  EXPECT_EQ(f.hull.mmg.side_force_height_m, 0.23);
  EXPECT_EQ(f.rudder.model, RudderModel::kMmg);
  EXPECT_EQ(f.rudder.mmg.t_r, 0.387);
  EXPECT_EQ(f.rudder.mmg.f_alpha, 2.747);
  EXPECT_EQ(f.rudder.mmg.epsilon, 1.09);
  EXPECT_EQ(f.rudder.mmg.l_r_nd, -0.71);
  EXPECT_EQ(f.rudder.mmg.gamma_r_minus, 0.395);
  EXPECT_EQ(f.rudder.mmg.gamma_r_plus, 0.64);
  EXPECT_EQ(f.propulsion.wake_fraction, 0.4);
  EXPECT_EQ(f.propulsion.thrust_deduction, 0.22);
  EXPECT_EQ(f.propulsion.wake_c1, 2.0);
  EXPECT_EQ(f.propulsion.wake_c2_plus, 1.6);
  EXPECT_EQ(f.propulsion.wake_c2_minus, 1.1);
  EXPECT_EQ(f.propulsion.propeller_x_nd, -0.48);
  EXPECT_EQ(f.roll_damping.linear_n_m_s, 368.0);
  EXPECT_EQ(f.roll_damping.quadratic_n_m_s2, 0.0);
  EXPECT_FALSE(f.roll_damping.turning_roll_moment);
  EXPECT_EQ(f.hydrostatics.model, HydrostaticsModel::kLinear);
  EXPECT_EQ(f.hydrostatics.gm_transverse_m, 0.125);
  EXPECT_EQ(f.hydrostatics.gm_longitudinal_m, 10.0);
  EXPECT_EQ(f.hydrostatics.waterplane_area_m2, 8.0);
  EXPECT_EQ(f.added_mass.sway_kg, 0.0);

  // Written without a "hull" and read back the same.
  const std::string written = ship_to_json(s, kShips);
  EXPECT_FALSE(Json::parse(written).contains("hull"));
  expect_same_ship(s, parse_ship_text(written, "k.json", kShips, {false}));
}

TEST(ShipFile, LoadsThe5514ShipFileWithDefaultForces) {
  const Ship s = load_ship((kShips / "5514.json").string());
  EXPECT_EQ(s.hull_source.kind, HullSource::Kind::kOffsets);
  EXPECT_GT(s.hull.triangles.size(), 1000u);
  EXPECT_EQ(s.forces.hull.model, "dissel");
  EXPECT_GT(s.forces.hull.dissel.cross_flow_drag, 0.0);
  EXPECT_EQ(s.forces.hydrostatics.model, HydrostaticsModel::kMesh);
  EXPECT_FALSE(s.notes.empty());  // the decisions behind the file travel with it
}

TEST(ShipFile, The5514CalibratedShipDiffersOnlyInTheFittedConstants) {
  // data/ships/5514-calibrated.json is dissel calibrate calibration/5514.json's ship: the
  // same ship as 5514.json (mass, hull, rudders, propellers, damping) with the fitted
  // slipstream factor, cross-flow drag, lift fraction and hull blocking constant.
  const Ship a = load_ship((kShips / "5514.json").string());
  const Ship b = load_ship((kShips / "5514-calibrated.json").string());
  EXPECT_NE(a.constants.slipstream_factor, b.constants.slipstream_factor);
  EXPECT_NE(a.forces.hull.dissel.cross_flow_drag, b.forces.hull.dissel.cross_flow_drag);
  EXPECT_NE(a.forces.hull.dissel.lift_fraction, b.forces.hull.dissel.lift_fraction);
  nlohmann::ordered_json ja = nlohmann::ordered_json::parse(ship_to_json(a, kShips));
  nlohmann::ordered_json jb = nlohmann::ordered_json::parse(ship_to_json(b, kShips));
  for (auto* j : {&ja, &jb}) {
    j->erase("notes");
    j->erase("model_constants");
    (*j)["forces"]["hull"]["dissel"].erase("cross_flow_drag");
    (*j)["forces"]["hull"]["dissel"].erase("lift_fraction");
  }
  EXPECT_EQ(ja.dump(), jb.dump());
}

TEST(ShipFile, TheDisselHullsLiftFractionIsReadAndWritten) {
  // Default 1 (the full Kutta condition); written with the lift, left out without it (a ship
  // without lift has no fraction to read back).
  Json j = full_ship();
  j["forces"] = {{"hull", {{"model", "dissel"}, {"dissel", {{"lift_fraction", 0.85}}}}}};
  const Ship s = parse(j);
  EXPECT_EQ(s.forces.hull.dissel.lift_fraction, 0.85);
  const Json out = Json::parse(ship_to_json(s));
  EXPECT_EQ(out["forces"]["hull"]["dissel"]["lift_fraction"], 0.85);
  expect_same_ship(s, parse_ship_text(ship_to_json(s), "again.json", "/", {false}));
  j["forces"]["hull"]["dissel"] = {{"lift", false}};
  const Ship plain = parse(j);
  EXPECT_EQ(plain.forces.hull.dissel.lift_fraction, 1.0);
  EXPECT_FALSE(Json::parse(ship_to_json(plain))["forces"]["hull"]["dissel"].contains("lift_fraction"));
  expect_same_ship(plain, parse_ship_text(ship_to_json(plain), "again.json", "/", {false}));
}

TEST(ShipFile, BuildsTheOffsetsHull) {
  const Ship s = parse(full_ship(), true);
  EXPECT_GT(signed_volume(s.hull), 20000.0);
  EXPECT_EQ(bounding_box(s.hull).max.x(), 151.7);
}

TEST(ShipFile, BuildsAnStlHull) {
  const std::string stl = std::string(DISSEL_SHARED_DATA_DIR) + "/hulls/dtmb5415.stl";
  if (!std::filesystem::exists(stl)) GTEST_SKIP() << "reference hull not found at " << stl;
  Json j = full_ship();
  j["hull"] = {{"stl", stl}};
  const Ship s = parse(j, true);
  EXPECT_EQ(s.hull_source.kind, HullSource::Kind::kStl);
  EXPECT_EQ(s.hull.triangles.size(), 3436u);
}

TEST(ShipFile, LoadsTheWigleyShipFile) {
  const std::string path = (kShips / "wigley.json").string();
  const Ship s = load_ship(path);
  EXPECT_EQ(s.source_file, path);
  EXPECT_EQ(s.hull_source.kind, HullSource::Kind::kWigley);
  const double L = 100.0, B = 10.0, T = 6.25, D = 10.0;
  // Floating at its design draft: m = rho (4/9) L B T.
  EXPECT_DOUBLE_EQ(s.mass_kg, s.water.density_kg_m3 * 4.0 / 9.0 * L * B * T);
  EXPECT_DOUBLE_EQ(s.radii_of_gyration_m.x(), 0.35 * B);
  EXPECT_DOUBLE_EQ(s.radii_of_gyration_m.y(), 0.25 * L);
  EXPECT_DOUBLE_EQ(s.radii_of_gyration_m.z(), 0.25 * L);
  const double exact = 4.0 / 9.0 * L * B * T + 2.0 / 3.0 * L * B * (D - T);
  EXPECT_NEAR(signed_volume(s.hull), exact, 1.2e-3 * exact);
  ASSERT_EQ(s.rudders.size(), 1u);
  EXPECT_EQ(s.particulars.draft_m, T);
}

TEST(ShipFile, HullFileIsOnlyOpenedWhenTheHullIsBuilt) {
  Json j = full_ship();
  j["hull"] = {{"offsets", "no/such/file.csv"}};
  EXPECT_NO_THROW(parse(j, false));
  try {
    parse(j, true);
    FAIL();
  } catch (const InputError& e) {
    // Reported against the hull file, resolved against the ship file's folder.
    EXPECT_EQ(std::filesystem::path(e.source()), (kShips / "no/such/file.csv").lexically_normal());
  }
}

TEST(ShipFile, WigleyFaultsFoundWhileBuildingAreNamedByTheirJsonPointer) {
  Json j = full_ship();
  j["hull"] = {{"wigley",
                {{"length_m", 100},
                 {"beam_m", 10},
                 {"draft_m", 6},
                 {"depth_m", 8},
                 {"stations", 100000},
                 {"waterlines", 100}}}};
  EXPECT_NO_THROW(parse(j, false));
  try {
    parse(j, true);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "ship.json");
    EXPECT_EQ(e.location(), "/hull/wigley");
  }
}

TEST(ShipFile, MissingShipFileIsAnInputError) {
  try {
    load_ship("/nonexistent/ship.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "/nonexistent/ship.json");
  }
}

// ---------------------------------------------------------------------------------------
// Every schema fault names the JSON pointer of the offending value.

struct Fault {
  const char* name;
  std::function<void(Json&)> edit;
  std::string location;
  std::string found;  // exact InputError::found(); empty: not checked
};

// gtest prints parameters; the name says all there is to say.
void PrintTo(const Fault& f, std::ostream* os) { *os << f.name; }

class ShipFault : public testing::TestWithParam<Fault> {};

TEST_P(ShipFault, NamesTheJsonPointer) {
  Json j = full_ship();
  GetParam().edit(j);
  const InputError e = error_of(j.dump(2));
  EXPECT_EQ(e.source(), "ship.json");
  EXPECT_EQ(e.location(), GetParam().location) << e.what();
  if (!GetParam().found.empty()) {
    EXPECT_EQ(e.found(), GetParam().found) << e.what();
  }
  EXPECT_EQ(std::string(e.what()).rfind("ship.json: " + GetParam().location, 0), 0u);
}

Json& at(Json& j, const char* pointer) { return j[Json::json_pointer(pointer)]; }

INSTANTIATE_TEST_SUITE_P(
    ShipFile, ShipFault,
    testing::Values(
        Fault{"NegativeRudderArea", [](Json& j) { at(j, "/rudders/1/area_m2") = -3.0; },
              "/rudders/1/area_m2", "-3.0"},
        Fault{"ZeroDiameter", [](Json& j) { at(j, "/propellers/0/diameter_m") = 0; },
              "/propellers/0/diameter_m", "0"},
        Fault{"UnknownKey", [](Json& j) { at(j, "/rudders/0/areaa_m2") = 7.1; },
              "/rudders/0/areaa_m2", "the unknown key \"areaa_m2\""},
        Fault{"UnknownTopLevelKey", [](Json& j) { j["speed_kn"] = 18; }, "/speed_kn", ""},
        Fault{"MissingBeam", [](Json& j) { j["particulars"].erase("beam_m"); },
              "/particulars/beam_m", "no such key"},
        Fault{"MissingName", [](Json& j) { j.erase("name"); }, "/name", "no such key"},
        Fault{"NameNotAString", [](Json& j) { j["name"] = 5; }, "/name", "5"},
        Fault{"EmptyName", [](Json& j) { j["name"] = ""; }, "/name", "\"\""},
        Fault{"StringForNumber", [](Json& j) { at(j, "/centre_of_gravity/kg_m") = "7.5"; },
              "/centre_of_gravity/kg_m", "\"7.5\""},
        Fault{"NullForNumber", [](Json& j) { at(j, "/centre_of_gravity/lcg_m") = nullptr; },
              "/centre_of_gravity/lcg_m", "null"},
        Fault{"BothMasses", [](Json& j) { at(j, "/mass/mass_kg") = 8.6e6; }, "/mass",
              "\"displacement_t\" and \"mass_kg\""},
        Fault{"NoMass", [](Json& j) { j["mass"] = Json::object(); }, "/mass", "none of them"},
        Fault{"ZeroDensity", [](Json& j) { at(j, "/water/density_kg_m3") = 0.0; },
              "/water/density_kg_m3", "0.0"},
        Fault{"RudderAngleOutOfRange", [](Json& j) { at(j, "/rudders/0/max_angle_deg") = 120; },
              "/rudders/0/max_angle_deg", "120"},
        Fault{"ZeroRudderAngle", [](Json& j) { at(j, "/rudders/1/max_angle_deg") = 0; },
              "/rudders/1/max_angle_deg", "0"},
        Fault{"NegativeRudderRate", [](Json& j) { at(j, "/rudders/0/max_rate_deg_s") = -9; },
              "/rudders/0/max_rate_deg_s", "-9"},
        Fault{"AbsurdRudderRate", [](Json& j) { at(j, "/rudders/0/max_rate_deg_s") = 1.7e308; },
              "/rudders/0/max_rate_deg_s", "1.7e+308"},
        Fault{"HugeDisplacement", [](Json& j) { at(j, "/mass/displacement_t") = 1e306; },
              "/mass/displacement_t", "1e+306"},
        Fault{"DuplicateRudderName", [](Json& j) { at(j, "/rudders/1/name") = "port"; },
              "/rudders/1/name", "\"port\""},
        Fault{"ShortPosition",
              [](Json& j) {
                at(j, "/rudders/0/position_m") = {1.0, 2.0};
              },
              "/rudders/0/position_m", "[1.0,2.0]"},
        Fault{"PositionElement", [](Json& j) { at(j, "/propellers/1/position_m/2") = "z"; },
              "/propellers/1/position_m/2", "\"z\""},
        Fault{"JNotIncreasing",
              [](Json& j) { at(j, "/propellers/1/open_water/advance_ratio/2") = 0.4; },
              "/propellers/1/open_water/advance_ratio/2", "0.4"},
        Fault{"KtLength",
              [](Json& j) { at(j, "/propellers/1/open_water/thrust_coefficient").erase(0); },
              "/propellers/1/open_water/thrust_coefficient", ""},
        Fault{"BothThrustForms", [](Json& j) { at(j, "/propellers/1/thrust_coefficient") = 0.2; },
              "/propellers/1", ""},
        Fault{"NoThrustForm", [](Json& j) { at(j, "/propellers/0").erase("thrust_coefficient"); },
              "/propellers/0", "none of them"},
        Fault{"RudderNotAnObject", [](Json& j) { at(j, "/rudders/1") = 3; }, "/rudders/1", "3"},
        Fault{"RuddersNotAnArray", [](Json& j) { j["rudders"] = Json::object(); }, "/rudders",
              "{}"},
        Fault{"TwoHullKinds", [](Json& j) { at(j, "/hull/stl") = "a.stl"; }, "/hull", ""},
        Fault{"GirthPointsTooFew", [](Json& j) { at(j, "/hull/girth_points") = 1; },
              "/hull/girth_points", "1"},
        Fault{"GirthPointsNotInteger", [](Json& j) { at(j, "/hull/girth_points") = 2.5; },
              "/hull/girth_points", "2.5"},
        Fault{"GirthPointsWithStl",
              [](Json& j) {
                j["hull"] = {{"stl", "a.stl"}, {"girth_points", 9}};
              },
              "/hull/girth_points", "9"},
        Fault{"EmptyHullPath", [](Json& j) { at(j, "/hull/offsets") = ""; }, "/hull/offsets", ""},
        Fault{"WigleyDepthBelowDraft",
              [](Json& j) {
                j["hull"] = {{"wigley",
                              {{"length_m", 100}, {"beam_m", 10}, {"draft_m", 6}, {"depth_m", 5}}}};
              },
              "/hull/wigley/depth_m", "5"},
        Fault{"WigleyStations",
              [](Json& j) {
                j["hull"] = {{"wigley",
                              {{"length_m", 100},
                               {"beam_m", 10},
                               {"draft_m", 6},
                               {"depth_m", 8},
                               {"stations", 2}}}};
              },
              "/hull/wigley/stations", "2"},
        Fault{"DraftAboveDepth", [](Json& j) { at(j, "/particulars/draft_m") = 13.0; },
              "/particulars/draft_m", "13.0"},
        Fault{"BothRollForms", [](Json& j) { at(j, "/radii_of_gyration/roll_m") = 7.0; },
              "/radii_of_gyration", "\"roll_m\" and \"roll_of_beam\""},
        Fault{"NoYaw", [](Json& j) { at(j, "/radii_of_gyration").erase("yaw_of_lpp"); },
              "/radii_of_gyration", "none of them"},
        Fault{"FractionAboveOne", [](Json& j) { at(j, "/radii_of_gyration/roll_of_beam") = 1.5; },
              "/radii_of_gyration/roll_of_beam", "1.5"},
        Fault{"BlockingCoefficient",
              [](Json& j) { at(j, "/model_constants/hull_blocking/c/1") = "x"; },
              "/model_constants/hull_blocking/c/1", "\"x\""},
        Fault{"BlockingWithoutC",
              [](Json& j) { at(j, "/model_constants/rudder_blocking") = Json::object(); },
              "/model_constants/rudder_blocking/c", "no such key"},
        Fault{"ZeroSlipstream", [](Json& j) { at(j, "/model_constants/slipstream_factor") = 0; },
              "/model_constants/slipstream_factor", "0"},
        Fault{"NotesNotStrings",
              [](Json& j) {
                j["notes"] = {"fine", 3};
              },
              "/notes/1", "3"},
        Fault{"KeyWithSlash", [](Json& j) { at(j, "/water")["a/b~c"] = 1; }, "/water/a~1b~0c", ""}),
    [](const testing::TestParamInfo<Fault>& info) { return info.param.name; });

// The same for faults in "forces", starting from the ship with a full forces section.
class ForcesFault : public testing::TestWithParam<Fault> {};

TEST_P(ForcesFault, NamesTheJsonPointer) {
  Json j = full_ship_with_forces();
  GetParam().edit(j);
  const InputError e = error_of(j.dump(2));
  EXPECT_EQ(e.source(), "ship.json");
  EXPECT_EQ(e.location(), GetParam().location) << e.what();
  if (!GetParam().found.empty()) {
    EXPECT_EQ(e.found(), GetParam().found) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    ShipFile, ForcesFault,
    testing::Values(
        Fault{"ForcesNotAnObject", [](Json& j) { j["forces"] = 1; }, "/forces", "1"},
        Fault{"UnknownForcesKey", [](Json& j) { at(j, "/forces/wind") = 0; }, "/forces/wind",
              "the unknown key \"wind\""},
        Fault{"LiftFractionAboveOne",
              [](Json& j) { at(j, "/forces/hull") = {{"model", "dissel"}, {"dissel", {{"lift_fraction", 1.2}}}}; },
              "/forces/hull/dissel/lift_fraction", "1.2"},
        Fault{"LiftFractionNegative",
              [](Json& j) { at(j, "/forces/hull") = {{"model", "dissel"}, {"dissel", {{"lift_fraction", -0.1}}}}; },
              "/forces/hull/dissel/lift_fraction", "-0.1"},
        Fault{"LiftFractionWithoutLift",
              [](Json& j) {
                at(j, "/forces/hull") = {{"model", "dissel"}, {"dissel", {{"lift", false}, {"lift_fraction", 0.8}}}};
              },
              "/forces/hull/dissel/lift_fraction", "0.8"},
        Fault{"UnknownHullModel", [](Json& j) { at(j, "/forces/hull/model") = "abkowitz"; },
              "/forces/hull/model", "\"abkowitz\""},
        Fault{"HullModelNotAString", [](Json& j) { at(j, "/forces/hull/model") = true; },
              "/forces/hull/model", "true"},
        Fault{"MmgHullWithoutCoefficients", [](Json& j) { at(j, "/forces/hull").erase("mmg"); },
              "/forces/hull/mmg", "no such key"},
        Fault{"MmgHullCoefficientMissing",
              [](Json& j) { at(j, "/forces/hull/mmg").erase("n_vrr"); }, "/forces/hull/mmg/n_vrr",
              "no such key"},
        Fault{"MmgHullDraftMissing", [](Json& j) { at(j, "/forces/hull/mmg").erase("draft_m"); },
              "/forces/hull/mmg/draft_m", "no such key"},
        Fault{"MmgHullUnknownCoefficient", [](Json& j) { at(j, "/forces/hull/mmg/y_vv") = 0.1; },
              "/forces/hull/mmg/y_vv", "the unknown key \"y_vv\""},
        Fault{"MmgHullCoefficientNotANumber",
              [](Json& j) { at(j, "/forces/hull/mmg/y_v") = "-0.315"; }, "/forces/hull/mmg/y_v",
              "\"-0.315\""},
        Fault{"MmgHullNegativeResistance", [](Json& j) { at(j, "/forces/hull/mmg/r0") = -0.02; },
              "/forces/hull/mmg/r0", "-0.02"},
        Fault{"MmgHullNegativeAddedMass", [](Json& j) { at(j, "/forces/hull/mmg/m_y") = -0.2; },
              "/forces/hull/mmg/m_y", "-0.2"},
        Fault{"MmgHullZeroDraft", [](Json& j) { at(j, "/forces/hull/mmg/draft_m") = 0; },
              "/forces/hull/mmg/draft_m", "0"},
        Fault{"MmgCoefficientsWithoutMmgHull",
              [](Json& j) { at(j, "/forces/hull/model") = "none"; }, "/forces/hull/mmg", ""},
        Fault{"MmgCoefficientsWithDefaultHullModel",
              [](Json& j) { at(j, "/forces/hull").erase("model"); }, "/forces/hull/mmg", ""},
        Fault{"UnknownRudderModel", [](Json& j) { at(j, "/forces/rudder/model") = "flap"; },
              "/forces/rudder/model", "\"flap\""},
        Fault{"MmgRudderWithoutConstants", [](Json& j) { at(j, "/forces/rudder").erase("mmg"); },
              "/forces/rudder/mmg", "no such key"},
        Fault{"MmgRudderConstantMissing",
              [](Json& j) { at(j, "/forces/rudder/mmg").erase("gamma_r_plus"); },
              "/forces/rudder/mmg/gamma_r_plus", "no such key"},
        Fault{"MmgRudderTrOne", [](Json& j) { at(j, "/forces/rudder/mmg/t_r") = 1.0; },
              "/forces/rudder/mmg/t_r", "1.0"},
        Fault{"HullInteractionOnTheMmgRudder",
              [](Json& j) { at(j, "/forces/rudder/hull_interaction") = {{"t_r", 0.3}}; },
              "/forces/rudder/hull_interaction", ""},
        Fault{"HullInteractionTrOne",
              [](Json& j) {
                at(j, "/forces/rudder") = {{"model", "blocking"}, {"hull_interaction", {{"t_r", 1.0}}}};
              },
              "/forces/rudder/hull_interaction/t_r", "1.0"},
        Fault{"HullInteractionUnknownKey",
              [](Json& j) {
                at(j, "/forces/rudder") = {{"model", "blocking"}, {"hull_interaction", {{"x_h", -0.46}}}};
              },
              "/forces/rudder/hull_interaction/x_h", "the unknown key \"x_h\""},
        Fault{"MmgRudderZeroLiftGradient",
              [](Json& j) { at(j, "/forces/rudder/mmg/f_alpha") = 0.0; },
              "/forces/rudder/mmg/f_alpha", "0.0"},
        Fault{"MmgRudderNegativeGamma",
              [](Json& j) { at(j, "/forces/rudder/mmg/gamma_r_minus") = -0.4; },
              "/forces/rudder/mmg/gamma_r_minus", "-0.4"},
        Fault{"MmgConstantsWithBlockingRudder",
              [](Json& j) { at(j, "/forces/rudder/model") = "blocking"; }, "/forces/rudder/mmg",
              ""},
        Fault{"InflowWithMmgRudder", [](Json& j) { at(j, "/forces/rudder/inflow") = "slipstream"; },
              "/forces/rudder/inflow", "\"slipstream\""},
        Fault{"UnknownInflow",
              [](Json& j) {
                at(j, "/forces/rudder") = {{"model", "blocking"}, {"inflow", "wake"}};
              },
              "/forces/rudder/inflow", "\"wake\""},
        Fault{"KappaWithoutActuatorDisk",
              [](Json& j) {
                at(j, "/forces/rudder") = {{"model", "blocking"}, {"actuator_disk_kappa", 0.5}};
              },
              "/forces/rudder/actuator_disk_kappa", "0.5"},
        Fault{
            "KappaAboveOne",
            [](Json& j) {
              at(j, "/forces/rudder") = {{"inflow", "actuator_disk"}, {"actuator_disk_kappa", 1.5}};
            },
            "/forces/rudder/actuator_disk_kappa", "1.5"},
        Fault{"WakeFractionOne", [](Json& j) { at(j, "/forces/propulsion/wake_fraction") = 1; },
              "/forces/propulsion/wake_fraction", "1"},
        Fault{"NegativeWakeFraction",
              [](Json& j) { at(j, "/forces/propulsion/wake_fraction") = -0.1; },
              "/forces/propulsion/wake_fraction", "-0.1"},
        Fault{"NegativeThrustDeduction",
              [](Json& j) { at(j, "/forces/propulsion/thrust_deduction") = -0.01; },
              "/forces/propulsion/thrust_deduction", "-0.01"},
        Fault{"ThrustDeductionOne",
              [](Json& j) { at(j, "/forces/propulsion/thrust_deduction") = 1.0; },
              "/forces/propulsion/thrust_deduction", "1.0"},
        Fault{"NegativeWakeC1", [](Json& j) { at(j, "/forces/propulsion/wake_c1") = -2; },
              "/forces/propulsion/wake_c1", "-2"},
        Fault{"ZeroWakeC2", [](Json& j) { at(j, "/forces/propulsion/wake_c2_minus") = 0; },
              "/forces/propulsion/wake_c2_minus", "0"},
        Fault{"UnknownPropulsionKey", [](Json& j) { at(j, "/forces/propulsion/wake") = 0.3; },
              "/forces/propulsion/wake", ""},
        Fault{"NegativeRollDamping",
              [](Json& j) { at(j, "/forces/roll_damping/linear_n_m_s") = -1.0; },
              "/forces/roll_damping/linear_n_m_s", "-1.0"},
        Fault{"NegativeQuadraticRollDamping",
              [](Json& j) { at(j, "/forces/roll_damping/quadratic_n_m_s2") = -1e-3; },
              "/forces/roll_damping/quadratic_n_m_s2", "-0.001"},
        Fault{"TurningRollMomentNotABool",
              [](Json& j) { at(j, "/forces/roll_damping/turning_roll_moment") = 1; },
              "/forces/roll_damping/turning_roll_moment", "1"},
        Fault{"LeverWithoutTurningRollMoment",
              [](Json& j) { at(j, "/forces/roll_damping/turning_roll_moment") = false; },
              "/forces/roll_damping/turning_roll_lever_m", "-0.05"},
        Fault{"LeverNotANumber",
              [](Json& j) { at(j, "/forces/roll_damping/turning_roll_lever_m") = nullptr; },
              "/forces/roll_damping/turning_roll_lever_m", "null"},
        Fault{"UnknownRadiationDampingModel",
              [](Json& j) { at(j, "/forces/radiation_damping/model") = "strip"; },
              "/forces/radiation_damping/model", "\"strip\""},
        Fault{"RadiationDampingWithoutAHullMesh",
              [](Json& j) { at(j, "/forces/radiation_damping/model") = "froude_krylov"; },
              "/forces/radiation_damping/model", "\"froude_krylov\""},
        Fault{"UnknownHydrostaticsModel",
              [](Json& j) { at(j, "/forces/hydrostatics/model") = "panel"; },
              "/forces/hydrostatics/model", "\"panel\""},
        Fault{"LinearWithoutGm",
              [](Json& j) { at(j, "/forces/hydrostatics").erase("gm_transverse_m"); },
              "/forces/hydrostatics/gm_transverse_m", "no such key"},
        Fault{"LinearWithoutGml",
              [](Json& j) { at(j, "/forces/hydrostatics").erase("gm_longitudinal_m"); },
              "/forces/hydrostatics/gm_longitudinal_m", "no such key"},
        Fault{"LinearWithoutWaterplane",
              [](Json& j) { at(j, "/forces/hydrostatics").erase("waterplane_area_m2"); },
              "/forces/hydrostatics/waterplane_area_m2", "no such key"},
        Fault{"LinearNegativeGm",
              [](Json& j) { at(j, "/forces/hydrostatics/gm_transverse_m") = -0.1; },
              "/forces/hydrostatics/gm_transverse_m", "-0.1"},
        Fault{"LinearZeroWaterplane",
              [](Json& j) { at(j, "/forces/hydrostatics/waterplane_area_m2") = 0; },
              "/forces/hydrostatics/waterplane_area_m2", "0"},
        Fault{"GmWithMeshHydrostatics",
              [](Json& j) { at(j, "/forces/hydrostatics/model") = "mesh"; },
              "/forces/hydrostatics/gm_transverse_m", "0.125"},
        Fault{"GmWithDefaultHydrostatics",
              [](Json& j) {
                at(j, "/forces/hydrostatics") = {{"waterplane_area_m2", 8.0}};
              },
              "/forces/hydrostatics/waterplane_area_m2", "8.0"},
        Fault{"NegativeAddedMass", [](Json& j) { at(j, "/forces/added_mass/heave_kg") = -3.5; },
              "/forces/added_mass/heave_kg", "-3.5"},
        Fault{"AddedMassInTonnes", [](Json& j) { at(j, "/forces/added_mass/sway_t") = 3; },
              "/forces/added_mass/sway_t", "the unknown key \"sway_t\""},
        Fault{"NoHullWithMeshHydrostatics",
              [](Json& j) {
                j.erase("hull");
                j["forces"].erase("hydrostatics");
              },
              "/hull", ""}),
    [](const testing::TestParamInfo<Fault>& info) { return info.param.name; });

TEST(ShipFile, ForcesMessagesReadWell) {
  Json j = full_ship_with_forces();
  at(j, "/forces/rudder/model") = "flap";
  EXPECT_STREQ(error_of(j.dump()).what(),
               "ship.json: /forces/rudder/model: expected one of blocking, low_aspect_lift, mmg, "
               "found \"flap\"");
  j = full_ship_with_forces();
  at(j, "/forces/hull/model") = "none";
  EXPECT_STREQ(error_of(j.dump()).what(),
               ("ship.json: /forces/hull/mmg: expected no mmg: it belongs with \"model\": "
                "\"mmg\", found " +
                error_of(j.dump()).found())
                   .c_str());
  j = full_ship_with_forces();
  at(j, "/forces/propulsion/wake_fraction") = 1.2;
  EXPECT_STREQ(error_of(j.dump()).what(),
               "ship.json: /forces/propulsion/wake_fraction: expected a wake fraction w_P0 in "
               "[0, 1), found 1.2");
}

TEST(ShipFile, ExampleMessageReadsWell) {
  Json j = full_ship();
  at(j, "/rudders/1/area_m2") = -3.0;
  const InputError e = error_of(j.dump());
  EXPECT_STREQ(
      e.what(),
      "ship.json: /rudders/1/area_m2: expected a positive movable area in m^2, found -3.0");
}

TEST(ShipFile, SyntaxErrorsGiveLineAndColumn) {
  const InputError e = error_of("{\n  \"name\": \"x\",\n  \"mass\": {\"mass_kg\" 5}\n}\n");
  EXPECT_EQ(e.location(), "line 3, column 22");
  EXPECT_EQ(e.expected(), "valid JSON");
  EXPECT_NE(e.found().find("syntax error"), std::string::npos) << e.found();

  EXPECT_EQ(error_of("").location(), "line 1, column 1");
  EXPECT_EQ(error_of("{\"name\": 1e400}").location(), "line 1, column 14");
  EXPECT_EQ(error_of("{} []").expected(), "valid JSON");
}

TEST(ShipFile, DuplicateKeysAreRejected) {
  Json j = full_ship();
  std::string text = j.dump(2);
  const std::string key = "\"tip_chord_m\": 1.46";
  text.insert(text.find(key), key + ", ");
  const InputError e = error_of(text);
  EXPECT_EQ(e.location(), "/rudders/0/tip_chord_m");
  EXPECT_EQ(e.expected(), "each key once in an object");
}

TEST(ShipFile, TopLevelMustBeAnObject) {
  const InputError e = error_of("[1, 2]");
  EXPECT_EQ(e.location(), "");
  EXPECT_EQ(e.found(), "[1,2]");
}

TEST(ShipFile, DeepNestingIsRefusedWithoutRecursion) {
  const std::string deep =
      "{\"name\": " + std::string(100000, '[') + std::string(100000, ']') + "}";
  const InputError e = error_of(deep);
  EXPECT_NE(e.expected().find("nested at most"), std::string::npos);
}

// ---------------------------------------------------------------------------------------
// Writing

void expect_same_ship(const Ship& a, const Ship& b) {
  auto near = [](double x, double y) { EXPECT_NEAR(x, y, 1e-14 * std::fmax(1.0, std::fabs(x))); };
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.water.density_kg_m3, b.water.density_kg_m3);
  EXPECT_EQ(a.water.kinematic_viscosity_m2_s, b.water.kinematic_viscosity_m2_s);
  EXPECT_EQ(a.water.gravity_m_s2, b.water.gravity_m_s2);
  EXPECT_EQ(a.hull_source.kind, b.hull_source.kind);
  EXPECT_EQ(a.hull_source.path, b.hull_source.path);
  EXPECT_EQ(a.hull_source.girth_points, b.hull_source.girth_points);
  EXPECT_EQ(a.hull_source.wigley_length_m, b.hull_source.wigley_length_m);
  EXPECT_EQ(a.hull_source.wigley_beam_m, b.hull_source.wigley_beam_m);
  EXPECT_EQ(a.hull_source.wigley_draft_m, b.hull_source.wigley_draft_m);
  EXPECT_EQ(a.hull_source.wigley_depth_m, b.hull_source.wigley_depth_m);
  EXPECT_EQ(a.hull_source.wigley_stations, b.hull_source.wigley_stations);
  EXPECT_EQ(a.hull_source.wigley_waterlines, b.hull_source.wigley_waterlines);
  EXPECT_EQ(a.particulars.length_pp_m, b.particulars.length_pp_m);
  EXPECT_EQ(a.particulars.beam_m, b.particulars.beam_m);
  EXPECT_EQ(a.particulars.draft_m, b.particulars.draft_m);
  EXPECT_EQ(a.particulars.depth_m, b.particulars.depth_m);
  EXPECT_EQ(a.mass_kg, b.mass_kg);
  EXPECT_EQ(a.centre_of_gravity_m, b.centre_of_gravity_m);
  EXPECT_EQ(a.radii_of_gyration_m, b.radii_of_gyration_m);
  ASSERT_EQ(a.rudders.size(), b.rudders.size());
  for (std::size_t i = 0; i < a.rudders.size(); ++i) {
    const Rudder &r = a.rudders[i], &q = b.rudders[i];
    EXPECT_EQ(r.name, q.name);
    EXPECT_EQ(r.area_m2, q.area_m2);
    EXPECT_EQ(r.position_m, q.position_m);
    EXPECT_EQ(r.span_m, q.span_m);
    EXPECT_EQ(r.root_chord_m, q.root_chord_m);
    EXPECT_EQ(r.tip_chord_m, q.tip_chord_m);
    near(r.max_angle_rad, q.max_angle_rad);  // through degrees and back
    near(r.max_rate_rad_s, q.max_rate_rad_s);
  }
  ASSERT_EQ(a.propellers.size(), b.propellers.size());
  for (std::size_t i = 0; i < a.propellers.size(); ++i) {
    const Propeller &p = a.propellers[i], &q = b.propellers[i];
    EXPECT_EQ(p.name, q.name);
    EXPECT_EQ(p.diameter_m, q.diameter_m);
    EXPECT_EQ(p.position_m, q.position_m);
    EXPECT_EQ(p.thrust_coefficient, q.thrust_coefficient);
    ASSERT_EQ(p.open_water.has_value(), q.open_water.has_value());
    if (p.open_water) {
      EXPECT_EQ(p.open_water->advance_ratio, q.open_water->advance_ratio);
      EXPECT_EQ(p.open_water->thrust_coefficient, q.open_water->thrust_coefficient);
      EXPECT_EQ(p.open_water->torque_coefficient, q.open_water->torque_coefficient);
    }
  }
  EXPECT_EQ(a.constants.hull_blocking.c, b.constants.hull_blocking.c);
  EXPECT_EQ(a.constants.rudder_blocking.c, b.constants.rudder_blocking.c);
  EXPECT_EQ(a.constants.slipstream_factor, b.constants.slipstream_factor);
  EXPECT_EQ(a.notes, b.notes);
  const ForcesSpec &f = a.forces, &g = b.forces;
  EXPECT_EQ(f.hull.model, g.hull.model);
  using H = MmgHullCoefficients;
  for (double H::*c : {&H::r0,      &H::x_vv,
                       &H::x_vr,    &H::x_rr,
                       &H::x_vvvv,  &H::y_v,
                       &H::y_r,     &H::y_vvv,
                       &H::y_vvr,   &H::y_vrr,
                       &H::y_rrr,   &H::n_v,
                       &H::n_r,     &H::n_vvv,
                       &H::n_vvr,   &H::n_vrr,
                       &H::n_rrr,   &H::m_x,
                       &H::m_y,     &H::j_z,
                       &H::draft_m, &H::side_force_height_m}) {
    EXPECT_EQ(f.hull.mmg.*c, g.hull.mmg.*c);
  }
  const DisselHullOptions &d = f.hull.dissel, &e = g.hull.dissel;
  EXPECT_EQ(d.lift, e.lift);
  EXPECT_EQ(d.friction, e.friction);
  EXPECT_EQ(d.form_factor, e.form_factor);
  EXPECT_EQ(d.wave_resistance, e.wave_resistance);
  EXPECT_EQ(d.curvature_correction, e.curvature_correction);
  EXPECT_EQ(d.kirchhoff_anchor, e.kirchhoff_anchor);
  EXPECT_EQ(d.cross_flow_drag, e.cross_flow_drag);
  EXPECT_EQ(d.lift_fraction, e.lift_fraction);
  EXPECT_EQ(f.rudder.model, g.rudder.model);
  EXPECT_EQ(f.rudder.inflow, g.rudder.inflow);
  EXPECT_EQ(f.rudder.actuator_disk_kappa, g.rudder.actuator_disk_kappa);
  using R = MmgRudderConstants;
  for (double R::*c : {&R::t_r, &R::a_h, &R::x_h_nd, &R::f_alpha, &R::epsilon, &R::kappa,
                       &R::l_r_nd, &R::gamma_r_minus, &R::gamma_r_plus}) {
    EXPECT_EQ(f.rudder.mmg.*c, g.rudder.mmg.*c);
  }
  EXPECT_EQ(f.propulsion.wake_fraction, g.propulsion.wake_fraction);
  EXPECT_EQ(f.propulsion.thrust_deduction, g.propulsion.thrust_deduction);
  EXPECT_EQ(f.propulsion.wake_c1, g.propulsion.wake_c1);
  EXPECT_EQ(f.propulsion.wake_c2_plus, g.propulsion.wake_c2_plus);
  EXPECT_EQ(f.propulsion.wake_c2_minus, g.propulsion.wake_c2_minus);
  EXPECT_EQ(f.propulsion.propeller_x_nd, g.propulsion.propeller_x_nd);
  EXPECT_EQ(f.roll_damping.linear_n_m_s, g.roll_damping.linear_n_m_s);
  EXPECT_EQ(f.roll_damping.quadratic_n_m_s2, g.roll_damping.quadratic_n_m_s2);
  EXPECT_EQ(f.roll_damping.turning_roll_moment, g.roll_damping.turning_roll_moment);
  EXPECT_EQ(f.roll_damping.turning_roll_lever_m, g.roll_damping.turning_roll_lever_m);
  EXPECT_EQ(f.hydrostatics.model, g.hydrostatics.model);
  EXPECT_EQ(f.hydrostatics.gm_transverse_m, g.hydrostatics.gm_transverse_m);
  EXPECT_EQ(f.hydrostatics.gm_longitudinal_m, g.hydrostatics.gm_longitudinal_m);
  EXPECT_EQ(f.hydrostatics.waterplane_area_m2, g.hydrostatics.waterplane_area_m2);
  EXPECT_EQ(f.added_mass.surge_kg, g.added_mass.surge_kg);
  EXPECT_EQ(f.added_mass.sway_kg, g.added_mass.sway_kg);
  EXPECT_EQ(f.added_mass.heave_kg, g.added_mass.heave_kg);
  EXPECT_EQ(f.added_mass.roll_kg_m2, g.added_mass.roll_kg_m2);
  EXPECT_EQ(f.added_mass.pitch_kg_m2, g.added_mass.pitch_kg_m2);
  EXPECT_EQ(f.added_mass.yaw_kg_m2, g.added_mass.yaw_kg_m2);
}

TEST(ShipFile, RoundTripsThroughShipToJson) {
  const Ship original = parse(full_ship());
  const std::string written = ship_to_json(original);
  // Absolute hull path: the text reads back from anywhere.
  const Ship again = parse_ship_text(written, "again.json", "/somewhere/else", {false});
  expect_same_ship(original, again);
  // A second cycle is a fixed point of the text.
  EXPECT_EQ(ship_to_json(again),
            ship_to_json(parse_ship_text(ship_to_json(again), "x", "/", {false})));
}

TEST(ShipFile, RoundTripsAFullForcesSection) {
  Json j = full_ship_with_forces();
  j["notes"] = {"a note", "another"};
  const Ship original = parse(j);
  const std::string written = ship_to_json(original);
  const Json out = Json::parse(written);
  // Written in full: every key of the input is in the output with the same value.
  EXPECT_EQ(out["forces"], j["forces"]);
  EXPECT_EQ(out["notes"], j["notes"]);
  const Ship again = parse_ship_text(written, "again.json", "/somewhere/else", {false});
  expect_same_ship(original, again);
  EXPECT_EQ(written, ship_to_json(again));

  // The other branches: default forces are written explicitly and read back the same.
  Json k = full_ship();
  k["forces"] = {
      {"rudder",
       {{"model", "low_aspect_lift"}, {"inflow", "actuator_disk"}, {"actuator_disk_kappa", 0.75}}},
      {"hydrostatics", {{"model", "mesh"}}}};
  const Ship other = parse(k);
  const std::string other_text = ship_to_json(other);
  const Json other_out = Json::parse(other_text);
  EXPECT_EQ(other_out["forces"]["hull"], Json({{"model", "none"}}));
  EXPECT_EQ(other_out["forces"]["rudder"]["actuator_disk_kappa"], 0.75);
  EXPECT_EQ(other_out["forces"]["hydrostatics"], Json({{"model", "mesh"}}));
  EXPECT_FALSE(other_out["forces"]["roll_damping"].contains("turning_roll_lever_m"));
  expect_same_ship(other, parse_ship_text(other_text, "o.json", "/", {false}));
}

TEST(ShipFile, WritesTheHullPathRelativeToTheTargetFolder) {
  const Ship original = parse(full_ship());
  const std::string written = ship_to_json(original, kShips);
  EXPECT_EQ(Json::parse(written)["hull"]["offsets"], "../hulls/dtmb5415_offsets.csv");
  expect_same_ship(original, parse_ship_text(written, "rel.json", kShips, {false}));
}

TEST(ShipFile, RoundTripsTheWigleyShipFile) {
  const Ship original = load_ship((kShips / "wigley.json").string(), {false});
  const Ship again = parse_ship_text(ship_to_json(original), "w.json", "/", {false});
  expect_same_ship(original, again);
  EXPECT_EQ(again.hull_source.kind, HullSource::Kind::kWigley);
}

// What the fuzzer does, in small: random byte edits of a valid file parse or stop with an
// InputError, never anything else.
TEST(ShipFile, MutatedFilesGiveAShipOrAnInputError) {
  const std::string original = full_ship().dump(1);
  const std::string alphabet = "{}[]\":,-.0123456789eE truefalsn_mkg";
  std::mt19937 rng(5514);
  int ships = 0, errors = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string text = original;
    for (int k = 0, edits = 1 + static_cast<int>(rng() % 3); k < edits; ++k) {
      const std::size_t at_byte = rng() % text.size();
      switch (rng() % 3) {
        case 0:
          text[at_byte] = alphabet[rng() % alphabet.size()];
          break;
        case 1:
          text.erase(at_byte, 1 + rng() % 6);
          break;
        default:
          text.insert(at_byte, 1, alphabet[rng() % alphabet.size()]);
      }
    }
    try {
      parse_ship_text(text, "mutant", kShips, {false});
      ++ships;
    } catch (const InputError&) {
      ++errors;
    }
  }
  EXPECT_GT(ships, 0);
  EXPECT_GT(errors, 0);
}

}  // namespace
}  // namespace dissel
