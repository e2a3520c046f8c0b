// Calibration (issue 6): interval coverage on a closed-form problem and on a twin
// experiment with the KVLCC2, identifiability flags, bad input, checkpoint replay and
// determinism.
#include <gtest/gtest.h>

#include <sstream>

#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <array>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <Eigen/Dense>

#include "dissel/core/interpolation.h"
#include "dissel/calibration/campaign.h"
#include "dissel/calibration/fit.h"
#include "dissel/core/error.h"
#include "dissel/inverse/inverse.h"
#include "dissel/io/csv.h"
#include "dissel/io/ship_file.h"
#include "dissel/manoeuvres/captive_signs.h"
#include "dissel/manoeuvres/manoeuvres.h"
#include "dissel/manoeuvres/measures.h"
#include "support/hull_test_ships.h"
#include "support/test_util.h"

namespace dissel::calibration {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// Portable standard normal draws (Box-Muller on raw 64-bit draws).
struct Normal {
  std::mt19937_64 rng;
  explicit Normal(std::uint64_t seed) : rng(seed) {}
  double uniform() { return (double(rng() >> 11) + 0.5) * 0x1.0p-53; }
  double operator()() {
    const double u = uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * 3.14159265358979323846 * v);
  }
};

// y(t) = a exp(-b t) at 8 times, sigma 0.05: a cheap nonlinear least-squares problem.
Problem decay_problem(double a, double b, double sigma, Normal& noise) {
  Problem p;
  p.constants = {{"a", 0.1, 5.0, 1.0}, {"b", 0.01, 3.0, 0.5}};
  for (int i = 0; i < 8; ++i) {
    const double t = 0.5 * i;
    Measurement m;
    m.dataset = "decay";
    m.case_name = std::string("t").append(std::to_string(i));  // (GCC 12 warns falsely on "t" + string)
    m.quantity = "y";
    m.measured = a * std::exp(-b * t) + sigma * noise();
    m.uncertainty = sigma;
    m.group = i;
    p.measurements.push_back(m);
    p.groups.push_back(m.case_name);
  }
  p.predict = [](const std::vector<double>& th) {
    Prediction pr;
    pr.ok = true;
    for (int i = 0; i < 8; ++i) pr.values.push_back(th[0] * std::exp(-th[1] * 0.5 * i));
    return pr;
  };
  p.fingerprint = "decay";
  return p;
}

FitOptions quiet_local() {
  FitOptions o;
  o.global_algorithm = "none";
  o.local_evaluations = 400;
  o.xtol_rel = 1e-9;
  o.cross_validation = "none";
  return o;
}

// "converged" only where the optimiser met its tolerance (issue 16): the same problem with
// a budget too small for BOBYQA to meet xtol is "budget_exhausted", with a warning naming
// the stage, and its leave-one-out refits are judged the same way.
TEST(Status, AnExhaustedBudgetIsNotConverged) {
  Normal noise(7);
  const Problem p = decay_problem(2.0, 0.7, 0.05, noise);
  FitOptions o = quiet_local();
  const FitResult ok = fit(p, o, "decay");
  ASSERT_EQ(ok.status, "converged") << ok.message;
  ASSERT_EQ(ok.stages.size(), 1u);
  EXPECT_TRUE(ok.stages[0].converged);
  EXPECT_LT(ok.stages[0].evaluations, o.local_evaluations);
  EXPECT_TRUE(ok.warnings.empty());

  o.local_evaluations = 6;
  const FitResult short_run = fit(p, o, "decay");
  EXPECT_EQ(short_run.status, "budget_exhausted");
  EXPECT_FALSE(short_run.stages[0].converged);
  EXPECT_EQ(short_run.stages[0].evaluations, 6);
  ASSERT_EQ(short_run.warnings.size(), 1u);
  EXPECT_NE(short_run.warnings[0].find("local stage that found the optimum"), std::string::npos) << short_run.warnings[0];
  // Its statistics are still those at the best point found.
  EXPECT_TRUE(short_run.constants[0].standard_error.has_value());

  // Refits with too small a budget: the fit converged, its cross-validation did not.
  o.local_evaluations = 400;
  o.cross_validation = "refit";
  o.cross_validation_evaluations = 3;
  const FitResult cv = fit(p, o, "decay");
  EXPECT_EQ(cv.status, "budget_exhausted");
  EXPECT_EQ(cv.warnings.size(), p.groups.size());
  EXPECT_NE(cv.warnings[0].find("refit (leave out t0"), std::string::npos) << cv.warnings[0];
  o.cross_validation_evaluations = 400;
  EXPECT_EQ(fit(p, o, "decay").status, "converged");
}

TEST(StudentT, QuantilesAgainstTheTable) {
  // Two-sided 95 % points of Student's t (any statistics table).
  EXPECT_NEAR(student_t_975(1), 12.706, 1e-3);
  EXPECT_NEAR(student_t_975(2), 4.303, 1e-3);
  EXPECT_NEAR(student_t_975(10), 2.228, 1e-3);
  EXPECT_NEAR(student_t_975(30), 2.042, 1e-3);
  EXPECT_NEAR(student_t_975(0), 1.960, 1e-3);
}

// Stated uncertainties: the 95 % intervals must cover the truth in about 95 % of the
// draws, and the standard errors must match the scatter of the estimates.
TEST(Coverage, DecayProblemStatedUncertainty) {
  const double a = 2.0, b = 0.7, sigma = 0.05;
  Normal noise(12345);
  const int draws = 200;
  int hits[2] = {0, 0};
  double mean_se[2] = {0, 0}, sum[2] = {0, 0}, sum2[2] = {0, 0};
  FitOptions o = quiet_local();
  o.interval_basis = "stated";
  for (int d = 0; d < draws; ++d) {
    const Problem p = decay_problem(a, b, sigma, noise);
    const FitResult r = fit(p, o, "decay");
    ASSERT_EQ(r.status, "converged") << r.message;
    const double truth[2] = {a, b};
    for (int k = 0; k < 2; ++k) {
      const ConstantResult& c = r.constants[std::size_t(k)];
      ASSERT_TRUE(c.interval_low && c.interval_high);
      hits[k] += (*c.interval_low <= truth[k] && truth[k] <= *c.interval_high);
      mean_se[k] += *c.standard_error / draws;
      sum[k] += c.value;
      sum2[k] += c.value * c.value;
    }
  }
  for (int k = 0; k < 2; ++k) {
    const double coverage = double(hits[k]) / draws;
    const double sd = std::sqrt(sum2[k] / draws - (sum[k] / draws) * (sum[k] / draws));
    // Binomial(200, 0.95): 2.5 standard deviations either side is [0.911, 0.989].
    EXPECT_GE(coverage, 0.91) << "constant " << k;
    EXPECT_LE(coverage, 0.99) << "constant " << k;
    EXPECT_NEAR(mean_se[k] / sd, 1.0, 0.2) << "constant " << k;
  }
}

// Relative uncertainties: the scale comes from the residuals and Student's t widens the
// interval for the few degrees of freedom; coverage stays near 95 %.
TEST(Coverage, DecayProblemResidualScaling) {
  Normal noise(777);
  const int draws = 200;
  int hits = 0;
  FitOptions o = quiet_local();
  o.interval_basis = "residual";
  for (int d = 0; d < draws; ++d) {
    Problem p = decay_problem(2.0, 0.7, 0.05, noise);
    for (auto& m : p.measurements) m.uncertainty = 1.0;  // unknown scale
    const FitResult r = fit(p, o, "decay");
    ASSERT_EQ(r.interval_basis, "residual");
    EXPECT_NEAR(r.interval_quantile, 2.447, 1e-3);  // t(6)
    hits += (*r.constants[1].interval_low <= 0.7 && 0.7 <= *r.constants[1].interval_high);
  }
  EXPECT_GE(hits, 182);
  EXPECT_LE(hits, 198);
}

// ---- KVLCC2 twin experiment ----------------------------------------------------------

std::string kvlcc2_twin_campaign() {
  const std::string ship = test::project_path("data/ships/kvlcc2-l7.json");
  std::string runs;
  const double angles[] = {-35, 35, 20};
  for (double a : angles) {
    if (!runs.empty()) runs += ",";
    runs += R"({"run": "turn)" + std::to_string(int(a)) + R"(", "rudder_deg": )" + std::to_string(a) +
            R"(, "measured": {"advance_lpp": 3, "tactical_diameter_lpp": 3},
               "uncertainty": {"advance_lpp": 0.02, "tactical_diameter_lpp": 0.02}})";
  }
  return R"({
    "name": "KVLCC2 twin: spec rudder (blocking, slipstream) on the MMG hull",
    "ship": ")" + ship + R"(",
    "ship_overrides": {"/forces/rudder": {"model": "blocking", "inflow": "slipstream"}},
    "constants": [{"name": "k_s", "lower": 0.8, "upper": 2.5, "start": 1.6},
                  {"name": "rudder_blocking.c1", "lower": 0.0, "upper": 6.0, "start": 1.0}],
    "data": [{"type": "turning", "name": "turns", "speed_m_s": 1.1725, "duration_s": 120,
              "approach_time_s": 2, "time_step_s": 0.1, "output_interval_s": 0.5,
              "runs": [)" + runs + R"(]}],
    "optimizer": {"global": "none", "local": "LN_BOBYQA", "local_evaluations": 80, "threads": 0},
    "statistics": {"interval_basis": "stated", "cross_validation": "none"}
  })";
}

TEST(Twin, Kvlcc2RecoversSlipstreamAndRudderBlockingWithinIntervals) {
  const Campaign c = parse_campaign_text(kvlcc2_twin_campaign(), "twin.json", {});
  Problem base = make_problem(c);
  const std::vector<double> truth = {1.8, 1.5};
  const Prediction clean = base.predict(truth);
  ASSERT_TRUE(clean.ok) << clean.message;
  Normal noise(2024);
  const int draws = 60;
  int hits = 0;
  // The unseen manoeuvre: a 20/20 zigzag's first overshoot.
  const SimulationModel base_model = build_simulation_model(c.ship);
  auto overshoot = [&](const SimulationModel& m, const ModelParameters<double>& params) {
    ManoeuvreSetup setup;
    setup.approach_speed_m_s = 1.1725;
    setup.duration_s = 60;
    setup.integrator.time_step_s = 0.1;
    setup.output_interval_s = 0.25;
    const ManoeuvreRun run = run_zigzag(m, params, setup, 20 * kPi / 180, 20 * kPi / 180);
    if (!run.result.completed) return std::vector<std::optional<double>>(1);
    return std::vector<std::optional<double>>{
        zigzag_measures(track_samples(run.result), run.execute_time_s, 20 * kPi / 180, 20 * kPi / 180, "twin").first_overshoot_rad};
  };
  const std::vector<std::optional<double>> truth_overshoot =
      overshoot(base_model, parameters_with_constants(c, base_model.parameters, {1.8, 1.5}));
  ASSERT_TRUE(truth_overshoot[0].has_value());
  int predictions = 0, prediction_hits = 0;
  double se_sum = 0, s = 0, s2 = 0;
  FitOptions o = c.fit;
  for (int d = 0; d < draws; ++d) {
    Problem p = base;
    for (std::size_t i = 0; i < p.measurements.size(); ++i)
      p.measurements[i].measured = clean.values[i] + p.measurements[i].uncertainty * noise();
    const FitResult r = fit(p, o, "twin.json");
    ASSERT_EQ(r.status, "converged") << r.message;
    for (std::size_t k = 0; k < 2; ++k) {
      const ConstantResult& x = r.constants[k];
      ASSERT_TRUE(x.interval_low && x.interval_high) << x.name;
      hits += (*x.interval_low <= truth[k] && truth[k] <= *x.interval_high);
    }
    // The prediction of a manoeuvre the fit did not see, with its interval from the constants'
    // covariance (the predictions-with-intervals path of dissel turning and zigzag).
    const ConstantsUncertainty u = constants_uncertainty(c, r);
    const std::vector<std::optional<double>> sigma = measure_standard_deviations(u, base_model, overshoot);
    const std::vector<std::optional<double>> predicted =
        overshoot(base_model, parameters_with_constants(u.campaign, base_model.parameters, u.theta));
    if (predicted[0] && sigma[0] && truth_overshoot[0]) {
      ++predictions;
      prediction_hits += std::abs(*predicted[0] - *truth_overshoot[0]) <= 1.96 * *sigma[0];
    }
    se_sum += *r.constants[0].standard_error;
    s += r.constants[0].value;
    s2 += r.constants[0].value * r.constants[0].value;
    if (d == 0) {
      // The first draw on its own: both constants inside their stated intervals.
      EXPECT_LE(*r.constants[0].interval_low, truth[0]);
      EXPECT_GE(*r.constants[0].interval_high, truth[0]);
      EXPECT_LE(*r.constants[1].interval_low, truth[1]);
      EXPECT_GE(*r.constants[1].interval_high, truth[1]);
    }
  }
  // The prediction's 95 % interval of the unseen zigzag's overshoot in repeated trials.
  ASSERT_EQ(predictions, draws);
  const double predicted_coverage = double(prediction_hits) / predictions;
  std::cout << "twin: the 95 % interval of the predicted 20/20 first overshoot (truth " << *truth_overshoot[0] * 180 / kPi
            << " deg) holds the truth in " << 100 * predicted_coverage << " % of " << predictions << "\n";
  EXPECT_GE(predicted_coverage, 0.90);
  EXPECT_LE(predicted_coverage, 0.99);
  // 120 intervals at 95 % in repeated trials (issue 16: 90-98 % over at least 50 draws).
  const double coverage = double(hits) / (2.0 * draws);
  std::cout << "twin: the 95 % intervals hold the truth in " << 100 * coverage << " % of " << 2 * draws << "\n";
  EXPECT_GE(coverage, 0.90);
  EXPECT_LE(coverage, 0.98);
  const double sd = std::sqrt(std::max(0.0, s2 / draws - (s / draws) * (s / draws)));
  // The stated standard error of k_s matches the scatter of the estimates (60 draws: the
  // scatter's own standard error is 9 %).
  EXPECT_GT(se_sum / draws / sd, 0.75);
  EXPECT_LT(se_sum / draws / sd, 1.33);
}

// ---- Identifiability ----------------------------------------------------------------

TEST(Identifiability, ProductOfTwoConstantsIsFlagged) {
  Problem p;
  p.constants = {{"a", 0.1, 10, 1.0}, {"b", 0.1, 10, 2.0}, {"c", -5, 5, 0.0}};
  for (int i = 0; i < 6; ++i) {
    Measurement m{"line", "t" + std::to_string(i), "y", 3.0 * i + 0.5 * i * i, 0.1, 1.0, i};
    p.measurements.push_back(m);
    p.groups.push_back(m.case_name);
  }
  // y = (a b) t + c t^2: only the product a b is determined.
  p.predict = [](const std::vector<double>& th) {
    Prediction pr{{}, true, ""};
    for (int i = 0; i < 6; ++i) pr.values.push_back(th[0] * th[1] * i + th[2] * i * i);
    return pr;
  };
  FitOptions o = quiet_local();
  const FitResult r = fit(p, o, "product");
  ASSERT_EQ(r.status, "converged");
  ASSERT_EQ(r.identifiability.inseparable.size(), 1u);
  EXPECT_EQ(r.identifiability.inseparable[0], (std::vector<std::string>{"a", "b"}));
  EXPECT_FALSE(r.constants[0].identifiable);
  EXPECT_FALSE(r.constants[1].identifiable);
  EXPECT_TRUE(r.constants[2].identifiable);
  EXPECT_NEAR(r.constants[0].value * r.constants[1].value, 3.0, 1e-4);
  EXPECT_FALSE(r.constants[0].interval_low.has_value());  // no finite interval for a free direction
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("dissel_calibration_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

// Spec section 4: captive runs have no yaw rate, so the rudder blocking term does nothing
// there and only k_s can be fitted; the report says so.
TEST(Identifiability, CaptiveDataCannotFixRudderBlocking) {
  const std::string csv = write_temp("captive.csv",
                                     "run,beta_deg,delta_deg,heel_deg,speed_kn,sway_kN,yaw_kNm\n"
                                     "a,0,20,0,2.28,0.01,-0.03\n"
                                     "b,4,-20,0,2.28,0.02,0.05\n"
                                     "c,0,-10,0,2.28,-0.005,0.02\n");
  const std::string text = R"({"ship": ")" + test::project_path("data/ships/kvlcc2-l7.json") + R"(",
    "ship_overrides": {"/forces/rudder": {"model": "blocking"}},
    "constants": [{"name": "k_s", "lower": 0.5, "upper": 3, "start": 1.6},
                  {"name": "rudder_blocking.c1", "lower": 0, "upper": 5, "start": 1}],
    "data": [{"type": "captive", "file": ")" + csv + R"(", "components": ["sway_kN", "yaw_kNm"],
              "relative_uncertainty": 0.05, "uncertainty_floor": {"sway_kN": 0.001, "yaw_kNm": 0.002}}],
    "optimizer": {"global": "GN_DIRECT_L", "global_evaluations": 30, "local_evaluations": 60},
    "statistics": {"cross_validation": "linearized"}})";
  const Campaign c = parse_campaign_text(text, "captive.json", {});
  const Problem p = make_problem(c);
  const FitResult r = fit(p, c.fit, c.source);
  ASSERT_EQ(r.status, "converged") << r.message;
  EXPECT_EQ(r.identifiability.no_effect, std::vector<std::string>{"rudder_blocking.c1"});
  EXPECT_TRUE(r.constants[0].identifiable);
  EXPECT_FALSE(r.constants[1].identifiable);
  const nlohmann::json s = summary_json(c, p, r);
  bool explained = false;
  for (const auto& w : s["identifiability"]["warnings"]) explained |= w.get<std::string>().find("omega_turn = 0") != std::string::npos;
  EXPECT_TRUE(explained);
  EXPECT_EQ(s["cross_validation"]["cases"].size(), 3u);
  // The constant with no effect is not written at the optimiser's value: it keeps its start.
  EXPECT_TRUE(r.constants[1].no_effect);
  EXPECT_FALSE(r.constants[0].no_effect);
  const std::vector<double> written = calibrated_theta(r);
  EXPECT_EQ(written[1], c.constants[1].start);
  EXPECT_EQ(written[0], r.theta[0]);
  {
    // Whatever the optimiser left it at, the no-effect constant is written at its start.
    FitResult moved = r;
    moved.theta[1] = c.constants[1].start + 0.7;
    EXPECT_EQ(calibrated_theta(moved)[1], c.constants[1].start);
    EXPECT_EQ(calibrated_theta(moved)[0], r.theta[0]);
  }
  EXPECT_EQ(s["constants"][1]["calibrated_value"].get<double>(), c.constants[1].start);
  EXPECT_TRUE(s["constants"][1]["no_effect"].get<bool>());
  // The outputs hold numbers where the fit defined them (NaN would be written as null).
  EXPECT_TRUE(s["constants"][0]["value"].is_number());
  EXPECT_TRUE(s["constants"][0]["ci95_low"].is_number());
}

// ---- Data-set offsets -------------------------------------------------------------------

// Variable projection is exact: y = a exp(-b t) + c with c an offset (eliminated at every
// evaluation) gives the same estimates, standard errors and correlations as the same
// problem with c an ordinary constant fitted by the optimiser.
TEST(Offsets, ProjectionEqualsFittingTheOffsetAsAConstant) {
  Normal noise(31);
  Problem base = decay_problem(2.0, 0.7, 0.05, noise);
  for (auto& m : base.measurements) m.measured += 0.3;  // the offset
  Problem projected = base;
  projected.offsets = {OffsetSpec{"c", "1", std::vector<double>(8, 1.0), ""}};
  Problem explicit_c = base;
  explicit_c.constants.push_back({"c", -2.0, 2.0, 0.0});
  auto model = base.predict;
  explicit_c.predict = [model](const std::vector<double>& th) {
    Prediction pr = model({th[0], th[1]});
    for (double& v : pr.values) v += th[2];
    return pr;
  };
  FitOptions o = quiet_local();
  o.xtol_rel = 1e-12;
  o.interval_basis = "residual";
  o.cross_validation = "linearized";
  const FitResult a = fit(projected, o, "projected"), b = fit(explicit_c, o, "explicit");
  ASSERT_EQ(a.status, "converged") << a.message;
  ASSERT_EQ(b.status, "converged") << b.message;
  ASSERT_EQ(a.offsets.size(), 1u);
  EXPECT_EQ(a.degrees_of_freedom, b.degrees_of_freedom);  // the offset counts as a parameter
  EXPECT_NEAR(a.objective_fit, b.objective_fit, 1e-6 * b.objective_fit);
  EXPECT_NEAR(a.offsets[0].value, b.constants[2].value, 1e-4);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(a.constants[std::size_t(k)].value, b.constants[std::size_t(k)].value, 1e-4) << k;
    EXPECT_NEAR(*a.constants[std::size_t(k)].standard_error / *b.constants[std::size_t(k)].standard_error, 1.0, 1e-3) << k;
  }
  EXPECT_NEAR(*a.offsets[0].standard_error / *b.constants[2].standard_error, 1.0, 1e-3);
  ASSERT_EQ(a.correlation.size(), 3u);
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(*a.correlation[j][k], *b.correlation[j][k], 1e-3) << j << " " << k;
  // The offset and a (both raise the curve) are strongly correlated: leaving the offset's
  // column out of the Jacobian would make a's interval far too narrow.
  EXPECT_GT(std::abs(*a.correlation[0][2]), 0.3);
  // Fitted values include the offset; "before" is the model without it.
  for (std::size_t i = 0; i < 8; ++i) EXPECT_NEAR(a.fit_offset[i], a.offsets[0].value, 1e-12);
  EXPECT_GT(a.objective_start, a.objective_start_offsets);
  // Leave-one-out: the linearised step moves the offset too, as the explicit fit moves c.
  ASSERT_EQ(a.cross_validation.size(), b.cross_validation.size());
  for (std::size_t g = 0; g < a.cross_validation.size(); ++g) {
    ASSERT_EQ(a.cross_validation[g].offsets.size(), 1u);
    EXPECT_NEAR(a.cross_validation[g].offsets[0], b.cross_validation[g].theta[2], 1e-3) << g;
    EXPECT_NEAR(a.cross_validation[g].predicted[0], b.cross_validation[g].predicted[0], 1e-3) << g;
  }
}

// The captive runs of the offsets twin: drifts and rudder angles at two speeds, chosen
// unsymmetric so that the offsets correlate with the constants.
const char* kTwinCaptiveRuns[][4] = {
    // run, beta_deg, delta_deg, speed_kn
    {"d0", "0", "0", "2.28"},   {"d3", "3", "0", "2.28"},    {"d6", "6", "0", "2.28"},
    {"d9", "9", "0", "2.28"},   {"dm4", "-4", "0", "2.28"},  {"r15", "0", "15", "2.28"},
    {"r25", "2", "25", "2.28"}, {"rm10", "0", "-10", "2.28"}, {"s0", "0", "0", "1.6"},
    {"s5", "5", "10", "1.6"},   {"s8", "8", "0", "1.6"},     {"sm20", "0", "-20", "1.6"}};

std::string offsets_twin_campaign(const std::string& scaling) {
  std::string csv = "run,beta_deg,delta_deg,heel_deg,speed_kn,sway_kN,yaw_kNm\n";
  for (const auto& r : kTwinCaptiveRuns) csv += std::string(r[0]) + "," + r[1] + "," + r[2] + ",0," + r[3] + ",1,1\n";
  const std::string file = write_temp("twin_offsets.csv", csv);
  return R"({"ship": ")" + test::project_path("data/ships/kvlcc2-l7.json") + R"(",
    "constants": [{"name": "/forces/hull/mmg/y_v", "lower": -0.6, "upper": -0.1, "start": -0.25},
                  {"name": "/forces/rudder/mmg/f_alpha", "lower": 1.0, "upper": 5.0, "start": 2.2}],
    "data": [{"type": "captive", "name": "tank", "file": ")" + file + R"(", "components": ["sway_kN", "yaw_kNm"],
              "relative_uncertainty": 0.05, "fit_offsets": ["sway_kN", "yaw_kNm"], "offset_scaling": ")" + scaling + R"("}],
    "optimizer": {"global": "none", "local": "LN_BOBYQA", "local_evaluations": 150, "threads": 1},
    "statistics": {"interval_basis": "stated", "cross_validation": "none"}})";
}

// Twin experiment: data made by the model at known constants, plus known dynamic offsets
// (a hull asymmetry: proportional to U^2, given at the highest speed, 2.28 kn) and noise;
// the fit must return the offsets and the constants within their 95 % intervals.
TEST(Offsets, TwinRecoversDynamicOffsetsAndConstantsWithinIntervals) {
  const Campaign c = parse_campaign_text(offsets_twin_campaign("dynamic"), "twin-offsets.json", {});
  ASSERT_EQ(c.offsets.size(), 2u);
  EXPECT_NEAR(c.offsets[0].reference_speed_m_s, 2.28 * 1852.0 / 3600.0, 1e-12);
  Problem base = make_problem(c);
  ASSERT_EQ(base.offsets.size(), 2u);
  EXPECT_EQ(base.offsets[0].name, "tank sway_kN offset");
  const std::vector<double> truth = {-0.33, 2.9};
  const Prediction clean = base.predict(truth);
  ASSERT_TRUE(clean.ok) << clean.message;
  // Offsets of about a quarter of the typical value, and noise of 3 % of the largest value.
  double largest[2] = {0, 0};
  for (std::size_t i = 0; i < base.measurements.size(); ++i)
    largest[i % 2] = std::max(largest[i % 2], std::abs(clean.values[i]));
  ASSERT_EQ(base.measurements[0].quantity, "sway_kN");
  ASSERT_EQ(base.measurements[1].quantity, "yaw_kNm");
  const double offset_truth[2] = {0.08 * largest[0], -0.06 * largest[1]};
  const double sigma[2] = {0.03 * largest[0], 0.03 * largest[1]};
  Normal noise(4242);
  const int draws = 40;
  int hits = 0;
  double se_sum = 0, s = 0, s2 = 0;
  for (int d = 0; d < draws; ++d) {
    Problem p = base;
    for (std::size_t i = 0; i < p.measurements.size(); ++i) {
      const std::size_t k = i % 2;
      p.measurements[i].uncertainty = sigma[k];
      p.measurements[i].measured = clean.values[i] + p.offsets[k].coefficients[i] * offset_truth[k] + sigma[k] * noise();
    }
    const FitResult r = fit(p, c.fit, c.source);
    ASSERT_EQ(r.status, "converged") << r.message;
    ASSERT_EQ(r.offsets.size(), 2u);
    EXPECT_EQ(r.degrees_of_freedom, 24 - 4);
    std::vector<std::pair<const ConstantResult*, double>> checks = {
        {&r.constants[0], truth[0]}, {&r.constants[1], truth[1]}, {&r.offsets[0], offset_truth[0]}, {&r.offsets[1], offset_truth[1]}};
    for (const auto& [x, t] : checks) {
      ASSERT_TRUE(x->interval_low && x->interval_high) << x->name;
      hits += (*x->interval_low <= t && t <= *x->interval_high);
      if (d == 0) {
        EXPECT_LE(*x->interval_low, t) << x->name;
        EXPECT_GE(*x->interval_high, t) << x->name;
      }
    }
    se_sum += *r.offsets[0].standard_error;
    s += r.offsets[0].value;
    s2 += r.offsets[0].value * r.offsets[0].value;
  }
  // 160 intervals at 95 %: 145 or more hit with probability 0.995 (binomial, mean 152,
  // standard deviation 2.8); intervals that forget the offsets' columns, or offsets that
  // are not removed from the constants' fit, fail. (Over 200 draws each of the four
  // covers 94-96 %.)
  EXPECT_GE(hits, 145);
  const double sd = std::sqrt(std::max(0.0, s2 / draws - (s / draws) * (s / draws)));
  // The stated standard error of the sway offset matches the scatter of its estimates
  // (40 draws: the scatter itself is known to about 11 %).
  EXPECT_GT(se_sum / draws / sd, 0.7);
  EXPECT_LT(se_sum / draws / sd, 1.4);
  // The mean of the fitted sway offsets is the truth within 3 standard errors of the mean.
  EXPECT_NEAR(s / draws, offset_truth[0], 3.0 * se_sum / draws / std::sqrt(double(draws)));
}

// The same data with a constant offset (a dynamometer zero): a = 1 on every run, and the
// fitted values and outputs carry the offsets, labelled, and they are not the ship's.
TEST(Offsets, ConstantOffsetsInTheOutputs) {
  const Campaign c = parse_campaign_text(offsets_twin_campaign("constant"), "twin-offsets.json", {});
  Problem p = make_problem(c);
  for (double a : p.offsets[1].coefficients) EXPECT_TRUE(a == 0.0 || a == 1.0);
  const Prediction clean = p.predict({-0.33, 2.9});
  ASSERT_TRUE(clean.ok);
  for (std::size_t i = 0; i < p.measurements.size(); ++i) {
    p.measurements[i].measured = clean.values[i] + (i % 2 == 0 ? 0.002 : -0.004);
    p.measurements[i].uncertainty = i % 2 == 0 ? 1e-4 : 2e-4;
  }
  FitOptions o = c.fit;
  o.cross_validation = "refit";
  o.cross_validation_evaluations = 30;
  const FitResult r = fit(p, o, c.source);
  ASSERT_EQ(r.status, "converged") << r.message;
  EXPECT_NEAR(r.offsets[0].value, 0.002, 1e-4);
  EXPECT_NEAR(r.offsets[1].value, -0.004, 2e-4);
  const nlohmann::json s = summary_json(c, p, r);
  ASSERT_EQ(s["offsets"].size(), 2u);
  EXPECT_EQ(s["offsets"][0]["name"], "tank sway_kN offset");
  EXPECT_EQ(s["offsets"][0]["unit"], "kN");
  EXPECT_EQ(s["offsets"][1]["unit"], "kN m");
  EXPECT_EQ(s["offsets"][1]["scaling"], "constant");
  EXPECT_TRUE(s["offsets"][1]["ci95_low"].is_number());
  EXPECT_EQ(s["correlation"].size(), 2u);  // the constants among themselves
  EXPECT_EQ(s["parameter_correlation"]["parameters"].size(), 4u);
  EXPECT_EQ(s["parameter_correlation"]["matrix"].size(), 4u);
  EXPECT_TRUE(s["identifiability"]["vif"].contains("tank yaw_kNm offset"));
  EXPECT_EQ(s["statistics"]["degrees_of_freedom"], 24 - 4);
  EXPECT_EQ(s["cross_validation"]["cases"][0]["offsets"].size(), 2u);
  // The residual table: fitted values include the offset, which has its own column.
  const std::string csv = residuals_csv(c, p, r);
  EXPECT_NE(csv.find(",offset_fit,offset_loo\n"), std::string::npos);
  {
    // Every measurement's offset_fit cell holds the fitted offset term of that measurement.
    std::istringstream in(csv);
    std::string line;
    std::size_t row = 0;
    bool header = false;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (!header) {
        header = true;
        continue;
      }
      const std::size_t a = line.find_last_of(',');
      const std::size_t b = line.find_last_of(',', a - 1);
      const std::string cell = line.substr(b + 1, a - b - 1);
      ASSERT_FALSE(cell.empty()) << line;
      ASSERT_LT(row, r.fit_offset.size());
      EXPECT_NEAR(std::stod(cell), r.fit_offset[row], 1e-6 * (1.0 + std::abs(r.fit_offset[row]))) << line;
      ++row;
    }
    EXPECT_EQ(row, p.measurements.size());
  }
  EXPECT_LT(r.objective_fit, 1.0);  // exact data: the offsets remove the whole difference
  EXPECT_GT(r.objective_start, r.objective_start_offsets);  // before = the model without offsets
}

TEST(Constants, LiftFractionReachesThePredictionsAndTheCalibratedShip) {
  // The named constant lift_fraction sets the DiSSEL hull's fraction of the Kutta circulation
  // without a rebuild: a drift row's sway and yaw move with it, and the ship written with the
  // constants carries it (the Wigley hull, small enough to build in a test).
  const std::string csv = write_temp("wigley-drift.csv",
                                     "run,beta_deg,delta_deg,heel_deg,speed_kn,sway_kN,yaw_kNm\n"
                                     "a,6,0,0,12,100,1000\n");
  // (Under the sanitizers on the coarser Wigley mesh: support/hull_test_ships.h.)
  const std::string wigley = test::kUnderSanitizers
                                 ? write_temp("wigley.json", test::hull_test_ship_json("wigley.json").dump(2))
                                 : test::project_path("data/ships/wigley.json");
  const std::string text = R"({"ship": ")" + wigley + R"(",
    "ship_overrides": {"/forces": {"hull": {"model": "dissel", "dissel": {"cross_flow_drag": 0.3}}}},
    "constants": [{"name": "lift_fraction", "lower": 0.5, "upper": 1}, {"name": "cross_flow_drag", "lower": 0, "upper": 1}],
    "data": [{"type": "captive", "file": ")" + csv + R"(", "components": ["sway_kN", "yaw_kNm"], "propeller_rps": 0,
              "relative_uncertainty": 0.05}]})";
  const Campaign c = parse_campaign_text(text, "wigley.json", {});
  ASSERT_EQ(c.constants[0].start, 1.0);  // the ship file's value (the default, full circulation)
  const Problem p = make_problem(c);
  const Prediction full = p.predict({1.0, 0.3}), part = p.predict({0.6, 0.3}), none = p.predict({0.0 + 0.5, 0.3});
  ASSERT_TRUE(full.ok && part.ok && none.ok) << full.message << part.message << none.message;
  EXPECT_GT(std::abs(full.values[0] - part.values[0]), 0.05 * std::abs(full.values[0])) << "sway";
  EXPECT_NE(full.values[1], part.values[1]) << "yaw";
  // Linear in the fraction (docs/dissel-hull.md): the three predictions lie on a line.
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR((part.values[i] - full.values[i]) / 0.4, (none.values[i] - full.values[i]) / 0.5,
                1e-6 * std::abs(full.values[i]));
  EXPECT_EQ(ship_with_constants(c, {0.6, 0.3}).forces.hull.dissel.lift_fraction, 0.6);
  EXPECT_EQ(ship_with_constants(c, {0.6, 0.3}).forces.hull.dissel.cross_flow_drag, 0.3);
}

// ---- Bad input ------------------------------------------------------------------------

std::string minimal_campaign(const std::string& constants, const std::string& data) {
  return R"({"ship": ")" + test::project_path("data/ships/kvlcc2-l7.json") + R"(", "constants": )" + constants +
         R"(, "data": )" + data + "}";
}
const std::string kTurn =
    R"([{"type": "turning", "speed_m_s": 1.1725, "runs": [{"run": "p35", "rudder_deg": -35, "measured": {"advance_lpp": 3.11}, "uncertainty": {"advance_lpp": 0.05}}]}])";

void expect_input_error(const std::string& text, const std::string& fragment) {
  try {
    (void)parse_campaign_text(text, "bad.json", {});
    ADD_FAILURE() << "no error; expected one mentioning " << fragment;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// A run's own speed wins over the set's, whichever units either is in (a set's speed_kn once
// overrode a run's speed_m_s); both units in one object are refused.
TEST(Campaign, ARunsOwnSpeedWinsOverTheSets) {
  const std::string ks = R"([{"name": "k_s", "lower": 1, "upper": 2, "start": 1.5}])";
  const Campaign c = parse_campaign_text(
      minimal_campaign(ks, R"([{"type": "turning", "speed_kn": 10, "runs": [
        {"run": "own", "rudder_deg": -35, "speed_m_s": 1.2, "measured": {"advance_lpp": 3.1}, "uncertainty": {"advance_lpp": 0.05}},
        {"run": "set", "rudder_deg": 35, "measured": {"advance_lpp": 3.1}, "uncertainty": {"advance_lpp": 0.05}}]}])"),
      "speeds.json", {});
  ASSERT_EQ(c.cases.size(), 2u);
  EXPECT_DOUBLE_EQ(c.cases[0].setup.approach_speed_m_s, 1.2);
  EXPECT_DOUBLE_EQ(c.cases[1].setup.approach_speed_m_s, 10 * 1852.0 / 3600.0);
  expect_input_error(minimal_campaign(ks, R"([{"type": "turning", "speed_kn": 10, "speed_m_s": 1, "runs": [
        {"run": "a", "rudder_deg": 35, "measured": {"advance_lpp": 3.1}, "uncertainty": {"advance_lpp": 0.05}}]}])"),
                     "/data/0/speed_kn: expected one of speed_m_s and speed_kn, not both");
}

TEST(BadInput, CampaignFaultsAreClearErrors) {
  expect_input_error(minimal_campaign(R"([{"name": "k_s", "lower": 1, "upper": 2, "start": 2.5}])", kTurn), "a start inside the bounds");
  expect_input_error(minimal_campaign(R"([{"name": "k_q", "lower": 1, "upper": 2, "start": 1.5}])", kTurn), "the unknown constant \"k_q\"");
  expect_input_error(minimal_campaign(R"([{"name": "/forces/rudder/mmg/no_such", "lower": 1, "upper": 2, "start": 1.5}])", kTurn),
                     "which the ship file does not have");
  expect_input_error(minimal_campaign(R"([{"name": "k_s", "lower": 2, "upper": 1}])", kTurn), "an upper bound above the lower bound");
  expect_input_error(minimal_campaign(R"([])", kTurn), "at least one constant");
  // A fraction of the Kutta circulation has the ship file's range, 0 to 1.
  expect_input_error(minimal_campaign(R"([{"name": "lift_fraction", "lower": 0.5, "upper": 1.2, "start": 0.9}])", kTurn),
                     "a lift_fraction bound of at most 1");
  expect_input_error(minimal_campaign(R"([{"name": "lift_fraction", "lower": -0.5, "upper": 1, "start": 0.9}])", kTurn),
                     "a lift_fraction bound of at least 0");
  // A pointer constant's bounds are checked by the ship file's own rules, before any run.
  expect_input_error(minimal_campaign(R"([{"name": "/rudders/0/area_m2", "lower": -0.01, "upper": 0.1}])", kTurn),
                     "/constants/0/lower: expected a bound that the ship file accepts at /rudders/0/area_m2");
  const std::string ks = R"([{"name": "k_s", "lower": 1, "upper": 2, "start": 1.5}])";
  expect_input_error(minimal_campaign(ks, "[]"), "at least one data set");
  expect_input_error(minimal_campaign(ks, R"([{"type": "turning", "speed_m_s": 1, "runs": []}])"), "at least one run");
  expect_input_error(minimal_campaign(ks, R"([{"type": "turning", "speed_m_s": 1, "runs": [{"run": "a", "rudder_deg": 35, "measured": {"advance_lpp": 3}}]}])"),
                     "an uncertainty for advance_lpp");
  expect_input_error(minimal_campaign(ks, R"([{"type": "turning", "speed_m_s": 1, "runs": [{"run": "a", "rudder_deg": 35, "measured": {"advance_furlongs": 3}, "uncertainty": {"advance_furlongs": 1}}]}])"),
                     "the unknown quantity \"advance_furlongs\"");
  expect_input_error(minimal_campaign(ks, R"([{"type": "turning", "speed_m_s": 1, "runs": [{"run": "a", "rudder_deg": 35, "measured": {"advance_lpp": 3}, "uncertainty": {"advance_lpp": 0.1, "tactical_diameter_lpp": 0.1}}]}])"),
                     "which is not measured");
  expect_input_error(minimal_campaign(ks, R"([{"type": "turning", "speed_m_s": 1, "runs": [{"run": "a", "rudder_deg": 35, "measured": {"advance_lpp": 3}, "uncertainty": {"advance_lpp": -1}}]}])"),
                     "a positive standard deviation");
  const std::string empty_csv = write_temp("empty.csv", "run,beta_deg,delta_deg,heel_deg,speed_kn,sway_kN\n");
  expect_input_error(minimal_campaign(ks, R"([{"type": "captive", "file": ")" + empty_csv + R"(", "components": ["sway_kN"], "relative_uncertainty": 0.1}])"),
                     "at least one captive run");
  const std::string no_yaw = write_temp("noyaw.csv", "run,beta_deg,delta_deg,heel_deg,speed_kn,sway_kN\na,0,10,0,2,1\n");
  expect_input_error(minimal_campaign(ks, R"([{"type": "captive", "file": ")" + no_yaw + R"(", "components": ["yaw_kNm"], "relative_uncertainty": 0.1}])"),
                     "yaw_kNm");
  const std::string unmeasured = write_temp("unmeasured.csv", "run,beta_deg,delta_deg,heel_deg,speed_kn,sway_kN\na,0,10,0,2,\n");
  expect_input_error(minimal_campaign(ks, R"([{"type": "captive", "file": ")" + unmeasured + R"(", "components": ["sway_kN"], "relative_uncertainty": 0.1}])"),
                     "at least one run with a measured");
}

TEST(Constants, PointersOfTheNamedHullConstantsAreThoseConstants) {
  // /forces/hull/dissel/cross_flow_drag is cross_flow_drag: no rebuild, its bounds check, and
  // naming it twice (once by name, once by pointer) is refused. (The KVLCC2's MMG hull keeps
  // the parse cheap, under the sanitizers too; its hull options keep the schema's defaults.)
  const std::string head = R"({"ship": ")" + test::project_path("data/ships/kvlcc2-l7.json") + R"(",
    "data": [{"type": "turning", "speed_m_s": 1, "runs": [{"run": "a", "rudder_deg": 35, "measured": {"advance_lpp": 3},
              "uncertainty": {"advance_lpp": 0.1}}]}], "constants": )";
  const Campaign c = parse_campaign_text(
      head + R"([{"name": "/forces/hull/dissel/cross_flow_drag", "lower": 0, "upper": 1},
                 {"name": "/forces/hull/dissel/lift_fraction", "lower": 0.5, "upper": 1}]})", "kvlcc2.json", {});
  ASSERT_EQ(c.targets.size(), 2u);
  EXPECT_EQ(c.targets[0].kind, ConstantTarget::Kind::kCrossFlow);
  EXPECT_EQ(c.targets[1].kind, ConstantTarget::Kind::kLiftFraction);
  EXPECT_EQ(c.constants[0].start, DisselHullOptions{}.cross_flow_drag);  // the ship's value: the default
  EXPECT_EQ(c.constants[1].start, DisselHullOptions{}.lift_fraction);
  EXPECT_EQ(ship_with_constants(c, {0.7, 0.6}).forces.hull.dissel.lift_fraction, 0.6);
  expect_input_error(head + R"([{"name": "cross_flow_drag", "lower": 0, "upper": 1},
                                {"name": "/forces/hull/dissel/cross_flow_drag", "lower": 0, "upper": 1}]})",
                     "an alias of cross_flow_drag");
  expect_input_error(head + R"([{"name": "/forces/hull/dissel/lift_fraction", "lower": 0.5, "upper": 1.5}]})",
                     "a lift_fraction bound of at most 1");
  expect_input_error(head + R"([{"name": "cross_flow_drag", "lower": -1, "upper": 1}]})", "a cross_flow_drag bound of at least 0");
}

TEST(Constants, AStarPatternFitsEveryElementAsOneConstant) {
  // "/rudders/*/position_m/2": the height of each of twin rudders, one constant.
  const std::string twin = R"({"name": "port", "area_m2": 0.03, "position_m": [0.0, 0.1, 0.2], "span_m": 0.2,
      "root_chord_m": 0.15, "tip_chord_m": 0.15, "max_angle_deg": 35, "max_rate_deg_s": 15.8},
     {"name": "starboard", "area_m2": 0.03, "position_m": [0.0, -0.1, 0.2], "span_m": 0.2,
      "root_chord_m": 0.15, "tip_chord_m": 0.15, "max_angle_deg": 35, "max_rate_deg_s": 15.8})";
  auto campaign = [&](const std::string& rudders, const std::string& constants) {
    return R"({"ship": ")" + test::project_path("data/ships/kvlcc2-l7.json") + R"(", "ship_overrides": {"/rudders": [)" +
           rudders + R"(]}, "constants": )" + constants + R"(, "data": )" + kTurn + "}";
  };
  const Campaign c = parse_campaign_text(
      campaign(twin, R"([{"name": "/rudders/*/position_m/2", "lower": 0.1, "upper": 0.3}])"), "twin.json", {});
  ASSERT_EQ(c.targets.size(), 1u);
  EXPECT_EQ(c.targets[0].pointers, (std::vector<std::string>{"/rudders/0/position_m/2", "/rudders/1/position_m/2"}));
  EXPECT_EQ(c.constants[0].start, 0.2);
  const Ship s = ship_with_constants(c, {0.25});
  ASSERT_EQ(s.rudders.size(), 2u);
  EXPECT_EQ(s.rudders[0].position_m.z(), 0.25);
  EXPECT_EQ(s.rudders[1].position_m.z(), 0.25);
  EXPECT_EQ(s.rudders[1].position_m.y(), -0.1);
  // Refused: numbers that differ (one constant cannot hold both), a pattern that matches no
  // number, an overlap with another constant, a bound that one of them refuses.
  expect_input_error(campaign(twin, R"([{"name": "/rudders/*/position_m/1", "lower": -1, "upper": 1}])"),
                     "a pattern whose numbers are all equal");
  expect_input_error(campaign(twin, R"([{"name": "/rudders/*/no_such", "lower": 0, "upper": 1}])"), "which matches none");
  expect_input_error(campaign(twin, R"([{"name": "/rudders/*/position_m/2", "lower": 0.1, "upper": 0.3},
                                        {"name": "/rudders/1/position_m/2", "lower": 0.1, "upper": 0.3}])"),
                     "an alias of /rudders/*/position_m/2");
  expect_input_error(campaign(twin, R"([{"name": "/rudders/*/area_m2", "lower": -0.01, "upper": 0.05}])"),
                     "a bound that the ship file accepts");
  expect_input_error(campaign(twin, R"([{"name": "/model_constants/rudder_blocking/c/*", "lower": 0, "upper": 1}])"),
                     "a pattern outside /model_constants");
}

// ---- What the 5514 data allow (docs/calibration.md, "Studies") -------------------------

// The minimax (Chebyshev) fit of y = a x + b to three points in relative error: it
// equioscillates, y_i - a x_i - b = s_i h |w_i| with s = (+, -, +) or (-, +, -) over the
// points in x order; h >= 0 is the smallest largest relative miss.
double minimax_line_three(std::array<std::array<double, 3>, 3> p) {  // {x, y, w}
  std::sort(p.begin(), p.end());
  double best = 0.0;
  for (double sign : {1.0, -1.0}) {
    Eigen::Matrix3d m;
    Eigen::Vector3d r;
    for (int i = 0; i < 3; ++i) {
      m.row(i) << p[std::size_t(i)][0], 1.0, (i % 2 == 0 ? sign : -sign) * std::abs(p[std::size_t(i)][2]);
      r[i] = p[std::size_t(i)][1];
    }
    const Eigen::Vector3d x = m.fullPivLu().solve(r);
    if (x[2] >= 0.0) best = std::max(best, x[2]);
  }
  return best;
}

TEST(CaptiveData5514, NoYawLinearInSmallDriftMeetsTwoPercentOnTheSmallDriftRows) {
  const std::string file = test::project_path("../shared/data/5514_captive.csv");
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "../shared/data/5514_captive.csv is not there";
  const CsvTable t = read_csv(file);
  std::map<std::string, std::array<double, 5>> row;  // run -> beta, sway, yaw, speed, roll
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    row[t.rows[i].cells[std::size_t(t.column("run"))]] = {t.number(i, t.column("beta_deg")), t.number(i, t.column("sway_kN")),
                                                          t.number(i, t.column("yaw_kNm")), t.number(i, t.column("speed_kn")),
                                                          t.number(i, t.column("roll_kNm"))};
  auto points = [&](int component, double c, const std::vector<std::string>& runs) {
    std::vector<std::array<double, 3>> p;
    for (const std::string& r : runs) {
      const auto& v = row.at(r);
      const double scale = std::pow(18.0 / v[3], 2);  // to 18 kn by U^2 (only 1279 is slower)
      const double y = v[std::size_t(component)] * scale;
      p.push_back({v[0], y - c * v[0] * std::abs(v[0]), y});
    }
    return p;
  };
  auto bound = [&](int component, double c, const std::vector<std::string>& runs) {
    const auto p = points(component, c, runs);
    double h = 0.0;  // a 2-parameter Chebyshev fit: the largest of the three-point values
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j)
        for (std::size_t k = j + 1; k < p.size(); ++k) h = std::max(h, minimax_line_three({p[i], p[j], p[k]}));
    return h;
  };
  const std::vector<std::string> small = {"1022", "1029", "1030"}, with_16 = {"1022", "1029", "1030", "1279"};
  // A straight line, any slope and offset (the closed forms in the docs): yaw 3.87 %, sway
  // 1.37 %, roll 2.74 %.
  EXPECT_NEAR(bound(2, 0.0, small), 0.0387, 0.0002);
  EXPECT_NEAR(bound(1, 0.0, small), 0.0137, 0.0002);
  EXPECT_NEAR(bound(4, 0.0, small), 0.0274, 0.0002);
  // With a cross-flow term c beta|beta| of any size, and the 16 deg run: still above 3.7 % in yaw.
  double yaw = 1.0, sway = 1.0;
  for (int i = -2000; i <= 2000; ++i) {
    yaw = std::min(yaw, bound(2, 1.0 * i, with_16));
    sway = std::min(sway, bound(1, 0.01 * i, with_16));
  }
  EXPECT_NEAR(yaw, 0.0375, 0.0002);
  EXPECT_NEAR(sway, 0.0104, 0.0002);
  EXPECT_GT(yaw, 0.02);  // the paper's 1-2 % is out of reach for such a model
  std::cout << "5514 small-drift bounds: line yaw " << 100 * bound(2, 0.0, small) << " %, sway "
            << 100 * bound(1, 0.0, small) << " %, roll " << 100 * bound(4, 0.0, small) << " %; with c beta|beta| and run 1279: yaw " << 100 * yaw << " %, sway "
            << 100 * sway << " %\n";
}

// A sweep's variant of a calibration (docs/sweep.md): values set in the ship after the
// campaign's ship_overrides, which then also start the constants they name; a patch that
// does not fit the ship names its source; the fingerprint follows the patches.
TEST(Campaign, ShipPatchesSetTheShipAfterTheOverrides) {
  const std::string path = test::project_path("calibration/kvlcc2.json");
  const Campaign plain = load_campaign(path);
  const Campaign patched = load_campaign(path, ShipPatches{{{"/rudders/0/area_m2", 0.06}}, "the sweep s.json (case 2)"});
  EXPECT_EQ(plain.ship.rudders.at(0).area_m2, 0.0539);
  EXPECT_EQ(patched.ship.rudders.at(0).area_m2, 0.06);
  EXPECT_EQ(patched.ship_json["rudders"][0]["area_m2"], 0.06);
  EXPECT_NE(plain.fingerprint, patched.fingerprint);
  try {
    (void)load_campaign(path, ShipPatches{{{"/rudders/0/area_m2", -1.0}}, "the sweep s.json (case 2)"});
    ADD_FAILURE() << "a negative rudder area was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("as the sweep s.json (case 2) sets it"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/rudders/0/area_m2"), std::string::npos) << e.what();
  }
  try {
    (void)load_campaign(path, ShipPatches{{{"/no/such", 1.0}}, "the sweep s.json (case 2)"});
    ADD_FAILURE() << "a pointer outside the ship was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the sweep s.json (case 2): /no/such"), std::string::npos) << e.what();
  }
}

TEST(CampaignFiles, EveryShippedCampaignLoads) {
  // Each file under calibration/ is read as `dissel calibrate` reads it: a study that rots
  // (a renamed constant, a moved data file) fails here, not in a user's hands.
  int loaded = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::project_path("calibration"))) {
    if (e.path().extension() != ".json") continue;
    try {
      const Campaign c = load_campaign(e.path().string());
      EXPECT_FALSE(c.constants.empty()) << e.path();
      EXPECT_FALSE(c.cases.empty()) << e.path();
      ++loaded;
    } catch (const InputError& err) {
      if (std::string(err.what()).find("/shared/data/") != std::string::npos) continue;  // ../shared not here
      ADD_FAILURE() << err.what();
    }
  }
  EXPECT_GE(loaded, 1);
}

TEST(CampaignFiles, The5514CampaignReproducesTheCommittedCalibratedShip) {
  // data/ships/5514-calibrated.json is what `dissel calibrate calibration/5514.json` writes
  // (docs/calibration.md): rerun the fit (without the leave-one-out, which does not touch the
  // constants) and compare every fitted constant. A changed hull model, data file or
  // optimiser that moves them fails here until the ship is regenerated.
  const std::string campaign = test::project_path("calibration/5514.json");
  const Campaign c = [&] {
    try {
      return load_campaign(campaign);
    } catch (const InputError& e) {
      if (std::string(e.what()).find("5514_captive.csv") != std::string::npos) return Campaign{};
      throw;
    }
  }();
  if (c.constants.empty()) GTEST_SKIP() << "../shared/data/5514_captive.csv is not there: calibration/5514.json needs it";
  FitOptions o = c.fit;
  o.cross_validation = "none";
  const Problem p = make_problem(c);
  const FitResult r = fit(p, o, campaign);
  ASSERT_EQ(r.status, "converged") << r.message;
  const Ship fitted = calibrated_ship(c, r, "test", "summary.json");
  const Ship committed = load_ship(test::project_path("data/ships/5514-calibrated.json"));
  auto near = [](double a, double b) { return std::abs(a - b) <= 1e-5 * std::max(1.0, std::abs(b)); };
  EXPECT_PRED2(near, fitted.constants.slipstream_factor, committed.constants.slipstream_factor);
  EXPECT_PRED2(near, fitted.forces.hull.dissel.cross_flow_drag, committed.forces.hull.dissel.cross_flow_drag);
  EXPECT_PRED2(near, fitted.forces.hull.dissel.lift_fraction, committed.forces.hull.dissel.lift_fraction);
  ASSERT_EQ(fitted.constants.hull_blocking.c.size(), committed.constants.hull_blocking.c.size());
  for (std::size_t k = 0; k < fitted.constants.hull_blocking.c.size(); ++k)
    EXPECT_PRED2(near, fitted.constants.hull_blocking.c[k], committed.constants.hull_blocking.c[k]) << k;
  ASSERT_EQ(fitted.constants.rudder_blocking.c.size(), committed.constants.rudder_blocking.c.size());
  for (std::size_t k = 0; k < fitted.constants.rudder_blocking.c.size(); ++k)
    EXPECT_EQ(fitted.constants.rudder_blocking.c[k], committed.constants.rudder_blocking.c[k]) << k;  // kept at 0
}

// Time series (issue 16, Bad input): every fault names the file, the line and the column,
// and nothing is fitted.
// A time series cut from the middle of a manoeuvre (issue 16): the run starts from the
// measured state at its first sample (position, heading, u, v, r, the rudder's angle), so
// the model with the true constants reproduces the record; started from a straight approach
// instead (no velocity columns) it does not. And rudder_sign -1 reads a port-positive rudder.
TEST(TimeSeries, StartsFromTheMeasuredStateAtItsFirstSample) {
  const Ship ship = load_ship(test::project_path("data/ships/kvlcc2-l7.json"));
  const SimulationModel model = build_simulation_model(ship);
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = 1.1725;
  setup.duration_s = 60;
  setup.integrator.time_step_s = 0.02;
  setup.output_interval_s = 0.5;
  const ManoeuvreRun run = run_zigzag(model, model.parameters, setup, 20 * kPi / 180, 20 * kPi / 180);
  ASSERT_TRUE(run.result.completed);
  auto csv = [&](bool velocities, double sign) {
    std::ostringstream o;
    o << "time_s,rudder_deg,heading_deg,x_m,y_m" << (velocities ? ",u_m_s,v_m_s,yaw_rate_deg_s" : "") << "\n";
    const double t0 = 25.0;  // mid-zigzag: turning, drifting, the rudder over
    for (const SimulationRecord& r : run.result.records) {
      if (r.time_s < t0 - 1e-9 || r.time_s > t0 + 30 + 1e-9) continue;
      o << std::setprecision(12) << r.time_s - t0 << "," << sign * r.state(kRudder) * 180 / kPi << ","
        << r.state(kYaw) * 180 / kPi << "," << r.state(kX) << "," << r.state(kY);
      if (velocities) o << "," << r.state(kU) << "," << r.state(kV) << "," << r.state(kR) * 180 / kPi;
      o << "\n";
    }
    return o.str();
  };
  auto rms_heading_residual = [&](const std::string& name, const std::string& text, const std::string& extra) {
    const std::string file = write_temp(name, text);
    const Campaign c = parse_campaign_text(
        minimal_campaign(R"([{"name": "/forces/rudder/mmg/f_alpha", "lower": 1.5, "upper": 4.5, "start": 2.747}])",
                         R"([{"type": "time_series", "name": "cut", "file": ")" + file +
                             R"(", "speed_m_s": 1.1725, "time_step_s": 0.02, "output_interval_s": 0.5)" + extra +
                             R"(, "channels": {"heading_deg": 0.5}}])"),
        "ts.json", {});
    const Problem p = make_problem(c);
    const Prediction pr = p.predict({ship.forces.rudder.mmg.f_alpha});
    EXPECT_TRUE(pr.ok) << pr.message;
    double sum = 0;
    for (std::size_t i = 0; i < p.measurements.size(); ++i) sum += std::pow(pr.values[i] - p.measurements[i].measured, 2);
    return std::sqrt(sum / double(p.measurements.size()));
  };
  // One shooting from the first row ("whole"): its velocities from the file, or a straight approach.
  const std::string whole = R"(, "segment_s": "whole")";
  const double with_state = rms_heading_residual("ts_state.csv", csv(true, 1.0), whole);
  const double straight = rms_heading_residual("ts_straight.csv", csv(false, 1.0), whole);
  const double port = rms_heading_residual("ts_port.csv", csv(true, -1.0), whole + R"(, "rudder_sign": -1)");
  // The default: a segment (the 30 s are shorter than one) from the state of local fits to the
  // track, without the velocity columns.
  const double fitted = rms_heading_residual("ts_fitted.csv", csv(false, 1.0), "");
  std::cout << "heading residual RMS: from the measured state " << with_state << " deg, from a straight approach "
            << straight << " deg, port-positive file " << port << " deg, from the track's fitted state " << fitted << " deg\n";
  // Measured 0.0059 deg: the roll and heave are not in the file (0.21 deg while the measured
  // rudder angle went through the steering gear as an order).
  EXPECT_LT(with_state, 0.02);
  EXPECT_GT(straight, 5 * with_state);
  // Measured 0.042 deg: the start state from the track (a line at the record's start), fitted.
  EXPECT_LT(fitted, 0.1);
  EXPECT_NEAR(port, with_state, 1e-9);
  // A rudder_sign other than +-1 is refused.
  expect_input_error(minimal_campaign(R"([{"name": "k_s", "lower": 1, "upper": 2, "start": 1.5}])",
                                      R"([{"type": "time_series", "file": ")" + write_temp("ts_s.csv", csv(true, 1.0)) +
                                          R"(", "speed_m_s": 1.1725, "rudder_sign": 2, "channels": {"heading_deg": 0.5}}])"),
                     "+1 (rudder positive to starboard) or -1");
}

// ---- Segments (issue 16): a hard twin for the time series. The "measured" runs are 310 s
// zigzags of a course-unstable ship (the KVLCC2 L7 MMG ship with N'r -0.030 for -0.049 and
// f_alpha 3.2 for 2.747), simulated with hull derivatives that the fit does not reach
// (N'vvr -0.20 for -0.294, Y'vvv -1.30 for -1.607: model error), sampled at 2 Hz with noise
// on every channel (position 0.02 m, heading 0.1 deg, yaw rate 0.05 deg/s, roll 0.05 deg,
// rudder 0.1 deg), the model released 1.5 % slow and yawing a little.
// The fit (f_alpha and N'r, from the published values) on the 20/20 and the 10/10; judged
// on the manoeuvres it did not see: the 35 deg turn's tactical diameter and the 15/15's
// first overshoot, against the truth ship's.
struct SeriesTwin {
  nlohmann::json truth_json;
  Ship truth;
  std::string zz20, zz10;  // the CSV files
};

SeriesTwin make_series_twin(std::uint64_t seed, bool model_error = true) {
  SeriesTwin t;
  std::ifstream in(test::project_path("data/ships/kvlcc2-l7.json"));
  t.truth_json = nlohmann::json::parse(in);
  t.truth_json["forces"]["rudder"]["mmg"]["f_alpha"] = 3.2;
  auto& h = t.truth_json["forces"]["hull"]["mmg"];
  h["n_r"] = -0.030;
  if (model_error) {
    h["n_vvr"] = -0.20;
    h["y_vvv"] = -1.30;
  }
  t.truth = parse_ship_text(t.truth_json.dump(), "truth.json", test::project_path("data/ships"));
  const SimulationModel model = build_simulation_model(t.truth);
  Normal noise(seed);
  auto series = [&](double rudder_deg, const std::string& name) {
    ManoeuvreSetup setup;
    setup.approach_speed_m_s = 1.1725;
    setup.approach_time_s = 10;
    setup.duration_s = 300;
    setup.integrator.time_step_s = 0.05;
    setup.output_interval_s = 0.5;
    // As a model is released from the carriage: 1.5 % slow and yawing a little (the
    // propeller at the nominal speed's self-propulsion rate).
    setup.initial_u_m_s = 0.985 * 1.1725;
    setup.initial_v_m_s = 0.004;
    setup.initial_r_rad_s = 0.08 * kDeg;
    const ManoeuvreRun run = run_zigzag(model, model.parameters, setup, rudder_deg * kDeg, std::abs(rudder_deg) * kDeg);
    EXPECT_TRUE(run.result.completed);
    std::ostringstream o;
    o << "time_s,rudder_deg,heading_deg,x_m,y_m,yaw_rate_deg_s,roll_deg\n" << std::setprecision(10);
    for (const SimulationRecord& r : run.result.records) {
      o << r.time_s << "," << r.state(kRudder) / kDeg + 0.1 * noise() << "," << r.state(kYaw) / kDeg + 0.1 * noise() << ",";
      o << r.state(kX) + 0.02 * noise() << "," << r.state(kY) + 0.02 * noise() << "," << r.state(kR) / kDeg + 0.05 * noise();
      o << "," << r.state(kRoll) / kDeg + 0.05 * noise();
      o << "\n";
    }
    return write_temp(name, o.str());
  };
  t.zz20 = series(20, "twin_zz20_" + std::to_string(seed) + ".csv");
  t.zz10 = series(-10, "twin_zz10_" + std::to_string(seed) + ".csv");
  return t;
}

std::string series_twin_campaign(const SeriesTwin& t, const std::string& segment) {
  const std::string set = R"(, "speed_m_s": 1.1725, "time_step_s": 0.05, "output_interval_s": 0.5)" + segment +
                          R"(, "channels": {"heading_deg": 0.1, "x_m": 0.02, "y_m": 0.02, "yaw_rate_deg_s": 0.05}})";
  return R"({"ship": ")" + test::project_path("data/ships/kvlcc2-l7.json") + R"(",
    "constants": [{"name": "/forces/rudder/mmg/f_alpha", "lower": 1.5, "upper": 4.5},
                  {"name": "/forces/hull/mmg/n_r", "lower": -0.07, "upper": -0.02}],
    "data": [{"type": "time_series", "name": "zz20", "file": ")" + t.zz20 + R"(")" + set +
         R"(, {"type": "time_series", "name": "zz10", "file": ")" + t.zz10 + R"(")" + set + R"(],
    "optimizer": {"global": "GN_DIRECT_L", "global_evaluations": 60, "local": "LN_BOBYQA", "local_evaluations": 300, "threads": 0},
    "statistics": {"interval_basis": "stated", "cross_validation": "none"}})";
}

// The unseen manoeuvres of a ship: the 35 deg port turn's tactical diameter [L] and the
// 15/15 zigzag's first overshoot [deg].
std::array<double, 2> unseen_measures(const Ship& ship) {
  const SimulationModel m = build_simulation_model(ship);
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = 1.1725;
  setup.integrator.time_step_s = 0.05;
  setup.output_interval_s = 0.25;
  setup.duration_s = 200;
  setup.stop_after_heading_change_rad = 190 * kDeg;
  const ManoeuvreRun turn = run_turning(m, m.parameters, setup, -35 * kDeg);
  const TurningMeasures tm = turning_measures(track_samples(turn.result), turn.execute_time_s, "twin");
  setup.stop_after_heading_change_rad.reset();
  setup.duration_s = 120;
  const ManoeuvreRun zz = run_zigzag(m, m.parameters, setup, 15 * kDeg, 15 * kDeg);
  const ZigzagMeasures zm = zigzag_measures(track_samples(zz.result), zz.execute_time_s, 15 * kDeg, 15 * kDeg, "twin");
  return {tm.tactical_diameter_m ? *tm.tactical_diameter_m / ship.particulars.length_pp_m : kNan,
          zm.first_overshoot_rad ? *zm.first_overshoot_rad / kDeg : kNan};
}

struct SeriesFit {
  std::vector<double> theta;
  std::array<double, 2> unseen{};
  std::string status, note;
  double reduced_chi2 = 0;
};

SeriesFit fit_series_twin(const SeriesTwin& t, const std::string& segment) {
  const Campaign c = parse_campaign_text(series_twin_campaign(t, segment), "series-twin.json", {});
  const Problem p = make_problem(c);
  const FitResult r = fit(p, c.fit, "series-twin.json");
  SeriesFit out;
  out.status = r.status;
  for (const auto& k : r.constants) out.theta.push_back(k.value);
  out.unseen = unseen_measures(ship_with_constants(c, out.theta));
  out.note = p.notes.empty() ? "" : p.notes.front();
  out.reduced_chi2 = r.reduced_chi2;
  return out;
}

// A propeller rate that changes during the run, given as the column propeller_rps: a KVLCC2 L7
// (f_alpha 3.2) at 13.5 1/s for 150 s, then at 10.5 1/s (the self-propulsion rate of the
// approach is 11.85), under a measured rudder history of +-20 deg every 25 s, with noise.
// The truth's second half starts from the first half's final state (heave and pitch from
// rest: small for this ship's linear hydrostatics). Fitted: f_alpha alone, on heading, x, y
// and yaw rate, with the column (each segment at its mean rate) and without it (the data
// set's self-propulsion rate throughout).
TEST(TimeSeries, APropellerRateColumnDrivesEachSegment) {
  nlohmann::json truth_json = nlohmann::json::parse(std::ifstream(test::project_path("data/ships/kvlcc2-l7.json")));
  truth_json["forces"]["rudder"]["mmg"]["f_alpha"] = 3.2;
  const Ship truth = parse_ship_text(truth_json.dump(), "truth.json", test::project_path("data/ships"));
  const SimulationModel model = build_simulation_model(truth);
  std::vector<double> times, rudder;
  for (int k = 0; k <= 12; ++k) {
    const double t = 25.0 * k, a = k == 0 ? 0.0 : (k % 2 ? 20.0 : -20.0);
    if (k > 0) times.push_back(t - 23.0), rudder.push_back(rudder.back());  // held, then 2 s to the next
    times.push_back(t + (k == 0 ? 0.0 : 2.0));
    rudder.push_back(a);
  }
  auto piece = [&](double from, double to) {  // the history over [from, to], from 0
    std::vector<double> t, a;
    for (double s = from; s <= to + 1e-9; s += 0.5) {
      t.push_back(s - from);
      a.push_back(interpolate_held(times, rudder, s) * kDeg);
    }
    return std::make_pair(t, a);
  };
  ManoeuvreSetup setup;
  setup.approach_speed_m_s = 1.1725;
  setup.integrator.time_step_s = 0.05;
  setup.output_interval_s = 0.5;
  setup.rudder_angle_prescribed = true;
  setup.duration_s = 150;
  setup.propeller_rps = 13.5;
  const auto [t1, a1] = piece(0, 150);
  const ManoeuvreRun first = run_rudder_history(model, model.parameters, setup, t1, a1);
  ASSERT_TRUE(first.result.completed) << first.result.message;
  const auto& end = first.result.records.back().state;
  setup.propeller_rps = 10.5;
  setup.initial_u_m_s = end(kU), setup.initial_v_m_s = end(kV), setup.initial_r_rad_s = end(kR);
  setup.initial_heading_rad = end(kYaw), setup.initial_roll_rad = end(kRoll), setup.initial_roll_rate_rad_s = end(kP);
  const auto [t2, a2] = piece(150, 300);
  const ManoeuvreRun second = run_rudder_history(model, model.parameters, setup, t2, a2);
  ASSERT_TRUE(second.result.completed) << second.result.message;
  Normal noise(7);
  std::ostringstream with, without;
  with << "time_s,rudder_deg,heading_deg,x_m,y_m,yaw_rate_deg_s,propeller_rps\n" << std::setprecision(10);
  without << "time_s,rudder_deg,heading_deg,x_m,y_m,yaw_rate_deg_s\n" << std::setprecision(10);
  for (int half = 0; half < 2; ++half) {
    const ManoeuvreRun& run = half ? second : first;
    for (std::size_t i = half ? 1 : 0; i < run.result.records.size(); ++i) {
      const SimulationRecord& r = run.result.records[i];
      std::ostringstream row;
      row << std::setprecision(10) << r.time_s + 150.0 * half << "," << r.state(kRudder) / kDeg + 0.1 * noise() << ","
          << r.state(kYaw) / kDeg + 0.1 * noise() << "," << r.state(kX) + (half ? end(kX) : 0.0) + 0.02 * noise() << ","
          << r.state(kY) + (half ? end(kY) : 0.0) + 0.02 * noise() << "," << r.state(kR) / kDeg + 0.05 * noise();
      with << row.str() << "," << (half ? 10.5 : 13.5) << "\n";
      without << row.str() << "\n";
    }
  }
  auto fitted = [&](const std::string& file) {
    const std::string text = R"({"ship": ")" + test::project_path("data/ships/kvlcc2-l7.json") + R"(",
      "constants": [{"name": "/forces/rudder/mmg/f_alpha", "lower": 1.5, "upper": 4.5}],
      "data": [{"type": "time_series", "name": "steps", "file": ")" + file + R"(", "speed_m_s": 1.1725,
                "time_step_s": 0.05, "output_interval_s": 0.5,
                "channels": {"heading_deg": 0.1, "x_m": 0.02, "y_m": 0.02, "yaw_rate_deg_s": 0.05}}],
      "optimizer": {"global": "none", "local": "LN_BOBYQA", "local_evaluations": 200, "threads": 0},
      "statistics": {"cross_validation": "none"}})";
    const Campaign c = parse_campaign_text(text, "rps.json", {});
    const Problem p = make_problem(c);
    const FitResult r = fit(p, c.fit, "rps.json");
    EXPECT_EQ(r.status, "converged") << r.message;
    std::cout << file << ": f_alpha " << r.constants[0].value << ", reduced chi2 " << r.reduced_chi2 << "\n  "
              << p.notes.at(0) << "\n";
    return std::make_tuple(r.constants[0].value, r.reduced_chi2, p.notes.at(0));
  };
  const auto [f_with, chi2_with, note_with] = fitted(write_temp("rps_with.csv", with.str()));
  const auto [f_without, chi2_without, note_without] = fitted(write_temp("rps_without.csv", without.str()));
  EXPECT_NEAR(f_with, 3.2, 0.05);
  EXPECT_GT(std::abs(f_without - 3.2), 3 * std::abs(f_with - 3.2));
  EXPECT_LT(chi2_with, 2.0);
  EXPECT_GT(chi2_without, 2 * chi2_with);
  EXPECT_NE(note_with.find("the propeller rate held at each segment's mean of the column propeller_rps"), std::string::npos);
  EXPECT_EQ(note_without.find("propeller_rps"), std::string::npos);
}

TEST(TimeSeries, SegmentsBeatOneShootingOnACourseUnstableTwinWithModelError) {
  const SeriesTwin t = make_series_twin(31);
  {
    const SimulationModel m = build_simulation_model(t.truth);
    const double rps = self_propulsion_rps(m, m.parameters, 1.1725);
    EXPECT_GT(linearised_scales(m, m.parameters, 1.1725, rps).unstable_rate_1_s, 0.003) << "the truth ship is course-unstable";
  }
  const std::array<double, 2> truth = unseen_measures(t.truth);
  const std::array<double, 2> declared = unseen_measures(load_ship(test::project_path("data/ships/kvlcc2-l7.json")));
  const SeriesFit seg = fit_series_twin(t, "");
  const SeriesFit whole = fit_series_twin(t, R"(, "segment_s": "whole")");
  std::cout << std::setprecision(4) << "truth: f_alpha 3.2, N'r -0.030; TD " << truth[0] << " L, 15/15 overshoot " << truth[1]
            << " deg\ndeclared: TD " << declared[0] << " L, overshoot " << declared[1] << " deg\n";
  for (const auto* f : {&seg, &whole})
    std::cout << (f == &seg ? "segments" : "one shooting") << " (" << f->note << "): " << f->status << ", f_alpha "
              << f->theta[0] << ", N'r " << f->theta[1] << ", reduced chi2 " << f->reduced_chi2 << "; TD " << f->unseen[0]
              << " L, overshoot " << f->unseen[1] << " deg\n";
  ASSERT_EQ(seg.status, "converged");
  ASSERT_EQ(whole.status, "converged");
  EXPECT_NE(seg.note.find("segments of about 20.37"), std::string::npos) << seg.note;  // one yaw time constant
  EXPECT_NE(whole.note.find("one shooting"), std::string::npos) << whole.note;
  // Measured: segments f_alpha 3.156, N'r -0.0273, reduced chi2 1.4; one shooting 3.451,
  // -0.0338, 3141. The segments' residuals are at the noise; one shooting's are the drift.
  // Under the hull model error the best constants are not the truth's, but near it.
  EXPECT_NEAR(seg.theta[0], 3.2, 0.1);
  EXPECT_NEAR(seg.theta[1], -0.030, 0.004);
  EXPECT_LT(std::abs(seg.theta[0] - 3.2), 0.5 * std::abs(whole.theta[0] - 3.2));
  EXPECT_LT(seg.reduced_chi2, 3.0);
  EXPECT_GT(whole.reduced_chi2, 100 * seg.reduced_chi2);
  // The unseen 15/15 overshoot (truth 10.84 deg): segments 11.35, one shooting 9.24,
  // declared 7.79. The tactical diameter (truth 2.33 L): 2.45 and 2.50 L, declared 3.10 L.
  EXPECT_LT(std::abs(seg.unseen[1] - truth[1]), 0.5 * std::abs(whole.unseen[1] - truth[1]));
  EXPECT_LT(std::abs(seg.unseen[1] - truth[1]), 0.25 * std::abs(declared[1] - truth[1]));
  EXPECT_LT(std::abs(seg.unseen[0] - truth[0]), std::abs(whole.unseen[0] - truth[0]));
  EXPECT_LT(std::abs(seg.unseen[0] - truth[0]), 0.3 * std::abs(declared[0] - truth[0]));
}

// The coverage of the segments' 95 % intervals in repeated trials (docs/calibration.md,
// "Segments"): the twin without model error (so the truth is a point the model can reach),
// `draws` noise draws from seed `first_seed`, each fitted with the default segments; counts
// the intervals of f_alpha and N'r that hold the truth.
struct Coverage {
  int hits[2] = {0, 0}, draws = 0;
  double mean[2] = {0, 0}, scatter[2] = {0, 0}, mean_se[2] = {0, 0};
  std::string basis;
};
Coverage segment_interval_coverage(std::uint64_t first_seed, int draws) {
  const double truth[2] = {3.2, -0.030};
  Coverage c;
  double s1[2] = {0, 0}, s2[2] = {0, 0};
  for (int d = 0; d < draws; ++d) {
    const SeriesTwin t = make_series_twin(first_seed + std::uint64_t(d), false);
    const Campaign campaign = parse_campaign_text(series_twin_campaign(t, ""), "series-twin.json", {});
    const FitResult r = fit(make_problem(campaign), campaign.fit, "series-twin.json");
    if (r.status != "converged") continue;
    ++c.draws;
    c.basis = r.interval_basis;
    for (int k = 0; k < 2; ++k) {
      const ConstantResult& x = r.constants[std::size_t(k)];
      if (x.interval_low && x.interval_high) c.hits[k] += *x.interval_low <= truth[k] && truth[k] <= *x.interval_high;
      c.mean_se[k] += x.standard_error.value_or(0.0);
      s1[k] += x.value;
      s2[k] += x.value * x.value;
    }
  }
  for (int k = 0; k < 2; ++k) {
    c.mean[k] = s1[k] / c.draws;
    c.scatter[k] = std::sqrt(std::max(0.0, s2[k] / c.draws - c.mean[k] * c.mean[k]));
    c.mean_se[k] /= c.draws;
    std::cout << (k ? "N'r" : "f_alpha") << ": " << c.hits[k] << " of " << c.draws << " intervals hold the truth (basis "
              << c.basis << "); mean " << c.mean[k] << " (truth " << truth[k] << "), scatter " << c.scatter[k]
              << ", mean standard error " << c.mean_se[k] << "\n";
  }
  return c;
}

// 24 draws (seeds 1000-1023), fixed: at least 20 of the 24 intervals of each constant hold
// the truth (95 % would expect 22.8). The intervals of one shooting's covariance, before the
// segments' errors were taken as correlated, held it in 48 % (N'r) and 76 % (f_alpha) of 50
// draws and would fail here; and the standard error is the scatter's within a third.
TEST(TimeSeries, SegmentIntervalsCoverTheTruthInRepeatedTrials) {
  const Coverage c = segment_interval_coverage(1000, 24);
  ASSERT_GE(c.draws, 22);
  EXPECT_EQ(c.basis, "clustered");
  for (int k = 0; k < 2; ++k) {
    EXPECT_GE(c.hits[k], c.draws - 4) << k;
    EXPECT_NEAR(c.mean_se[k] / c.scatter[k], 1.0, 0.35) << k;
  }
}

// The same with more draws, a measurement run by hand (about 1 min for 50 draws):
//   DISSEL_COVERAGE_SEED=2000 DISSEL_COVERAGE_DRAWS=50 build/bin/calibration_test \
//     --gtest_also_run_disabled_tests --gtest_filter='*SegmentIntervalCoverageTable*'
TEST(TimeSeries, DISABLED_SegmentIntervalCoverageTable) {
  const char* seed = std::getenv("DISSEL_COVERAGE_SEED");
  const char* draws = std::getenv("DISSEL_COVERAGE_DRAWS");
  segment_interval_coverage(seed ? std::stoull(seed) : 1000, draws ? std::stoi(draws) : 50);
}

// The table of docs/calibration.md ("Segments"): the same twin fitted with segments of 10 to
// 160 s and with one shooting. A measurement, run by hand:
//   build/bin/calibration_test --gtest_also_run_disabled_tests --gtest_filter='*SegmentLengthTable*'
TEST(TimeSeries, DISABLED_SegmentLengthTable) {
  const SeriesTwin t = make_series_twin(31);
  const std::array<double, 2> truth = unseen_measures(t.truth);
  std::cout << std::setprecision(4) << "truth: f_alpha 3.2, N'r -0.030; TD " << truth[0] << " L, 15/15 overshoot "
            << truth[1] << " deg\n| segment_s | segments (zz20) | f_alpha | N'r | reduced chi2 | TD [L] | 15/15 overshoot [deg] |\n";
  for (const char* L : {"10", "20.37", "40", "81.5", "160", "\"whole\""}) {
    const SeriesFit f = fit_series_twin(t, std::string(R"(, "segment_s": )") + L);
    const std::size_t at = f.note.find(": ");
    std::cout << "| " << L << " | " << f.note.substr(at + 2, f.note.find(" (") - at - 2) << " | " << f.theta[0] << " | "
              << f.theta[1] << " | " << f.reduced_chi2 << " | " << f.unseen[0] << " | " << f.unseen[1] << " |\n";
  }
}

TEST(BadInput, TimeSeriesFaultsNameTheFileLineAndColumn) {
  const std::string ks = R"([{"name": "k_s", "lower": 1, "upper": 2, "start": 1.5}])";
  auto campaign = [&](const std::string& name, const std::string& csv) {
    const std::string file = write_temp(name, csv);
    return std::make_pair(file, minimal_campaign(ks, R"([{"type": "time_series", "name": "zz", "file": ")" + file +
                                                         R"(", "speed_m_s": 1.1725, "channels": {"heading_deg": 0.5}}])"));
  };
  auto expect = [&](const std::pair<std::string, std::string>& fc, const std::string& where, const std::string& what) {
    try {
      const Campaign c = parse_campaign_text(fc.second, "bad.json", {});
      (void)make_problem(c);
      ADD_FAILURE() << "no error; expected one at " << where;
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(fc.first), std::string::npos) << m;
      EXPECT_NE(m.find(where), std::string::npos) << m;
      EXPECT_NE(m.find(what), std::string::npos) << m;
    }
  };
  std::string good = "time_s,rudder_deg,heading_deg\n";
  for (int i = 0; i <= 60; ++i) good += std::to_string(i) + ",5," + std::to_string(0.5 * i) + "\n";
  // A good one loads and makes a problem.
  EXPECT_NO_THROW((void)make_problem(parse_campaign_text(campaign("ts_good.csv", good).second, "good.json", {})));
  expect(campaign("ts_time.csv", "time_s,rudder_deg,heading_deg\n0,0,0\n1,0,0\n1,0,0\n"), "line 4, column time_s",
         "times strictly increasing");
  expect(campaign("ts_nan.csv", "time_s,rudder_deg,heading_deg\n0,0,0\n1,nan,0\n"), "line 3, column rudder_deg",
         "a finite number");
  expect(campaign("ts_unit.csv", "time_s,rudder_deg,heading_deg\n0,0,0\n1,-150,0\n"), "line 3, column rudder_deg",
         "within +-90");
  expect(campaign("ts_short.csv", "time_s,rudder_deg,heading_deg\n0,0,0\n1,5,0\n2,5,1\n"), "column time_s",
         "yaw time constant");
  expect(campaign("ts_ragged.csv", "time_s,rudder_deg,heading_deg\n0,0,0\n1,5\n"), "line 3", "3 cells");
}

TEST(BadInput, OffsetFaultsNameTheFileAndTheField) {
  const std::string ks = R"([{"name": "k_s", "lower": 1, "upper": 2, "start": 1.5}])";
  const std::string csv = write_temp("offsets.csv",
                                     "run,beta_deg,delta_deg,heel_deg,speed_kn,sway_kN,yaw_kNm,roll_kNm\n"
                                     "a,0,10,0,2,1,2,0.1\nb,4,0,0,2,2,3,0.2\nc,0,-10,0,1.5,-1,-2,-0.1\n");
  auto captive = [&](const std::string& extra) {
    return minimal_campaign(ks, R"([{"type": "captive", "file": ")" + csv +
                                    R"(", "components": ["sway_kN", "yaw_kNm"], "relative_uncertainty": 0.1)" + extra + "}]");
  };
  // Each error names the campaign file and the JSON pointer of the field.
  expect_input_error(captive(R"(, "fit_offsets": ["sway_kn"])"), "bad.json: /data/0/fit_offsets/0");
  expect_input_error(captive(R"(, "fit_offsets": ["sway_kn"])"), "the unknown component \"sway_kn\"");
  expect_input_error(captive(R"(, "fit_offsets": ["roll_kNm"])"), "\"roll_kNm\", which is not in the data set's \"components\"");
  expect_input_error(captive(R"(, "fit_offsets": ["sway_kN", "sway_kN"])"), "/data/0/fit_offsets/1");
  expect_input_error(captive(R"(, "fit_offsets": [])"), "/data/0/fit_offsets");
  expect_input_error(captive(R"(, "fit_offsets": ["yaw_kNm"], "offset_scaling": "quadratic")"), "/data/0/offset_scaling");
  expect_input_error(captive(R"(, "offset_scaling": "constant")"), "bad.json: /data/0/offset_scaling");
  expect_input_error(captive(R"(, "fit_offsets": ["yaw_kNm"], "offset_scaling": "constant", "offset_reference_speed_kn": 2)"),
                     "/data/0/offset_reference_speed_kn");
  expect_input_error(captive(R"(, "fit_offsets": ["yaw_kNm"], "offset_reference_speed_kn": -2)"),
                     "/data/0/offset_reference_speed_kn");
  // A data set whose one run cannot determine an offset apart from the model.
  expect_input_error(minimal_campaign(ks, R"([{"type": "captive", "file": ")" + csv +
                                              R"(", "runs": ["b"], "components": ["sway_kN"], "relative_uncertainty": 0.1, "fit_offsets": ["sway_kN"]}])"),
                     "measured in 1 run (b)");
  // Offsets on a free-running data set.
  expect_input_error(minimal_campaign(ks, R"([{"type": "turning", "speed_m_s": 1.1725, "fit_offsets": ["advance_lpp"], "runs": [{"run": "p35", "rudder_deg": -35, "measured": {"advance_lpp": 3.11}, "uncertainty": {"advance_lpp": 0.05}}]}])"),
                     "bad.json: /data/0/fit_offsets: expected data-set offsets only on a captive data set");
  // A good declaration parses, with the default dynamic scaling at the highest speed.
  const Campaign good = parse_campaign_text(captive(R"(, "fit_offsets": ["yaw_kNm", "sway_kN"])"), "good.json", {});
  ASSERT_EQ(good.offsets.size(), 2u);
  EXPECT_EQ(good.offsets[0].component, "yaw_kNm");
  EXPECT_EQ(good.offsets[0].scaling, DatasetOffset::Scaling::kDynamic);
  EXPECT_NEAR(good.offsets[0].reference_speed_m_s, 2.0 * 1852.0 / 3600.0, 1e-12);
  const Problem p = make_problem(good);
  // Run c is at 1.5 kn: its coefficient is (1.5 / 2)^2.
  EXPECT_NEAR(p.offsets[0].coefficients[5], 0.5625, 1e-12);
  EXPECT_EQ(p.offsets[0].coefficients[4], 0.0);  // run c's sway: the other offset's
  EXPECT_NEAR(p.offsets[1].coefficients[4], 0.5625, 1e-12);
}

TEST(BadInput, ProblemOffsetsThatTheDataCannotDetermine) {
  Normal noise(8);
  const Problem base = decay_problem(2.0, 0.7, 0.05, noise);
  FitOptions o = quiet_local();
  Problem p = base;
  std::vector<double> one(8, 0.0);
  one[3] = 1.0;
  p.offsets = {OffsetSpec{"y offset", "1", one, ""}};
  EXPECT_THROW(fit(p, o, "x"), InputError);  // touches one measurement
  p.offsets = {OffsetSpec{"first", "1", std::vector<double>(8, 1.0), ""}, OffsetSpec{"second", "1", std::vector<double>(8, 2.0), ""}};
  EXPECT_THROW(fit(p, o, "x"), InputError);  // two offsets the data cannot tell apart
  p.offsets = {OffsetSpec{"a", "1", std::vector<double>(8, 1.0), ""}};
  EXPECT_THROW(fit(p, o, "x"), InputError);  // named like a constant
}

// An offset's error names where the input declares it (the campaign's JSON pointer).
TEST(BadInput, OffsetErrorsNameTheirPointer) {
  Normal noise(8);
  Problem p = decay_problem(2.0, 0.7, 0.05, noise);
  std::vector<double> one(8, 0.0);
  one[3] = 1.0;
  p.offsets = {OffsetSpec{"y offset", "1", one, "/data/2/fit_offsets/1"}};
  try {
    fit(p, quiet_local(), "campaign.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("campaign.json"), std::string::npos) << m;
    EXPECT_NE(m.find("/data/2/fit_offsets/1"), std::string::npos) << m;
    EXPECT_NE(m.find("y offset"), std::string::npos) << m;
  }
}

// The intervals do not depend on a constant's units: the decay rate declared in units 1e12
// times smaller (its Jacobian column 1e12 times shorter than the amplitude's, beyond an
// unscaled pseudo-inverse's 1e-8 threshold) gets the same interval, scaled.
TEST(Intervals, IndependentOfTheConstantsUnits) {
  Normal noise(31);
  const Problem p = decay_problem(2.0, 0.7, 0.05, noise);
  Problem q = p;
  const double k = 1e12;
  q.constants[1] = {"b_in_small_units", 0.01 * k, 3.0 * k, 0.5 * k};
  q.predict = [&p, k](const std::vector<double>& th) { return p.predict({th[0], th[1] / k}); };
  FitOptions o = quiet_local();
  o.interval_basis = "stated";
  const FitResult a = fit(p, o, "decay"), b = fit(q, o, "decay");
  ASSERT_EQ(a.status, "converged") << a.message;
  ASSERT_EQ(b.status, "converged") << b.message;
  ASSERT_TRUE(a.constants[1].standard_error && b.constants[1].standard_error);
  EXPECT_TRUE(b.constants[1].identifiable);
  EXPECT_NEAR(b.constants[1].value / k, a.constants[1].value, 1e-6);
  EXPECT_NEAR(*b.constants[1].standard_error / k / *a.constants[1].standard_error, 1.0, 1e-3);
  EXPECT_NEAR(*b.constants[0].standard_error / *a.constants[0].standard_error, 1.0, 1e-3);
}

TEST(BadInput, NanObjectiveIsFlaggedNotFatal) {
  Normal noise(5);
  Problem p = decay_problem(2.0, 0.7, 0.05, noise);
  auto good = p.predict;
  // NaN wherever b > 1: the optimiser must steer around it, and count the failures.
  p.predict = [good](const std::vector<double>& th) {
    Prediction pr = good(th);
    if (th[1] > 1.0) pr.values[3] = std::nan("");
    return pr;
  };
  FitOptions o = quiet_local();
  o.global_algorithm = "GN_DIRECT_L";
  o.global_evaluations = 60;
  const FitResult r = fit(p, o, "nan");
  EXPECT_EQ(r.status, "converged");
  EXPECT_GT(r.failed_evaluations, 0);
  EXPECT_NE(r.message.find("non-finite prediction"), std::string::npos) << r.message;
  EXPECT_NEAR(r.constants[1].value, 0.7, 0.1);

  // NaN everywhere: a failed result with the reason, no crash, no hang.
  p.predict = [](const std::vector<double>&) { return Prediction{std::vector<double>(8, std::nan("")), true, ""}; };
  const FitResult f = fit(p, o, "nan");
  EXPECT_EQ(f.status, "failed");
  EXPECT_NE(f.message.find("no evaluation of the model succeeded"), std::string::npos) << f.message;
  EXPECT_LE(f.evaluations, o.global_evaluations + o.local_evaluations + 2);
}

TEST(BadInput, ProblemLevelChecks) {
  Normal noise(6);
  Problem p = decay_problem(2.0, 0.7, 0.05, noise);
  FitOptions o = quiet_local();
  Problem q = p;
  q.constants[0].start = 9.0;
  EXPECT_THROW(fit(q, o, "x"), InputError);
  q = p;
  q.measurements.clear();
  EXPECT_THROW(fit(q, o, "x"), InputError);
  q = p;
  q.measurements[2].uncertainty = 0.0;
  EXPECT_THROW(fit(q, o, "x"), InputError);
  q = p;
  q.constants[1].upper = std::numeric_limits<double>::infinity();
  EXPECT_THROW(fit(q, o, "x"), InputError);
}

// ---- Checkpoint and determinism --------------------------------------------------------

TEST(Checkpoint, RerunReplaysEveryEvaluation) {
  Normal noise(9);
  Problem p = decay_problem(2.0, 0.7, 0.05, noise);
  FitOptions o = quiet_local();
  o.global_algorithm = "GN_CRS2_LM";
  o.global_evaluations = 80;
  o.cross_validation = "refit";
  o.cross_validation_evaluations = 30;
  o.checkpoint_path = write_temp("checkpoint.json", "");
  std::filesystem::remove(o.checkpoint_path);
  const FitResult a = fit(p, o, "decay");
  ASSERT_GT(a.evaluations, 0);
  const FitResult b = fit(p, o, "decay");
  EXPECT_EQ(b.evaluations, 0);  // everything from the checkpoint
  EXPECT_GT(b.cached_evaluations, 0);
  EXPECT_EQ(a.theta, b.theta);
  // A checkpoint of another problem is refused.
  Problem other = p;
  other.fingerprint = "another";
  EXPECT_THROW(fit(other, o, "decay"), InputError);
}

TEST(Determinism, SameSeedSameResult) {
  Normal noise(10);
  const Problem p = decay_problem(2.0, 0.7, 0.05, noise);
  FitOptions o = quiet_local();
  o.global_algorithm = "GN_ISRES";
  o.global_evaluations = 150;
  o.multistart = 3;
  o.seed = 42;
  const FitResult a = fit(p, o, "decay"), b = fit(p, o, "decay");
  EXPECT_EQ(a.theta, b.theta);
  ASSERT_EQ(a.stages.size(), b.stages.size());
  for (std::size_t k = 0; k < a.stages.size(); ++k) EXPECT_EQ(a.stages[k].theta, b.stages[k].theta);
}

TEST(CaptiveSigns, FileConventionAtTheBoundary) {
  const CaptiveCondition c = captive_condition_from_file(4.0, -10.0, 2.0, 18.0);
  EXPECT_NEAR(c.drift_rad, -4.0 * kCaptiveFileDegree, 1e-15);
  EXPECT_NEAR(c.rudder_rad, -10.0 * kCaptiveFileDegree, 1e-15);
  EXPECT_NEAR(c.heel_rad, 2.0 * kCaptiveFileDegree, 1e-15);
  EXPECT_NEAR(c.speed_m_s, 18.0 * 1852.0 / 3600.0, 1e-12);
  Wrench<double> w;
  w.force << 1000, 2000, 0;
  w.moment << 3000, 0, 4000;
  const auto f = captive_components_to_file(w);
  EXPECT_EQ(f, (std::array<double, 4>{1, 2, 4, -3}));
}

}  // namespace
}  // namespace dissel::calibration
