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

Ship parse(const Json& j, bool build_hull = false) {
  return parse_ship_text(j.dump(2), "ship.json", kShips, {build_hull});
}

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
}

TEST(ShipFile, BuildsTheOffsetsHull) {
  const Ship s = parse(full_ship(), true);
  EXPECT_GT(signed_volume(s.hull), 20000.0);
  EXPECT_EQ(bounding_box(s.hull).max.x(), 151.7);
}

TEST(ShipFile, BuildsAnStlHull) {
  Json j = full_ship();
  j["hull"] = {{"stl", std::string(DISSEL_SHARED_DATA_DIR) + "/hulls/dtmb5415.stl"}};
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
