// Virtual captive tests (static drift and circular motion) reduced to MMG derivatives.
// The round trip: the MMG ship's hull, whose force *is* the MMG polynomial, must give its
// own constants back, through every step a towing tank's analysis takes (the midships
// reference, the non-dimensional forms, the added mass's steady terms taken out, both
// signs of drift and yaw rate). Then the KVLCC2 on the potential-flow hull, against the
// measured derivatives (docs/validation.md gives the table and what it says).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "dissel/core/error.h"
#include "dissel/io/captive_table.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/derivatives.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "support/test_util.h"
#include "support/text_files.h"

namespace dissel {
namespace {

std::map<std::string, double> by_name(const DerivativeTestResult& r) {
  std::map<std::string, double> m;
  for (const Derivative& d : r.derivatives) m[d.name] = d.value;
  return m;
}

TEST(Derivatives, TheMmgHullGivesItsOwnConstantsBack) {
  const SimulationModel model =
      build_simulation_model(load_ship(test::project_path("data/ships/kvlcc2-l7.json")));
  DerivativeTestOptions o;
  o.speed_m_s = 1.1725;
  const DerivativeTestResult r = virtual_captive_derivatives(model, model.parameters, o);
  EXPECT_EQ(r.runs, 11 * 7 * 4 - 2 * 11 - 2 * 7 + 1);  // both signs, each axis once
  const MmgHullCoefficients& c = model.ship.forces.hull.mmg;
  const std::map<std::string, double> want = {
      {"Y'v", c.y_v},     {"Y'r", c.y_r},     {"Y'vvv", c.y_vvv}, {"Y'vvr", c.y_vvr},
      {"Y'vrr", c.y_vrr}, {"Y'rrr", c.y_rrr}, {"N'v", c.n_v},     {"N'r", c.n_r},
      {"N'vvv", c.n_vvv}, {"N'vvr", c.n_vvr}, {"N'vrr", c.n_vrr}, {"N'rrr", c.n_rrr},
      {"R'0", c.r0},      {"X'vv", c.x_vv},   {"X'vr", c.x_vr},   {"X'rr", c.x_rr},
      {"X'vvvv", c.x_vvvv}};
  const auto got = by_name(r);
  for (const auto& [name, value] : want) {
    ASSERT_TRUE(got.count(name)) << name;
    EXPECT_NEAR(got.at(name), value, 1e-9) << name;
  }
  EXPECT_NEAR(r.m_x_nd, c.m_x, 1e-12);
  EXPECT_NEAR(r.m_y_nd, c.m_y, 1e-12);
  EXPECT_NEAR(r.j_z_nd, c.j_z, 1e-12);
  EXPECT_LT(r.rms_y, 1e-12);
  EXPECT_LT(r.rms_n, 1e-12);
}

// A circular-motion row whose turning centre would lie inside the ship, and a run named
// twice, are refused naming the file, the line and the column.
TEST(CaptiveTable, BadYawRateAndRepeatedRunNameTheLineAndColumn) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("dissel_captive_table_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "cases.csv").string();
  // 1 m/s, L = 7 m: |r| L / V <= 2 allows 16.37 deg/s.
  test::write_text(path, "run,beta_deg,delta_deg,heel_deg,speed_kn,yaw_rate_deg_s\n"
                         "a,0,0,0,1.9438,10\n"
                         "b,0,0,0,1.9438,17\n");
  try {
    read_captive_table(path, 35.0, 7.0, "--max-rudder-deg");
    FAIL() << "accepted r' > 2";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location(), "line 3, column yaw_rate_deg_s");
    EXPECT_NE(std::string(e.what()).find("16.3698"), std::string::npos) << e.what();
  }
  test::write_text(path, "run,beta_deg,delta_deg,heel_deg,speed_kn\na,0,0,0,2\na,2,0,0,2\n");
  try {
    read_captive_table(path, 35.0, 7.0, "--max-rudder-deg");
    FAIL() << "accepted a repeated run";
  } catch (const InputError& e) {
    EXPECT_EQ(e.location(), "line 3, column run");
  }
  const CaptiveTable ok = [&] {
    test::write_text(path, "run,beta_deg,delta_deg,heel_deg,speed_kn,yaw_rate_deg_s\na,4,0,0,2,\nb,4,0,0,2,-3.5\n");
    return read_captive_table(path, 35.0, 7.0, "--max-rudder-deg");
  }();
  ASSERT_EQ(ok.rows.size(), 2u);
  EXPECT_EQ(ok.rows[0].yaw_rate_deg_s, 0.0);  // an empty cell: a straight tow
  EXPECT_EQ(ok.rows[1].yaw_rate_deg_s, -3.5);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dissel
