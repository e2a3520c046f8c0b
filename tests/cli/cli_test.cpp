// End-to-end tests of the dissel program: each runs the built binary in a fresh temporary
// folder and checks what a user sees: the exit code, the JSON on stdout, the message on
// stderr, and the files left behind (only finished ones, never a partial or temporary file).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/hull_test_ships.h"
#include "support/test_util.h"
#include "support/text_files.h"

namespace dissel::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

struct Result {
  int exit_code = -1;
  std::string out, err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("dissel_cli_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  // Runs `dissel ARGS` in the temporary folder; stdout and stderr are captured apart.
  // `launcher`, when given, comes first on the command line (mpiexec and its flags).
  Result dissel(const std::string& args, const std::string& launcher = "") const {
    const fs::path err_file = dir_ / "stderr.txt";
    const std::string command = "cd " + quoted(dir_.string()) + " && " + launcher + (launcher.empty() ? "" : " ") +
                                quoted(DISSEL_CLI_PATH) + " " + args + " 2>" + quoted(err_file.string());
    Result r;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr) return r;
    std::array<char, 4096> buffer{};
    std::size_t n = 0;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
      r.out.append(buffer.data(), n);
    const int status = ::pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = read_text(err_file);
    fs::remove(err_file);
    return r;
  }

  static Json json_of(const Result& r) {
    try {
      return Json::parse(r.out);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "stdout is not JSON (" << e.what() << "):\n"
                    << r.out << "\nstderr:\n"
                    << r.err;
      return Json();
    }
  }

  // `dissel simulate` of the 5514 at 18 kn under a 10 deg rudder step (orders 0 until 6 s, 10
  // from 10 s), 40 s at 1 Hz into sim/: the track of the two inverse round trips below.
  Result simulate_5514_step_track() const {
    write_text(dir_ / "rudder.csv", "time_s,rudder_deg\n0,0\n6,0\n10,10\n40,10\n");
    return dissel("simulate " + quoted(project_path("data/ships/5514.json")) +
                  " --speed-kn 18 --rudder-csv rudder.csv --output-interval-s 1 --out sim --json");
  }

  fs::path dir_;
};

std::string ship(const std::string& name) { return quoted(project_path("data/ships/" + name)); }

// A case file on the Wigley hull; `rest` continues the top-level object after "ship".
std::string wigley_case(const std::string& rest) {
  return R"({"ship": )" + Json(project_path("data/ships/wigley.json")).dump() + rest;
}

std::vector<std::string> entries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder))
    names.push_back(e.path().filename().string());
  return names;
}

// --- hydrostatics and the quick start

TEST_F(CliTest, WigleyVolumeIsFourNinthsLbtAtItsDraft) {
  const Result r = dissel("hydrostatics " + ship("wigley.json") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json out = json_of(r);
  const Json hull =
      Json::parse(read_text(project_path("data/ships/wigley.json")))["hull"]["wigley"];
  const double draft = out["draft_m"].get<double>();
  EXPECT_DOUBLE_EQ(draft, hull["draft_m"].get<double>());  // the default draft is the ship's
  const double exact =
      4.0 / 9.0 * hull["length_m"].get<double>() * hull["beam_m"].get<double>() * draft;
  const double volume = out["volume_m3"].get<double>();
  EXPECT_NEAR(volume, exact, 0.003 * exact)
      << "volume " << volume << " m3, (4/9) L B T = " << exact;
}

TEST_F(CliTest, EquilibriumOf5514Converges) {
  const Result r = dissel("equilibrium " + ship("5514.json") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(json_of(r)["converged"].get<bool>());
}

TEST_F(CliTest, GzCurveHasOnePointPerAngle) {
  const Result r = dissel("gz " + ship("5514.json") + " --angles-deg 0:10:30 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json points = json_of(r)["points"];
  ASSERT_EQ(points.size(), 4u);
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_NEAR(points[i]["heel_deg"].get<double>(), 10.0 * double(i), 1e-9);
}

// The main job of README's quick start (scripts/run.sh), command for command.
TEST_F(CliTest, QuickStartMainJobRuns) {
  const Result eq = dissel("equilibrium " + ship("5514.json"));
  EXPECT_EQ(eq.exit_code, 0) << eq.err;
  EXPECT_NE(eq.out.find("Equilibrium of"), std::string::npos) << eq.out;
  const Result gz = dissel("gz " + ship("5514.json") + " --angles-deg 0:10:60");
  EXPECT_EQ(gz.exit_code, 0) << gz.err;
  EXPECT_NE(gz.out.find("GZ curve of"), std::string::npos) << gz.out;
}

// --- bad input: exit 2, and the message names the place

TEST_F(CliTest, ShipFileWithUnknownKeyNamesItsJsonPath) {
  Json s = Json::parse(read_text(project_path("data/ships/wigley.json")));
  s["particulars"]["colour_rgb"] = 1;
  write_text(dir_ / "ship.json", s.dump(2));
  const Result r = dissel("hydrostatics ship.json --json");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("/particulars/colour_rgb"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST_F(CliTest, RudderCsvWithNonIncreasingTimeNamesTheLine) {
  write_text(dir_ / "rudder.csv", "# orders\ntime_s,rudder_deg\n0,0\n10,5\n10,6\n");
  const Result r = dissel("simulate " + ship("wigley.json") +
                          " --speed-kn 10 --rudder-csv rudder.csv --out out");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("line 5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("time_s"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "timeseries.csv"));
}

TEST_F(CliTest, CaseFileWithUnknownKeyNamesItsJsonPath) {
  write_text(dir_ / "case.json", wigley_case(R"(, "initial": {"speed_kn": 10},
      "rudder": {"turning": {"angle_deg": 20, "execute_s": 5, "rate_deg_s": 2}},
      "duration_s": 60})"));
  const Result r = dissel("simulate case.json --out out");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("/rudder/turning/rate_deg_s"), std::string::npos) << r.err;
}

TEST_F(CliTest, CaseFileRejectsFlagsItSetsItself) {
  write_text(dir_ / "case.json", wigley_case(R"(, "initial": {"speed_kn": 10},
      "rudder": {"turning": {"angle_deg": 20, "execute_s": 5}}, "duration_s": 60})"));
  for (const std::string flag : {"--speed-kn 12", "--tolerance 1e-5"}) {
    const Result r = dissel("simulate case.json --out out " + flag);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(flag.substr(0, flag.find(' '))), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << flag;
  }
}

// --- every flag and every rudder order checked (a rudder order beyond the stop is refused,
// not run at the stop; docs/forward-model.md, part 5)

TEST_F(CliTest, RudderOrdersBeyondTheStopAreRefusedOnEveryCommand) {
  // The KVLCC2 L7's rudder stops at 35 deg.
  const std::string kv = ship("kvlcc2-l7.json");
  struct Case {
    std::string args, names;
  };
  write_text(dir_ / "rudder.csv", "time_s,rudder_deg\n0,0\n5,20\n10,36\n");
  std::string track = "time_s,x_m,y_m\n";
  for (int i = 0; i <= 20; ++i) track += std::to_string(i) + "," + std::to_string(1.17 * i) + ",0\n";
  write_text(dir_ / "track.csv", track);
  write_text(dir_ / "case.json", R"({"ship": )" + Json(project_path("data/ships/kvlcc2-l7.json")).dump() +
                                     R"(, "initial": {"speed_m_s": 1.17},
      "rudder": {"turning": {"angle_deg": 40, "execute_s": 5}}, "duration_s": 60})");
  const std::vector<Case> cases = {
      {"turning " + kv + " --speed-m-s 1.17 --rudder-deg 1000 --out out", "--rudder-deg"},
      {"turning " + kv + " --speed-m-s 1.17 --rudder-deg -35.5 --out out", "--rudder-deg"},
      {"zigzag " + kv + " --speed-m-s 1.17 --rudder-deg 40 --heading-deg 10 --out out", "--rudder-deg"},
      {"simulate " + kv + " --speed-m-s 1.17 --rudder-csv rudder.csv --out out", "line 4, column rudder_deg"},
      {"simulate case.json --out out", "/rudder/turning"},
      {"invert " + kv + " --track track.csv --speed-m-s 1.17 --initial-rudder-deg 50 --out out",
       "--initial-rudder-deg"},
      {"stability " + kv + " --speed-m-s 1.17 --rudder-deg 36", "--rudder-deg"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const Result r = dissel(c.args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("35 deg"), std::string::npos) << r.err;  // the stop, as expected
    EXPECT_FALSE(fs::exists(dir_ / "out")) << "an output folder was left";
  }
  // At the stop itself the run goes ahead and reports the angle it applied.
  const Result at_stop = dissel("turning " + kv + " --speed-m-s 1.17 --rudder-deg 35 --duration-s 60 --json");
  ASSERT_EQ(at_stop.exit_code, 0) << at_stop.err;
  EXPECT_EQ(json_of(at_stop)["rudder_deg"].get<double>(), 35.0);
}

TEST_F(CliTest, NonFiniteAndUnboundedFlagsExit2WithoutOutput) {
  const std::string kv = ship("kvlcc2-l7.json");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"turning " + kv + " --speed-m-s 1.17 --rudder-deg nan --out out", "--rudder-deg"},
      {"turning " + kv + " --speed-m-s 1.17 --rudder-deg inf --out out", "--rudder-deg"},
      {"turning " + kv + " --speed-m-s 1.17 --rudder-deg -inf --out out", "--rudder-deg"},
      {"turning " + kv + " --speed-m-s nan --rudder-deg 20 --out out", "--speed-m-s"},
      {"zigzag " + kv + " --speed-kn inf --rudder-deg 10 --heading-deg 10 --out out", "--speed-kn"},
      {"zigzag " + kv + " --speed-m-s 1.17 --rudder-deg 10 --heading-deg nan --out out", "--heading-deg"},
      {"turning " + kv + " --speed-m-s 1.17 --rudder-deg 20 --duration-s inf --out out", "--duration-s"},
      {"turning " + kv + " --speed-m-s 1.17 --rudder-deg 20 --duration-s 1e9 --out out", "--duration-s"},
      {"turning " + kv + " --speed-m-s 1.17 --rudder-deg 20 --time-step-s nan --out out", "--time-step-s"},
      {"turning " + kv + " --speed-m-s 1.17 --rudder-deg 20 --tolerance 0 --out out", "--tolerance"},
      {"turning " + kv + " --speed-m-s 1.17 --rudder-deg 20 --tolerance nan --out out", "--tolerance"},
      {"zigzag " + kv + " --speed-m-s 1.17 --rudder-deg 10 --heading-deg 10 --integrator rk4 --tolerance 1e-6 --out out",
       "--tolerance"},
      {"hydrostatics " + kv + " --heel-deg nan", "--heel-deg"},
      {"captive " + kv + " --cases cases.csv --max-rudder-deg inf", "--max-rudder-deg"},
      {"stability " + kv + " --speed-m-s nan", "--speed-m-s"},
      {"stability " + kv + " --speed-m-s 0", "--speed-m-s"},
      {"stability " + kv + " --speed-m-s 1.17 --settle-s 0", "--settle-s"},
      {"stability " + kv + " --speed-m-s 1.17 --settle-s 1e9", "--settle-s"},
      {"stability " + kv + " --speed-m-s 1.17 --propeller-rps -1", "--propeller-rps"},
      {"stability " + kv, "--speed"},
  };
  for (const auto& [args, flag] : cases) {
    SCOPED_TRACE(args);
    const Result r = dissel(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out")) << "an output folder was left";
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

// --- stability

// The KVLCC2 L7 (MMG hull) in its 35 deg turn: a steady condition found, the steady values of
// a starboard turn, the energy shares of every mode summing to 1. Its straight run: the
// table in text, and no mode that grows (the MMG KVLCC2 is course-stable at this speed).
TEST_F(CliTest, StabilityOfTheKvlcc2TurnAndStraightRun) {
  const Result turn = dissel("stability " + ship("kvlcc2-l7.json") + " --speed-m-s 1.1725 --rudder-deg 35 --json");
  ASSERT_EQ(turn.exit_code, 0) << turn.err;
  const Json t = json_of(turn);
  EXPECT_TRUE(t["converged"].get<bool>());
  EXPECT_LT(t["largest_scaled_residual"].get<double>(), 1e-9);
  EXPECT_LT(t["steady"]["yaw_rate_deg_s"].get<double>(), -1.0);  // to starboard
  EXPECT_GT(t["steady"]["drift_deg"].get<double>(), 5.0);
  ASSERT_FALSE(t["modes"].empty());
  for (const auto& m : t["modes"]) {
    double sum = 0;
    for (const auto& [k, v] : m["kinetic_energy_share"].items()) sum += v.get<double>();
    EXPECT_NEAR(sum, 1.0, 1e-9);
  }
  const Result straight = dissel("stability " + ship("kvlcc2-l7.json") + " --speed-m-s 1.1725");
  ASSERT_EQ(straight.exit_code, 0) << straight.err;
  EXPECT_NE(straight.out.find("mode  eigenvalue [1/s]"), std::string::npos) << straight.out;
  EXPECT_EQ(straight.out.find("grows"), std::string::npos) << straight.out;
}

// --- simulate

// RK4 with a 20 s step on a hull whose heave period is about 4 s is unstable from the first
// step: the run must stop with the time and state, exit 4 and leave the folder untouched.
TEST_F(CliTest, DivergingSimulationExits4AndLeavesNoFile) {
  write_text(dir_ / "case.json", wigley_case(R"(, "initial": {"speed_kn": 10},
      "rudder": {"turning": {"angle_deg": 20, "execute_s": 0}}, "duration_s": 400,
      "integrator": {"method": "rk4", "time_step_s": 20}, "output_interval_s": 20})"));
  fs::create_directories(dir_ / "out");
  const Result r = dissel("simulate case.json --out out --json");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("t = "), std::string::npos) << r.err;
  EXPECT_TRUE(entries(dir_ / "out").empty())
      << "left in the output folder: " << entries(dir_ / "out").front();
}

// dissel plot DIR draws the report's figures for the output folder of each command; a folder
// with nothing it knows, or a manoeuvre.json that does not fit its time series, is refused with
// exit 2 before anything is drawn.
TEST_F(CliTest, PlotDrawsTheFiguresOfEachCommandsOutputFolder) {
  auto is_png = [](const fs::path& f) {
    const std::string png = read_text(f);
    return png.size() > 5000 && png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
  };
  const std::string kvlcc2 = ship("kvlcc2-l7.json");
  ASSERT_EQ(dissel("turning " + kvlcc2 + " --speed-m-s 1.1725 --rudder-deg 35 --duration-s 200 --out turn --json").exit_code, 0);
  const Json turn = Json::parse(read_text(dir_ / "turn" / "manoeuvre.json"));
  EXPECT_EQ(turn.at("kind"), "turning");
  EXPECT_GT(turn.at("execute_time_s").get<double>(), 0.0);
  ASSERT_EQ(dissel("zigzag " + kvlcc2 + " --speed-m-s 1.1725 --rudder-deg 10 --heading-deg 10 --duration-s 120 --out zig").exit_code, 0);
  write_text(dir_ / "rudder.csv", "time_s,rudder_deg\n0,0\n5,0\n8,15\n40,15\n");
  ASSERT_EQ(dissel("simulate " + kvlcc2 + " --speed-m-s 1.1725 --rudder-csv rudder.csv --out sim").exit_code, 0);
  write_text(dir_ / "cases.csv",
             "run,beta_deg,delta_deg,heel_deg,speed_kn,sway_kN\n1,-4,0,0,2.28,-0.02\n2,0,0,0,2.28,0.0\n3,4,0,0,2.28,0.02\n"
             "4,0,20,0,2.28,0.01\n");
  ASSERT_EQ(dissel("captive " + kvlcc2 + " --cases cases.csv --out cap").exit_code, 0);
  ASSERT_EQ(dissel("invert " + kvlcc2 + " --track sim/timeseries.csv --speed-m-s 1.1725 --noise-m 0.01 --out inv").exit_code, 0);
  const std::vector<std::pair<std::string, std::vector<std::string>>> expected = {
      {"turn", {"turning.png"}}, {"zig", {"zigzag.png"}}, {"sim", {"timeseries.png"}},
      {"cap", {"captive-parity.png", "captive-drift.png", "captive-rudder.png"}}, {"inv", {"inverse.png"}}};
  for (const auto& [folder, files] : expected) {
    const Result r = dissel("plot " + folder);
    ASSERT_EQ(r.exit_code, 0) << folder << ": " << r.err;
    std::vector<std::string> drawn = entries(dir_ / folder / "plots");
    std::sort(drawn.begin(), drawn.end());
    std::vector<std::string> want = files;
    std::sort(want.begin(), want.end());
    EXPECT_EQ(drawn, want) << folder;
    for (const auto& f : files) EXPECT_TRUE(is_png(dir_ / folder / "plots" / f)) << folder << "/" << f;
  }
  // --out puts them elsewhere.
  ASSERT_EQ(dissel("plot zig --out figures").exit_code, 0);
  EXPECT_TRUE(is_png(dir_ / "figures" / "zigzag.png"));

  // Refused: nothing to plot; an execute time outside the record; a kind it does not know.
  fs::create_directories(dir_ / "empty");
  Result r = dissel("plot empty");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("empty"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("timeseries.csv"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "empty" / "plots"));
  Json bad = turn;
  bad["execute_time_s"] = 1e6;
  fs::remove_all(dir_ / "turn" / "plots");
  write_text(dir_ / "turn" / "manoeuvre.json", bad.dump());
  r = dissel("plot turn");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("manoeuvre.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/execute_time_s"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "turn" / "plots"));
  bad = turn;
  bad["kind"] = "crash stop";
  write_text(dir_ / "turn" / "manoeuvre.json", bad.dump());
  r = dissel("plot turn");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/kind"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "turn" / "plots"));
}

TEST_F(CliTest, SimulateWithRudderCsvWritesAFiniteTimeSeries) {
  write_text(dir_ / "rudder.csv", "time_s,rudder_deg\n0,0\n5,0\n10,20\n30,20\n");
  const Result r =
      dissel("simulate " + ship("wigley.json") +
             " --speed-m-s 5 --rudder-csv rudder.csv --output-interval-s 1 --out out --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json_of(r)["samples"].get<int>(), 31);  // 0..30 s every 1 s: the CSV's last time
  EXPECT_EQ(entries(dir_ / "out"), std::vector<std::string>{"timeseries.csv"});
  std::istringstream csv(read_text(dir_ / "out" / "timeseries.csv"));
  std::string line, header;
  int rows = 0;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) {
      header = line;
      continue;
    }
    ++rows;
    std::string lower = line;
    for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
    EXPECT_EQ(lower.find("nan"), std::string::npos) << line;
    EXPECT_EQ(lower.find("inf"), std::string::npos) << line;
  }
  const std::string required =
      "time_s,x_m,y_m,heading_deg,drift_deg,roll_deg,pitch_deg,heave_m,u_m_s,v_m_s,r_deg_s,rudder_"
      "deg";
  EXPECT_EQ(header.substr(0, required.size()), required) << header;
  EXPECT_EQ(rows, 31);
}

TEST_F(CliTest, ExampleCaseFilesRun) {
  for (const char* name : {"5514-turning-35.json", "kvlcc2-zigzag-10.json"}) {
    SCOPED_TRACE(name);
    const Result r = dissel("simulate " + quoted(project_path(std::string("data/cases/") + name)) +
                            " --out " + name + "-out --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_GT(json_of(r)["samples"].get<int>(), 100);
    EXPECT_TRUE(fs::exists(dir_ / (std::string(name) + "-out") / "timeseries.csv"));
  }
}

// --- captive

TEST_F(CliTest, AddedMassOfTheWigleyDoubleBodyIsSymmetricAndPositive) {
  // (Under the sanitizers on the coarser Wigley mesh: support/hull_test_ships.h.)
  const Result r = dissel("added-mass " + quoted(hull_test_ship(dir_, "wigley.json")) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = json_of(r);
  const Json& a = j["added_mass"];
  ASSERT_EQ(a.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    ASSERT_EQ(a[i].size(), 6u);
    EXPECT_GT(a[i][i].get<double>(), 0.0);
    for (int k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(a[i][k].get<double>(), a[k][i].get<double>());
  }
  // A slender hull: sway added mass well above surge, surge a few per cent of the mass.
  const double mass = 2.85e6;
  EXPECT_GT(a[1][1].get<double>(), 10.0 * a[0][0].get<double>());
  EXPECT_GT(a[0][0].get<double>(), 0.005 * mass);
  EXPECT_LT(a[0][0].get<double>(), 0.1 * mass);
}

// The potential-flow hull's precompute cache (hydro/double_body_cache.h): a second process
// reads what the first solved and prints the same numbers; an entry that is corrupt,
// truncated or for another input is not used but solved again and rewritten; --no-cache
// touches no disk. Two coarse Wigley meshes (21 and 25 stations) stand for two ships.
TEST_F(CliTest, HullCacheIsReadBackCheckedAndRebuiltNeverTrustedByName) {
  auto wigley_file = [&](int stations, const std::string& name) {
    Json j = hull_test_ship_json("wigley.json");
    j["hull"]["wigley"]["stations"] = stations;
    j["hull"]["wigley"]["waterlines"] = 9;
    write_text(dir_ / name, j.dump(2));
    return quoted((dir_ / name).string());
  };
  const std::string a = wigley_file(21, "a.json"), b = wigley_file(25, "b.json");
  const fs::path cache = dir_ / "cache";
  auto added_mass = [&](const std::string& ship, const std::string& flags) {
    return dissel("added-mass " + ship + " --json " + flags);
  };
  auto only_entry = [&]() {
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(cache)) found.push_back(e.path());
    EXPECT_EQ(found.size(), 1u);
    return found.empty() ? fs::path() : found.front();
  };
  const std::string flags = "--cache-dir " + quoted(cache.string());

  const Result first = added_mass(a, flags);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.err.find("solving the double body"), std::string::npos) << first.err;
  const fs::path entry_a = only_entry();
  const Result second = added_mass(a, flags);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_NE(second.err.find("read from the cache"), std::string::npos) << second.err;
  EXPECT_EQ(second.out, first.out);  // every printed digit

  // A flipped byte in the middle of the solution: the checksum refuses it.
  std::string bytes = read_text(entry_a);
  const std::string good = bytes;
  bytes[bytes.size() / 2] = char(bytes[bytes.size() / 2] ^ 0x10);
  write_text(entry_a, bytes);
  const Result corrupt = added_mass(a, flags);
  ASSERT_EQ(corrupt.exit_code, 0) << corrupt.err;
  EXPECT_NE(corrupt.err.find("checksum mismatch"), std::string::npos) << corrupt.err;
  EXPECT_EQ(corrupt.out, first.out);
  const Result rewritten = added_mass(a, flags);  // the entry was written again
  EXPECT_NE(rewritten.err.find("read from the cache"), std::string::npos) << rewritten.err;
  EXPECT_EQ(rewritten.out, first.out);
  // Truncated (a process killed while copying it, a full disk): refused too.
  write_text(entry_a, good.substr(0, good.size() / 3));
  const Result truncated = added_mass(a, flags);
  EXPECT_NE(truncated.err.find("not used"), std::string::npos) << truncated.err;
  EXPECT_EQ(truncated.out, first.out);

  // The other ship's entry under this ship's name: a valid entry, for another key.
  const Result b_first = added_mass(b, flags);
  ASSERT_EQ(b_first.exit_code, 0) << b_first.err;
  fs::path entry_b;
  for (const auto& e : fs::directory_iterator(cache))
    if (e.path() != entry_a) entry_b = e.path();
  ASSERT_FALSE(entry_b.empty());
  fs::copy_file(entry_a, entry_b, fs::copy_options::overwrite_existing);
  const Result b_again = added_mass(b, flags);
  EXPECT_NE(b_again.err.find("computed for another input or program"), std::string::npos) << b_again.err;
  EXPECT_EQ(b_again.out, b_first.out);
  EXPECT_NE(b_first.out, first.out);

  // --no-cache: the same numbers, and no folder made.
  const fs::path unused = dir_ / "unused";
  const Result off = added_mass(a, "--no-cache --cache-dir " + quoted(unused.string()));
  ASSERT_EQ(off.exit_code, 0) << off.err;
  EXPECT_EQ(off.out, first.out);
  EXPECT_FALSE(fs::exists(unused));
}

TEST_F(CliTest, WaveResistancePanelModeIsReportedBesideMichell) {
  // The Wigley of data/ships at Fn 0.35: both source modes, C_w = R_w / (1/2 rho U^2 S).
  // (Under the sanitizers on the coarser Wigley mesh: support/hull_test_ships.h.)
  const std::string wigley = quoted(hull_test_ship(dir_, "wigley.json"));
  const Result m = dissel("wave-resistance " + wigley + " --froude 0.35 --json");
  const Result p = dissel("wave-resistance " + wigley + " --froude 0.35 --method panel --json");
  ASSERT_EQ(m.exit_code, 0) << m.err;
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const Json jm = json_of(m), jp = json_of(p);
  EXPECT_EQ(jp["method"], "panel");
  const double q_s = 0.5 * jp["density_kg_m3"].get<double>() * std::pow(jp["speed_m_s"].get<double>(), 2) *
                     jp["wetted_area_m2"].get<double>();
  EXPECT_NEAR(jp["cw"].get<double>(), jp["rw_N"].get<double>() / q_s, 1e-12);
  // Thickness raises the panel sources above Michell's (tests/hydro/kelvin_test.cpp), by tens
  // of per cent at B/L = 0.1, never by a factor of two.
  const double ratio = jp["cw"].get<double>() / jm["cw"].get<double>();
  EXPECT_GT(ratio, 1.0);
  EXPECT_LT(ratio, 2.0);
}

TEST_F(CliTest, PressureWritesVtkFilesAndRefusesAShipWithoutThePotentialFlowHull) {
  const Result bad = dissel("pressure " + ship("wigley.json") + " --speed-kn 10 --out out");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("/forces/hull/model"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "hull_pressure.vtk"));
  // The Wigley hull with the "dissel" hull force, written beside the test (under the
  // sanitizers on the coarser mesh: support/hull_test_ships.h).
  Json w = kUnderSanitizers ? hull_test_ship_json("wigley.json")
                            : Json::parse(read_text(project_path("data/ships/wigley.json")));
  w["forces"]["hull"] = {{"model", "dissel"}};
  write_text(dir_ / "wigley-dissel.json", w.dump(2));
  const Result r = dissel("pressure wigley-dissel.json --speed-kn 12 --drift-deg 3 --out out --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = json_of(r);
  // Drift to port (v > 0) gives a side force to starboard.
  EXPECT_LT(j["hull_force_kN"][1].get<double>(), 0.0);
  for (const char* f : {"hull_pressure.vtk", "waves.vtk"}) {
    const std::string text = read_text(dir_ / "out" / f);
    EXPECT_EQ(text.rfind("# vtk DataFile Version 3.0", 0), 0u) << f;
  }
  EXPECT_NE(read_text(dir_ / "out" / "hull_pressure.vtk").find("pressure_coefficient"), std::string::npos);
}

TEST_F(CliTest, Captive5514DataGivesSevenFiniteRuns) {
  const std::string cases = shared_data_path("5514_captive.csv");
  DISSEL_REQUIRE_FILE(cases);
  // Runs 1100 and 1153 set the rudder to 39.7 and 39.8 deg, beyond the ship file's 35 deg stop.
  // (Under the sanitizers on the coarser 5514 mesh: support/hull_test_ships.h.)
  const Result r = dissel("captive " + quoted(hull_test_ship(dir_, "5514.json")) + " --cases " + quoted(cases) +
                          " --max-rudder-deg 40 --json --out out");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json runs = json_of(r)["runs"];
  ASSERT_EQ(runs.size(), 7u);
  EXPECT_EQ(runs[0]["run"], "1022");
  EXPECT_EQ(runs[6]["run"], "1279");
  for (const Json& run : runs) {
    for (const char* key : {"surge_kN", "sway_kN", "yaw_kNm", "roll_kNm", "propeller_rps",
                            "surge_measured_kN", "roll_measured_kNm", "sway_error_pct"}) {
      ASSERT_TRUE(run.contains(key) && run[key].is_number()) << key << " in " << run.dump();
      EXPECT_TRUE(std::isfinite(run[key].get<double>())) << key << " in " << run.dump();
    }
  }
  EXPECT_DOUBLE_EQ(runs[3]["sway_measured_kN"].get<double>(), 983.0);  // run 1030
  const std::string written = read_text(dir_ / "out" / "captive.csv");
  EXPECT_NE(
      written.find("run,beta_deg,delta_deg,heel_deg,speed_kn,yaw_rate_deg_s,surge_kN,sway_kN,yaw_kNm,roll_kNm"),
      std::string::npos);
  EXPECT_NE(written.find("sway_error_pct"), std::string::npos);
}

TEST_F(CliTest, CaptiveRudderBeyondItsStopNamesTheCell) {
  write_text(dir_ / "cases.csv",
             "run,beta_deg,delta_deg,heel_deg,speed_kn\n1,0,10,0,10\n2,0,39.7,0,10\n");
  const Result r = dissel("captive " + ship("wigley.json") + " --cases cases.csv --out out");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("line 3, column delta_deg"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(CliTest, CaptiveBadCellsAndColumnsAreNamed) {
  struct Case {
    std::string csv, expected;
  };
  const std::vector<Case> bad = {
      {"run,beta_deg,delta_deg,heel_deg\n1,0,0,0\n", "speed_kn"},
      {"run,beta_deg,delta_deg,heel_deg,speed_kn\n1,four,0,0,10\n", "line 2, column beta_deg"},
      {"run,beta_deg,delta_deg,heel_deg,speed_kn\n1,0,0,0,0\n", "line 2, column speed_kn"},
      {"run,beta_deg,delta_deg,heel_deg,speed_kn\n1,90,0,0,10\n", "line 2, column beta_deg"},
      {"run,beta_deg,delta_deg,heel_deg,speed_kn\n1,0,0,-60,10\n", "line 2, column heel_deg"},
  };
  for (const Case& c : bad) {
    write_text(dir_ / "cases.csv", c.csv);
    const Result r = dissel("captive " + ship("wigley.json") + " --cases cases.csv");
    EXPECT_EQ(r.exit_code, 2) << c.csv << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.csv << r.err;
  }
}

// The file's signs (docs/captive.md): beta positive is the ship moving to starboard, so the
// flow meets the hull and rudder from starboard and pushes them to port (sway > 0); that
// side force acts below the centre of gravity, heeling the ship port side up, which the file
// writes as a negative roll moment. A positive rudder pushes the stern to port: sway > 0,
// yaw < 0 (bow to starboard).
TEST_F(CliTest, CaptiveSignsFollowTheDataFile) {
  write_text(dir_ / "cases.csv",
             "run,beta_deg,delta_deg,heel_deg,speed_kn\ndrift,8,0,0,12\nrudder,0,20,0,12\n");
  const Result r = dissel("captive " + ship("wigley.json") + " --cases cases.csv --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json runs = json_of(r)["runs"];
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_GT(runs[0]["sway_kN"].get<double>(), 0.0) << runs[0].dump();
  EXPECT_LT(runs[0]["roll_kNm"].get<double>(), 0.0) << runs[0].dump();
  EXPECT_GT(runs[1]["sway_kN"].get<double>(), 0.0) << runs[1].dump();
  EXPECT_LT(runs[1]["yaw_kNm"].get<double>(), 0.0) << runs[1].dump();
  EXPECT_FALSE(runs[0].contains("sway_error_pct"));  // no measured columns, no comparison
}

// --- invert

// The data rows of a CSV the program wrote ('#' comment lines skipped), by column name.
std::vector<std::map<std::string, double>> csv_rows(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> names;
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (names.empty()) {
      names = cells;
      continue;
    }
    std::map<std::string, double> row;
    for (std::size_t i = 0; i < cells.size() && i < names.size(); ++i) row[names[i]] = std::stod(cells[i]);
    rows.push_back(row);
  }
  return rows;
}

// The 5514 as its ship file is (potential-flow hull): the program simulates a 40 s track
// under a known rudder history, then inverts it. Checks the four files, the summary and that
// the rudder comes back. The process builds the 5514 hull (scripts/test.sh keeps it out of
// the sanitizer stage). The smoothing weight is given (a light one, for a noise-free track),
// so one solve runs, not the search.
TEST_F(CliTest, Invert5514RecoversTheRudderOfASimulatedTrack) {
  const Result sim = simulate_5514_step_track();
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const Result r = dissel("invert " + ship("5514.json") +
                          " --track sim/timeseries.csv --speed-kn 18 --noise-m 0.05 --smoothing-weight 3 "
                          "--out inv --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> files = entries(dir_ / "inv");
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"residuals.csv", "rudder.csv", "summary.json", "track.csv"}));
  const Json s = json_of(r);
  EXPECT_EQ(Json::parse(read_text(dir_ / "inv" / "summary.json")), s);  // --json prints the file
  const std::string status = s["status"].get<std::string>();
  EXPECT_TRUE(status == "ok" || status == "poorly_determined") << status;
  EXPECT_TRUE(s["stopping"] == "tolerance" || s["stopping"] == "stall_rule") << s["termination"];
  EXPECT_EQ(s["converged"].get<bool>(), s["stopping"] == "tolerance") << s["termination"];
  EXPECT_EQ(s["smoothing_choice"].get<std::string>(), "given");
  EXPECT_EQ(s["outliers"].get<int>(), 0);
  // A noise-free track: the re-simulation follows it well inside the stated 0.05 m.
  EXPECT_LT(s["rms_track_error_m"].get<double>(), 0.05);

  const auto knots = csv_rows(read_text(dir_ / "inv" / "rudder.csv"));
  ASSERT_EQ(knots.size(), s["knots"].get<std::size_t>());
  const auto truth = csv_rows(read_text(dir_ / "sim" / "timeseries.csv"));
  ASSERT_EQ(truth.size(), 41u);
  // The actual rudder (through the steering gear) at each knot, against the inverse, the
  // last 10 s left out (there the rudder has barely acted on any fix).
  double sum = 0;
  int n = 0;
  for (const auto& k : knots) {
    const double t = k.at("time_s");
    EXPECT_LE(k.at("rudder_lo_deg"), k.at("rudder_deg"));
    EXPECT_GE(k.at("rudder_hi_deg"), k.at("rudder_deg"));
    if (t > 30.0) continue;
    const std::size_t i = std::size_t(std::floor(t));
    const double w = t - double(i);
    const double actual =
        (1 - w) * truth[i].at("rudder_deg") + (i + 1 < truth.size() ? w * truth[i + 1].at("rudder_deg") : 0.0);
    sum += (k.at("rudder_deg") - actual) * (k.at("rudder_deg") - actual);
    ++n;
  }
  ASSERT_GT(n, 10);
  const double rms = std::sqrt(sum / n);
  std::cout << "5514 CLI inverse: rudder RMS error " << rms << " deg over " << n << " knots, track RMS "
            << s["rms_track_error_m"].get<double>() << " m, " << s["iterations"].get<int>() << " iterations\n";
  EXPECT_LT(rms, 1.0);  // measured 0.33 deg (docs/inverse.md), with a margin; the history steps 10 deg
  const auto track = csv_rows(read_text(dir_ / "inv" / "track.csv"));
  EXPECT_EQ(track.size(), truth.size());
}

// The priors through the program: the 40 s 5514 track of the test above (a 10 deg step from a
// straight approach), inverted with the held prior and the approach amidships, the weight given
// (a noise-free track: the discrepancy principle would flatten it, see docs/inverse.md; 10 /rad:
// at 3 /rad the knots' 95 % band is +-20 deg and the fit stops within the noise on an
// oscillating history, status "poorly_determined"); the summary says which priors ran. Then
// the same with the noise overstated and the weight left to the search, which flattens the
// history away from the given first angle: a warning says so and the status is not "ok". Bad values of the new options are refused, naming the option.
TEST_F(CliTest, Invert5514WithTheHeldPriorAndAKnownFirstAngle) {
  const Result sim = simulate_5514_step_track();
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const Result r = dissel("invert " + ship("5514.json") +
                          " --track sim/timeseries.csv --speed-kn 18 --noise-m 0.05 --rudder-prior held "
                          "--initial-rudder-deg 0 --smoothing-weight 10 --out inv --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json s = json_of(r);
  EXPECT_EQ(s["rudder_prior"].get<std::string>(), "held");
  EXPECT_TRUE(s["steady_start"].get<bool>());
  EXPECT_EQ(s["initial_rudder_deg"].get<double>(), 0.0);
  EXPECT_TRUE(s["stopping"] == "tolerance" || s["stopping"] == "stall_rule") << s["termination"];
  EXPECT_EQ(s["converged"].get<bool>(), s["stopping"] == "tolerance") << s["termination"];
  const auto knots = csv_rows(read_text(dir_ / "inv" / "rudder.csv"));
  ASSERT_EQ(knots.size(), 21u);
  for (const auto& k : knots) {
    const double t = k.at("time_s");
    if (t <= 4.0) {
      EXPECT_NEAR(k.at("rudder_deg"), 0.0, 0.5) << "at " << t << " s";  // the approach
    }
    if (t >= 12.0 && t <= 34.0) {
      EXPECT_NEAR(k.at("rudder_deg"), 10.0, 0.5) << "at " << t << " s";  // the hold
    }
  }

  const Result flat = dissel("invert " + ship("5514.json") +
                             " --track sim/timeseries.csv --speed-kn 18 --noise-m 0.05 --rudder-prior held "
                             "--initial-rudder-deg 0 --out flat --json");
  ASSERT_EQ(flat.exit_code, 0) << flat.err;
  const Json f = json_of(flat);
  EXPECT_NE(f["status"].get<std::string>(), "ok");
  bool warned = false;
  for (const auto& w : f["warnings"]) warned = warned || w.get<std::string>().find("given initial angle") != std::string::npos;
  EXPECT_TRUE(warned) << f["warnings"].dump();

  const Result bad_prior = dissel("invert " + ship("5514.json") +
                                  " --track sim/timeseries.csv --speed-kn 18 --rudder-prior stepwise --out bad");
  EXPECT_EQ(bad_prior.exit_code, 2);
  EXPECT_NE(bad_prior.err.find("--rudder-prior"), std::string::npos) << bad_prior.err;
  const Result bad_angle = dissel("invert " + ship("5514.json") +
                                  " --track sim/timeseries.csv --speed-kn 18 --initial-rudder-deg 120 --out bad");
  EXPECT_EQ(bad_angle.exit_code, 2);
  EXPECT_NE(bad_angle.err.find("--initial-rudder-deg"), std::string::npos) << bad_angle.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "bad"));
}

}  // namespace
// --- calibrate: the status and the exit code say whether the optimiser met its tolerance

TEST_F(CliTest, CalibrateExitsNonZeroWhenTheBudgetRunsOut) {
  auto campaign = [&](int budget, bool accept) {
    Json c = Json::parse(read_text(project_path("calibration/kvlcc2.json")));
    c["ship"] = project_path("data/ships/kvlcc2-l7.json");
    c["constants"].erase(2);  // k_s: no effect on the MMG rudder
    c["optimizer"] = {{"global", "none"}, {"local", "LN_BOBYQA"}, {"local_evaluations", budget}, {"threads", 1}};
    if (accept) c["optimizer"]["accept_budget_exhausted"] = true;
    c["statistics"] = {{"interval_basis", "stated"}, {"cross_validation", "none"}};
    write_text(dir_ / "c.json", c.dump());
  };
  campaign(4, false);
  Result r = dissel("calibrate c.json --out short --no-checkpoint");
  EXPECT_EQ(r.exit_code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("budget_exhausted"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("evaluation budget ran out"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_ / "short/ship-calibrated.json"));
  EXPECT_EQ(Json::parse(read_text(dir_ / "short/summary.json"))["status"], "budget_exhausted");

  campaign(4, true);
  r = dissel("calibrate c.json --out accepted --no-checkpoint");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("accepts an exhausted budget"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir_ / "accepted/ship-calibrated.json"));

  campaign(400, false);
  r = dissel("calibrate c.json --out full --no-checkpoint");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const Json s = Json::parse(read_text(dir_ / "full/summary.json"));
  EXPECT_EQ(s["status"], "converged");
  EXPECT_EQ(s["stages"][0]["converged"], true);
  EXPECT_LT(s["stages"][0]["evaluations"].get<int>(), 400);

  // Predictions with intervals from the calibration's covariance (issue 16).
  r = dissel("turning full/ship-calibrated.json --speed-m-s 1.1725 --rudder-deg -35 --calibration full/summary.json --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json t = json_of(r);
  const double td = t["tactical_diameter_lpp"].get<double>();
  const Json band = t["intervals_95"]["tactical_diameter_lpp"];
  ASSERT_TRUE(band.is_array()) << t.dump();
  EXPECT_LT(band[0].get<double>(), td);
  EXPECT_GT(band[1].get<double>(), td);
  EXPECT_LT(band[1].get<double>() - band[0].get<double>(), 0.5 * td);
  EXPECT_NE(t["interval_basis"].get<std::string>().find("not model error"), std::string::npos);
  r = dissel("zigzag full/ship-calibrated.json --speed-m-s 1.1725 --rudder-deg 20 --heading-deg 20 --calibration full/summary.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("first overshoot"), std::string::npos);
  EXPECT_NE(r.out.find("["), std::string::npos) << r.out;
  // A summary of a fit that did not converge gives no intervals: refused, naming its status.
  r = dissel("turning " + ship("kvlcc2-l7.json") + " --speed-m-s 1.1725 --rudder-deg -35 --calibration short/summary.json");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.err.find("short/summary.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("budget_exhausted"), std::string::npos) << r.err;
}

// --- sweeps (manoeuvres/sweep.h, docs/sweep.md), on the KVLCC2's MMG model: 10 ms a case

// The rows of a sweep.csv below its '#' header lines: the column names, then one map a row.
std::vector<std::map<std::string, std::string>> sweep_rows(const fs::path& csv, std::vector<std::string>* columns = nullptr) {
  std::istringstream in(read_text(csv));
  std::vector<std::string> names;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& line) {
    std::vector<std::string> cells(1);
    bool quote = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quote && c == '"' && i + 1 < line.size() && line[i + 1] == '"') cells.back() += '"', ++i;
      else if (c == '"') quote = !quote;
      else if (c == ',' && !quote) cells.emplace_back();
      else cells.back() += c;
    }
    return cells;
  };
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = split(line);
    if (names.empty()) {
      names = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i) row[names[i]] = cells[i];
    EXPECT_EQ(cells.size(), names.size()) << line;
    rows.push_back(row);
  }
  if (columns) *columns = names;
  return rows;
}

std::string kvlcc2_sweep(const std::string& ship, const std::string& rest) {
  return R"({"ship": )" + Json(ship).dump() + ", " + rest + "}";
}

// Each row of a turning and a zigzag sweep is what the single command prints for that case,
// to the last digit (the tables write the shortest text that reads back the same double).
TEST_F(CliTest, SweepCasesEqualTheSingleCommands) {
  const std::string ship = project_path("data/ships/kvlcc2-l7.json");
  write_text(dir_ / "turning.json",
             kvlcc2_sweep(ship, R"("manoeuvre": "turning", "settings": {"duration_s": 250},
               "axes": {"speed_m_s": [1.0, 1.179], "rudder_deg": [-35, 20]},
               "outputs": ["advance_lpp", "tactical_diameter_m", "steady_turning_diameter_lpp", "time_to_90_s"])"));
  const Result t = dissel("sweep turning.json --out t --json --quiet");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  std::vector<std::string> columns;
  const auto rows = sweep_rows(dir_ / "t" / "sweep.csv", &columns);
  EXPECT_EQ(columns, (std::vector<std::string>{"case", "speed_m_s", "rudder_deg", "advance_lpp", "tactical_diameter_m",
                                               "steady_turning_diameter_lpp", "time_to_90_s", "status", "message"}));
  ASSERT_EQ(rows.size(), 4u);
  const std::vector<std::pair<std::string, std::string>> cases = {{"1.0", "-35"}, {"1.0", "20"}, {"1.179", "-35"}, {"1.179", "20"}};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(rows[i].at("speed_m_s"), cases[i].first);
    EXPECT_EQ(rows[i].at("rudder_deg"), cases[i].second);
    EXPECT_EQ(rows[i].at("status"), "ok");
    const Result single = dissel("turning " + quoted(ship) + " --speed-m-s " + cases[i].first + " --rudder-deg " +
                                 cases[i].second + " --duration-s 250 --json");
    ASSERT_EQ(single.exit_code, 0) << single.err;
    const Json j = json_of(single);
    for (const char* k : {"advance_lpp", "tactical_diameter_m", "steady_turning_diameter_lpp", "time_to_90_s"})
      EXPECT_EQ(std::stod(rows[i].at(k)), j[k].get<double>()) << k;
    // The case file holds the whole result of the command.
    const Json stored = Json::parse(read_text(dir_ / "t" / "cases" / ("0000" + std::to_string(i) + ".json")));
    EXPECT_EQ(stored["result"], j);
  }
  // The axes in the file's order (check_deg before rudder_deg), the last one fastest.
  write_text(dir_ / "zigzag.json", kvlcc2_sweep(ship, R"("manoeuvre": "zigzag", "settings": {"speed_m_s": 1.179},
               "axes": {"check_deg": [10, 20], "rudder_deg": [10, 20]}, "outputs": ["first_overshoot_deg", "second_overshoot_deg"])"));
  const Result z = dissel("sweep zigzag.json --out z --threads 1 --quiet");
  ASSERT_EQ(z.exit_code, 0) << z.err;
  const auto zrows = sweep_rows(dir_ / "z" / "sweep.csv", &columns);
  EXPECT_EQ(columns[1], "check_deg");
  ASSERT_EQ(zrows.size(), 4u);
  for (const auto& row : zrows) {
    const Result single = dissel("zigzag " + quoted(ship) + " --speed-m-s 1.179 --rudder-deg " + row.at("rudder_deg") +
                                 " --heading-deg " + row.at("check_deg") + " --json");
    ASSERT_EQ(single.exit_code, 0) << single.err;
    const Json j = json_of(single);
    EXPECT_EQ(std::stod(row.at("first_overshoot_deg")), j["first_overshoot_deg"].get<double>());
    EXPECT_EQ(std::stod(row.at("second_overshoot_deg")), j["second_overshoot_deg"].get<double>());
  }
  EXPECT_EQ(zrows[1].at("check_deg"), "10");
  EXPECT_EQ(zrows[1].at("rudder_deg"), "20");
}

// A second run skips every case whose stored file is valid for it, leaving the file as it
// was, and redoes a missing, truncated or foreign one; a changed ship file redoes them all.
TEST_F(CliTest, SweepResumesWhereItStoppedAndRedoesStaleCases) {
  Json ship = Json::parse(read_text(project_path("data/ships/kvlcc2-l7.json")));
  write_text(dir_ / "ship.json", ship.dump(2));
  write_text(dir_ / "s.json", kvlcc2_sweep("ship.json", R"("manoeuvre": "turning",
               "settings": {"speed_m_s": 1.179, "duration_s": 200},
               "axes": {"/rudders/0/area_m2": [0.045, 0.0539, 0.065], "rudder_deg": [-35, 35]})"));
  const Result first = dissel("sweep s.json --out o --json --quiet");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_EQ(json_of(first)["computed"], 6);
  const std::string table = read_text(dir_ / "o" / "sweep.csv");
  const fs::path cases = dir_ / "o" / "cases";
  const std::string kept0 = read_text(cases / "00000.json");
  const auto time0 = fs::last_write_time(cases / "00000.json");
  fs::remove(cases / "00001.json");
  const std::string two = read_text(cases / "00002.json");
  write_text(cases / "00002.json", two.substr(0, two.size() / 2));  // a write cut short
  Json three = Json::parse(read_text(cases / "00003.json"));
  three["sweep_key"] = "0123456789abcdef";  // another program's or sweep's
  three["result"]["advance_lpp"] = 99.0;
  write_text(cases / "00003.json", three.dump());
  const Result second = dissel("sweep s.json --out o --json --quiet");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(json_of(second)["computed"], 3);
  EXPECT_EQ(json_of(second)["reused"], 3);
  EXPECT_EQ(read_text(cases / "00000.json"), kept0);
  EXPECT_EQ(fs::last_write_time(cases / "00000.json"), time0);
  EXPECT_EQ(read_text(dir_ / "o" / "sweep.csv"), table);
  EXPECT_EQ(entries(cases).size(), 6u) << "no temporary file left";
  // The ship file changed (the same name): every case is redone, and the table follows.
  ship["mass"]["mass_kg"] = 3400.0;
  write_text(dir_ / "ship.json", ship.dump(2));
  const Result third = dissel("sweep s.json --out o --json --quiet");
  ASSERT_EQ(third.exit_code, 0) << third.err;
  EXPECT_EQ(json_of(third)["computed"], 6);
  EXPECT_NE(read_text(dir_ / "o" / "sweep.csv"), table);
}

// A case that fails (here the ship capsizes: a GM of 0.1 mm in a 35 deg turn) is recorded
// with its error and does not stop the others; the exit code says that one failed.
TEST_F(CliTest, SweepRecordsAFailedCaseAndRunsTheOthers) {
  write_text(dir_ / "s.json", kvlcc2_sweep(project_path("data/ships/kvlcc2-l7.json"), R"("manoeuvre": "turning",
               "settings": {"speed_m_s": 1.179, "rudder_deg": 35, "duration_s": 200},
               "axes": {"/forces/hydrostatics/gm_transverse_m": [0.0001, 0.125]}, "outputs": ["advance_lpp", "steady_heel_deg"])"));
  const Result r = dissel("sweep s.json --out o --json --quiet");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_NE(r.err.find("1 of 2 cases failed"), std::string::npos) << r.err;
  const auto rows = sweep_rows(dir_ / "o" / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("status"), "failed");
  EXPECT_NE(rows[0].at("message").find("capsized"), std::string::npos) << rows[0].at("message");
  EXPECT_EQ(rows[0].at("advance_lpp"), "");
  EXPECT_EQ(rows[1].at("status"), "ok");
  EXPECT_GT(std::stod(rows[1].at("advance_lpp")), 2.0);
  const Json summary = Json::parse(read_text(dir_ / "o" / "sweep.json"));
  EXPECT_EQ(summary["cases_failed"], 1);
  EXPECT_EQ(summary["cases"][0]["status"], "failed");
}

// Bad sweep files stop before anything runs: exit 2, the file and the place named, no folder.
TEST_F(CliTest, SweepBadInputNamesTheFileAndThePlaceAndWritesNothing) {
  const std::string ship = project_path("data/ships/kvlcc2-l7.json");
  const std::string turn = R"("manoeuvre": "turning", "settings": {"speed_m_s": 1.179}, )";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {turn + R"("axes": {"speed": [1.0], "rudder_deg": [35]})", "/axes/speed: expected an axis named"},
      {turn + R"("axes": {"rudder_deg": []})", "/axes/rudder_deg: expected a non-empty array"},
      {turn + R"("axes": {"rudder_deg": [35, 40]})", "/axes/rudder_deg/1"},
      {turn + R"("axes": {"rudder_deg": [35], "speed_m_s": [1.0]})", "each setting either in \"settings\" or in \"axes\""},
      {turn + R"("axes": {"rudder_deg": [35], "speed_kn": [10]})", "the approach speed once"},
      {turn + R"("axes": {"rudder_deg": [35], "check_deg": [10]})", "check_deg only for a zigzag"},
      {turn + R"("axes": {"rudder_deg": [35]}, "outputs": ["advance"])", "/outputs/0: expected a key of the turning result"},
      {turn + R"("axes": {"rudder_deg": [35], "/rudders/3/area_m2": [0.05]})", "expected a pointer to a value of"},
      {turn + R"("axes": {"rudder_deg": [35], "/forces/hydrostatics/gm_transverse_m": [0.1, -0.05]})",
       "(/forces/hydrostatics/gm_transverse_m = -0.05): /forces/hydrostatics/gm_transverse_m: expected a positive"},
      {R"("manoeuvre": "zigzag", "settings": {"speed_m_s": 1.179}, "axes": {"rudder_deg": [10]})", "check_deg in settings or axes"},
      {turn + R"("axes": {"rudder_deg": [35],})", "line "},
  };
  for (const auto& [body, message] : bad) {
    SCOPED_TRACE(body);
    write_text(dir_ / "s.json", kvlcc2_sweep(ship, body));
    const Result r = dissel("sweep s.json --out o");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("s.json"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "o"));
  }
  const Result no_out = dissel("sweep s.json");
  EXPECT_EQ(no_out.exit_code, 2);
  EXPECT_NE(no_out.err.find("--out"), std::string::npos) << no_out.err;
}

// A report campaign as the manoeuvre: one report per ship variant under reports/, each the
// report `dissel report` writes for that ship (here the declared rudder area against the
// campaign run as it is), the outputs read by JSON pointer; a rerun reuses a case only with
// its report folder; bad report sweeps stop before anything runs.
TEST_F(CliTest, SweepOfAReportCampaignIsOneReportPerVariant) {
  const std::string campaign = project_path("data/campaigns/kvlcc2-l7.json");
  const std::string body = R"({"manoeuvre": "report", "campaign": )" + Json(campaign).dump() + R"(,
    "axes": {"/rudders/0/area_m2": [0.045, 0.0539]},
    "outputs": ["/imo/overall", "/manoeuvres/1/measures/tactical_diameter_lpp", "/no/such/value"]})";
  write_text(dir_ / "s.json", body);
  const Result r = dissel("sweep s.json --out o --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json_of(r)["computed"], 2);
  const auto rows = sweep_rows(dir_ / "o" / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  const Result single = dissel("report " + quoted(campaign) + " --out single");
  ASSERT_EQ(single.exit_code, 0) << single.err;
  const Json alone = Json::parse(read_text(dir_ / "single" / "report.json"));
  const Json declared = Json::parse(read_text(dir_ / "o" / "reports" / "00001" / "report.json"));
  const Json smaller = Json::parse(read_text(dir_ / "o" / "reports" / "00000" / "report.json"));
  for (const char* key : {"manoeuvres", "imo", "summary"}) {
    Json a = alone[key], b = declared[key];
    if (a.is_array())
      for (std::size_t i = 0; i < a.size(); ++i) a[i].erase("seconds"), b[i].erase("seconds");
    EXPECT_EQ(a, b) << key;
  }
  const double td = declared["manoeuvres"][1]["measures"]["tactical_diameter_lpp"].get<double>();
  EXPECT_EQ(std::stod(rows[1].at("/manoeuvres/1/measures/tactical_diameter_lpp")), td);
  EXPECT_EQ(rows[1].at("/imo/overall"), declared["imo"]["overall"].get<std::string>());
  EXPECT_EQ(rows[1].at("/no/such/value"), "");
  // The smaller rudder turns wider (the MMG rudder force scales with its area).
  EXPECT_GT(smaller["manoeuvres"][1]["measures"]["tactical_diameter_lpp"].get<double>(), td + 0.05);
  // A rerun reuses both; without its report folder a case is run again.
  fs::remove_all(dir_ / "o" / "reports" / "00000");
  const Result again = dissel("sweep s.json --out o --json --quiet");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(json_of(again)["computed"], 1);
  EXPECT_EQ(json_of(again)["reused"], 1);
  EXPECT_TRUE(fs::is_regular_file(dir_ / "o" / "reports" / "00000" / "report.html"));

  const std::string head = R"({"manoeuvre": "report", "campaign": )" + Json(campaign).dump() + ", ";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {head + R"("axes": {"rudder_deg": [10]}, "outputs": ["/imo/overall"]})", "/axes/rudder_deg: expected a JSON pointer into the ship file"},
      {head + R"("axes": {"/rudders/0/area_m2": [0.05]}, "outputs": ["imo"]})", "/outputs/0: expected a JSON pointer into report.json"},
      {head + R"("axes": {"/rudders/0/area_m2": [0.05]}})", "/outputs: expected the required key"},
      {head + R"("ship": "x.json", "axes": {"/rudders/0/area_m2": [0.05]}, "outputs": ["/imo"]})", "/ship: expected no ship for a report campaign"},
      {head + R"("axes": {"/rudders/0/max_angle_deg": [30]}, "outputs": ["/imo"]})", "rudder_deg"},
      {R"({"manoeuvre": "report", "campaign": "none.json", "axes": {"/mass/mass_kg": [1]}, "outputs": ["/imo"]})", "none.json"},
  };
  for (const auto& [text, message] : bad) {
    SCOPED_TRACE(text);
    write_text(dir_ / "b.json", text);
    const Result b = dissel("sweep b.json --out bo");
    EXPECT_EQ(b.exit_code, 2);
    EXPECT_NE(b.err.find(message), std::string::npos) << b.err;
    EXPECT_FALSE(fs::exists(dir_ / "bo"));
  }
}

// A report campaign on a calibration is a calibration per variant: the sweep's value is set in
// the calibration's ship after its overrides, and the fit starts from it. A twin time series
// of the MMG KVLCC2 (a 20/20 zigzag, f_alpha 2.747 with its rudder of 0.0539 m^2) fitted on
// a ship whose rudder is 0.06 m^2: the MMG rudder force goes with A_R f_alpha only, so the fit
// must find f_alpha = 2.747 x 0.0539 / 0.06 = 2.4677.
TEST_F(CliTest, SweepOfAReportOnACalibrationRefitsEachVariant) {
  const std::string ship = project_path("data/ships/kvlcc2-l7.json");
  const Result zz = dissel("zigzag " + quoted(ship) + " --speed-m-s 1.1725 --rudder-deg 20 --heading-deg 20 --duration-s 60 "
                           "--integrator rk4 --time-step-s 0.05 --output-interval-s 0.5 --out zz");
  ASSERT_EQ(zz.exit_code, 0) << zz.err;
  write_text(dir_ / "cal.json", R"({"ship": )" + Json(ship).dump() + R"(,
    "constants": [{"name": "/forces/rudder/mmg/f_alpha", "lower": 1.5, "upper": 4.5, "start": 2.0}],
    "data": [{"type": "time_series", "name": "twin zigzag", "file": "zz/timeseries.csv", "speed_m_s": 1.1725,
              "time_step_s": 0.05, "output_interval_s": 0.5, "channels": {"heading_deg": 0.1, "x_m": 0.02, "y_m": 0.02}}],
    "optimizer": {"global": "none", "local": "LN_BOBYQA", "local_evaluations": 80},
    "statistics": {"interval_basis": "stated", "cross_validation": "none"}})");
  write_text(dir_ / "campaign.json", R"({"name": "refit per rudder area", "calibration": "cal.json"})");
  write_text(dir_ / "s.json", R"({"manoeuvre": "report", "campaign": "campaign.json",
    "axes": {"/rudders/0/area_m2": [0.0539, 0.06]},
    "outputs": ["/calibration/constants/0/value", "/time_series/0/after/rms_heading_error_deg"]})");
  const Result r = dissel("sweep s.json --out o --threads 1 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = sweep_rows(dir_ / "o" / "sweep.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NEAR(std::stod(rows[0].at("/calibration/constants/0/value")), 2.747, 0.01);
  EXPECT_NEAR(std::stod(rows[1].at("/calibration/constants/0/value")), 2.747 * 0.0539 / 0.06, 0.01);
  for (const auto& row : rows) EXPECT_LT(std::stod(row.at("/time_series/0/after/rms_heading_error_deg")), 0.3);
  // The variant's ship is the one the report shows.
  const Json second = Json::parse(read_text(dir_ / "o" / "reports" / "00001" / "report.json"));
  EXPECT_EQ(second["ship"]["rudders"][0]["area_m2"], 0.06) << second["ship"]["rudders"].dump();
}

#ifdef DISSEL_MPIEXEC
// On two MPI ranks the cases are shared out and the tables are those of one process, byte
// for byte.
TEST_F(CliTest, SweepOnTwoMpiRanksEqualsOneProcess) {
  write_text(dir_ / "s.json", kvlcc2_sweep(project_path("data/ships/kvlcc2-l7.json"), R"("manoeuvre": "turning",
               "settings": {"duration_s": 200},
               "axes": {"speed_m_s": [0.9, 1.0, 1.1, 1.179], "/rudders/0/area_m2": [0.045, 0.0539, 0.065],
                        "rudder_deg": [-35, 35]})"));
  const Result one = dissel("sweep s.json --out one --threads 1 --quiet");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  // As root (CI), Open MPI's launcher asks for these two variables.
  const std::string mpi = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + quoted(DISSEL_MPIEXEC) +
                          " --oversubscribe -np 2";
  const Result two = dissel("sweep s.json --out two --json", mpi);
  ASSERT_EQ(two.exit_code, 0) << two.out << two.err;
  const Json j = json_of(two);
  EXPECT_EQ(j["processes"], 2);
  EXPECT_EQ(j["computed"], 24);
  EXPECT_EQ(read_text(dir_ / "two" / "sweep.csv"), read_text(dir_ / "one" / "sweep.csv"));
  for (int i = 0; i < 24; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "%05d.json", i);
    EXPECT_EQ(read_text(dir_ / "two" / "cases" / name), read_text(dir_ / "one" / "cases" / name)) << name;
  }
  // How the cases were shared (not asserted: a loaded machine may start one rank late).
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = two.err.find(what); at != std::string::npos; at = two.err.find(what, at + 1)) ++n;
    return n;
  };
  std::cerr << "cases run by rank 0: " << count("[rank 0]: case") << ", by rank 1: " << count("[rank 1]: case") << "\n";
  EXPECT_EQ(count("[rank 0]: case") + count("[rank 1]: case"), 24u) << two.err;
}
#endif

}  // namespace dissel::test
