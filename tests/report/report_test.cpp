// dissel report, tested as a reader sees it: the small campaign tests/report/small.json runs
// through the built program; every number on the HTML page (each carries its JSON pointer in
// data-key) must match report.json, and no number may appear on the page without one; the
// page must be self-contained; headless Chromium must open it without a console message (a
// negative control proves that the detection catches one), take a screenshot and render the
// same numbers in its DOM. Bad campaigns must stop with exit code 2 and leave no folder.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest-spi.h>

#include "support/test_util.h"
#include "support/text_files.h"

namespace dissel::test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const char* kChromium = "/usr/bin/chromium";

struct Proc {
  int exit_code = -1;
  std::string out, err;
};

// Runs a shell command, stdout captured, stderr into a file.
Proc shell(const std::string& command, const fs::path& err_file) {
  Proc r;
  FILE* pipe = ::popen((command + " 2>" + quoted(err_file.string())).c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_text(err_file);
  return r;
}

std::string unescape(std::string s) {
  const std::vector<std::pair<std::string, std::string>> e = {
      {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&#39;", "'"}, {"&amp;", "&"}};
  for (const auto& [from, to] : e) {
    std::size_t p = 0;
    while ((p = s.find(from, p)) != std::string::npos) {
      s.replace(p, from.size(), to);
      p += to.size();
    }
  }
  return s;
}

// Every <span ... data-key="PTR">TEXT</span> of a page. Scanned by hand: std::regex recurses
// per character and overflows the stack on a page with megabytes of base64 images.
std::vector<std::pair<std::string, std::string>> keyed_values(const std::string& html) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::string attr = "data-key=\"";
  for (std::size_t p = html.find(attr); p != std::string::npos; p = html.find(attr, p + 1)) {
    const std::size_t open = html.rfind('<', p);
    if (open == std::string::npos || html.compare(open, 5, "<span") != 0) {
      ADD_FAILURE() << "data-key outside a span at byte " << p;
      continue;
    }
    const std::size_t key_end = html.find('"', p + attr.size());
    const std::size_t text_begin = html.find('>', key_end) + 1;
    const std::size_t text_end = html.find("</span>", text_begin);
    out.emplace_back(unescape(html.substr(p + attr.size(), key_end - p - attr.size())),
                     unescape(html.substr(text_begin, text_end - text_begin)));
  }
  return out;
}

// Half a unit of the last digit shown: the rounding the page may have applied.
double shown_tolerance(const std::string& text) {
  const std::size_t e = text.find_first_of("eE");
  const std::string mantissa = text.substr(0, e);
  const std::size_t dot = mantissa.find('.');
  const int decimals = dot == std::string::npos ? 0 : int(mantissa.size() - dot - 1);
  const double exponent = e == std::string::npos ? 0.0 : std::atof(text.c_str() + e + 1);
  return 0.5000001 * std::pow(10.0, exponent - decimals);
}

// Checks every keyed value against the report; returns how many numbers were matched.
int check_against_report(const std::string& html, const Json& report, const std::string& what) {
  int numbers = 0;
  const auto values = keyed_values(html);
  EXPECT_GT(values.size(), 50u) << what << ": too few keyed values";
  for (const auto& [ptr, text] : values) {
    const Json::json_pointer jp(ptr);
    if (!report.contains(jp)) {
      ADD_FAILURE() << what << ": " << ptr << " is not in report.json";
      continue;
    }
    const Json& v = report.at(jp);
    if (v.is_null()) {
      EXPECT_EQ(text, "—") << what << ": " << ptr;
    } else if (v.is_number()) {
      char* end = nullptr;
      const double shown = std::strtod(text.c_str(), &end);
      EXPECT_TRUE(end != text.c_str() && *end == '\0') << what << ": " << ptr << " shows '" << text << "'";
      EXPECT_NEAR(shown, v.get<double>(), shown_tolerance(text)) << what << ": " << ptr << " shows '" << text << "'";
      ++numbers;
    } else if (v.is_string()) {
      EXPECT_EQ(text, v.get<std::string>()) << what << ": " << ptr;
    } else {
      ADD_FAILURE() << what << ": " << ptr << " is neither number, string nor null";
    }
  }
  return numbers;
}

// The page's visible text with every keyed value, the style sheet, the title and every tag
// taken out.
std::string unkeyed_text(const std::string& html) {
  std::string out;
  std::size_t p = 0;
  while (p < html.size()) {
    if (html[p] != '<') {
      out += html[p++];
      continue;
    }
    auto skip_to = [&](const std::string& end) {
      const std::size_t e = html.find(end, p);
      p = e == std::string::npos ? html.size() : e + end.size();
      out += ' ';
    };
    if (html.compare(p, 7, "<style>") == 0) {
      skip_to("</style>");
    } else if (html.compare(p, 7, "<title>") == 0) {
      skip_to("</title>");
    } else if (html.compare(p, 5, "<span") == 0 && html.substr(p, html.find('>', p) - p).find("data-key=") != std::string::npos) {
      skip_to("</span>");
    } else {
      skip_to(">");
    }
  }
  return unescape(out);
}

// The text without the names that hold digits but are not numbers.
std::string without_names(const std::string& text) {
  std::string out;
  static const std::vector<std::string> names = {"MSC.137(76)", "SHA-256", "report.json", "time to 90°", "time to 180°"};
  for (std::size_t p = 0; p < text.size();) {
    bool skipped = false;
    for (const auto& n : names)
      if (text.compare(p, n.size(), n) == 0) {
        out += ' ';
        p += n.size();
        skipped = true;
        break;
      }
    if (!skipped) out += text[p++];
  }
  return out;
}

struct Chromium {
  int exit_code = -1;
  std::string dom, console;  // the rendered DOM and the console lines of the log
};

Chromium chromium(const fs::path& page, const fs::path& work, const std::string& extra) {
  const std::string cmd = std::string("timeout 120 ") + kChromium +
                          " --headless --no-sandbox --disable-gpu --no-first-run --user-data-dir=" +
                          quoted((work / "chromium-profile").string()) + " --enable-logging=stderr --v=0 " + extra +
                          " file://" + page.string();
  const Proc r = shell(cmd, work / "chromium.err");
  Chromium c;
  c.exit_code = r.exit_code;
  c.dom = r.out;
  std::istringstream lines(r.err);
  for (std::string line; std::getline(lines, line);)
    if (line.find(":CONSOLE") != std::string::npos || line.find("Uncaught") != std::string::npos) c.console += line + "\n";
  return c;
}

// Every number of the page is in report.json.
void check_page_numbers(const fs::path& out, const Json& report, int at_least = 200) {
  const std::string html = read_text(out / "report.html");
  const int numbers = check_against_report(html, report, "report.html");
  EXPECT_GT(numbers, at_least);
  // No number on the page without its data-key (names that are not numbers are listed).
  std::string text = unkeyed_text(html);
  text = without_names(text);
  const std::size_t digit = text.find_first_of("0123456789");
  EXPECT_EQ(digit, std::string::npos) << "a number without data-key: ..."
                                      << text.substr(digit == std::string::npos ? 0 : (digit > 80 ? digit - 80 : 0), 160);
}

// The page needs nothing but itself.
void check_self_contained(const fs::path& out) {
  const std::string html = read_text(out / "report.html");
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  // Every image is an embedded PNG, one per plot file.
  std::size_t images = 0, p = 0;
  while ((p = html.find("<img ", p)) != std::string::npos) {
    const std::size_t src = html.find("src=\"", p);
    EXPECT_EQ(html.compare(src + 5, 22, "data:image/png;base64,"), 0);
    ++images;
    ++p;
  }
  std::size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(out / "plots")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(images, pngs);
  EXPECT_GE(pngs, 10u);  // hull, captive parity and drift (and rudder), 6 manoeuvres, inverse
}

const Json& at(const Json& j, const std::string& pointer) { return j.at(Json::json_pointer(pointer)); }

class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!fs::exists(fs::path(DISSEL_SHARED_DATA_DIR) / "5514_captive.csv")) return;
    dir_ = fs::temp_directory_path() / ("dissel_report_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path campaign = fs::path(DISSEL_SOURCE_DIR) / "tests/report/small.json";
    run_ = shell("cd " + quoted(dir_.string()) + " && " + quoted(DISSEL_CLI_PATH) + " report " + quoted(campaign.string()) +
                     " --out out",
                 dir_ / "stderr.txt");
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  void SetUp() override {
    if (dir_.empty()) GTEST_SKIP() << "../shared/data/5514_captive.csv is not there: the report campaign needs it";
  }
  static fs::path out() { return dir_ / "out"; }
  static Json report() { return Json::parse(read_text(out() / "report.json")); }

  static inline fs::path dir_;
  static inline Proc run_;
};

TEST_F(ReportTest, SmallCampaignWritesTheReport) {
  ASSERT_EQ(run_.exit_code, 0) << run_.err;
  EXPECT_TRUE(fs::is_regular_file(out() / "report.html"));
  EXPECT_TRUE(fs::is_regular_file(out() / "report.json"));
  EXPECT_TRUE(fs::is_regular_file(out() / "plots/hull.png"));
  EXPECT_TRUE(fs::is_regular_file(out() / "ship-calibrated.json"));
  // Nothing of the staging folder is left beside the report.
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".out.tmp"), std::string::npos) << e.path();
  // Progress: one "[k/N] ... s" line per step, the last k equal to N.
  const std::regex step("\\[(\\d+)/(\\d+)\\] [^\\n]* (\\d+\\.\\d) s\\n");
  int last = 0, total = 0;
  for (auto it = std::sregex_iterator(run_.err.begin(), run_.err.end(), step); it != std::sregex_iterator(); ++it) {
    last = std::stoi((*it)[1].str());
    total = std::stoi((*it)[2].str());
  }
  EXPECT_GT(total, 5) << run_.err;
  EXPECT_EQ(last, total) << run_.err;

  const Json r = report();
  // The 12-evaluation fit did not meet its tolerance: the status says so, the report warns,
  // and the campaign's acceptance of it is what lets the fitted ship be used.
  EXPECT_EQ(r["calibration"]["status"], "budget_exhausted");
  EXPECT_EQ(r["calibration"]["accept_budget_exhausted"], true);
  bool warned = false;
  for (const auto& w : r["warnings"]) warned = warned || w.get<std::string>().find("evaluation budget ran out") != std::string::npos;
  EXPECT_TRUE(warned) << r["warnings"].dump();
  // Every section of the issue is there, with its numbers.
  EXPECT_GT(at(r, "/ship/particulars/length_pp_m").get<double>(), 100.0);
  EXPECT_GT(at(r, "/ship/hull/triangles").get<int>(), 1000);
  EXPECT_FALSE(at(r, "/ship/constants").empty());
  ASSERT_EQ(at(r, "/captive").size(), 1u);
  EXPECT_EQ(at(r, "/captive/0/runs").size(), 7u);
  // E% = (D - S) / D x 100 only where |D| is at least 5 times the component's uncertainty
  // floor (here its default, 2 % of the largest |D| of the set): the near-zero drift-free run
  // 1026 has none in sway, yaw and roll. The range-normalised error (D - S) / (max D - min D)
  // is in every compared cell. The surge is not compared (the data give no propeller rate):
  // neither error, and the reason.
  {
    const Json& set = at(r, "/captive/0");
    EXPECT_EQ(set.at("error_pct_floor_factor").get<double>(), 5.0);
    int with_e = 0, without_e = 0;
    for (const char* k : {"sway_kN", "yaw_kNm", "roll_kNm"}) {
      double lo = 1e300, hi = -1e300, biggest = 0;
      for (const auto& run : set.at("runs")) {
        const double d = run.at(k).at("measured").get<double>();
        lo = std::min(lo, d), hi = std::max(hi, d), biggest = std::max(biggest, std::abs(d));
      }
      EXPECT_NEAR(set.at("components").at(k).at("uncertainty_floor").get<double>(), 0.02 * biggest, 1e-9 * biggest) << k;
      EXPECT_TRUE(set.at("components").at(k).at("comparable").get<bool>()) << k;
      for (const auto& run : set.at("runs")) {
        const double d = run.at(k).at("measured").get<double>(), s = run.at(k).at("predicted").get<double>();
        EXPECT_NEAR(run.at(k).at("error_range_pct").get<double>(), (d - s) / (hi - lo) * 100.0, 1e-9) << k;
        if (std::abs(d) >= 5.0 * 0.02 * biggest) {
          EXPECT_NEAR(run.at(k).at("error_pct").get<double>(), (d - s) / d * 100.0, 1e-9) << k;
          ++with_e;
        } else {
          EXPECT_TRUE(run.at(k).at("error_pct").is_null()) << k << " " << run.dump();
          EXPECT_NE(run.at(k).at("error_note").get<std::string>().find("uncertainty floor"), std::string::npos);
          ++without_e;
        }
        if (run.at("run") == "1026") {
          EXPECT_TRUE(run.at(k).at("error_pct").is_null()) << k;
        }
      }
    }
    EXPECT_GT(with_e, 10);
    EXPECT_GE(without_e, 3);
    EXPECT_FALSE(set.at("components").at("surge_kN").at("comparable").get<bool>());
    EXPECT_NE(set.at("components").at("surge_kN").at("reason").get<std::string>().find("propeller rate"), std::string::npos);
    for (const auto& run : set.at("runs")) {
      EXPECT_TRUE(run.at("surge_kN").at("error_pct").is_null());
      EXPECT_TRUE(run.at("surge_kN").at("error_range_pct").is_null());
    }
  }
  // Turning, zigzag, the four IMO runs; every IMO criterion is listed with a result.
  EXPECT_EQ(at(r, "/manoeuvres").size(), 6u);
  EXPECT_EQ(at(r, "/imo/criteria").size(), 7u);
  for (const auto& c : at(r, "/imo/criteria")) {
    const std::string result = c.at("result").get<std::string>();
    EXPECT_TRUE(result == "pass" || result == "fail" || result == "not evaluated") << c.dump();
    if (result != "not evaluated") {
      EXPECT_EQ(c.at("value").get<double>() <= c.at("limit").get<double>(), result == "pass");
    }
  }
  // The test turning case's measured advance is compared (predicted may be undefined: not reached in 60 s).
  EXPECT_TRUE(at(r, "/manoeuvres/0/comparison").contains("advance_m"));
  // Inverse: a reference exists for a synthetic track, so its error and band coverage are there.
  ASSERT_EQ(at(r, "/inverse").size(), 1u);
  EXPECT_TRUE(at(r, "/inverse/0/reference_rms_error_deg").is_number());
  EXPECT_TRUE(at(r, "/inverse/0/band_coverage").is_number());
  {
    // The error is over the knots the track determines, up to 20 s before its last fix, and
    // again over every knot: both recomputed here from the knot values.
    const auto& knots = at(r, "/inverse/0/knot_values");
    const double until = at(r, "/inverse/0/reference_compared_until_s").get<double>();
    // The track's last fix: the synthetic zigzag of tests/report/small.json, its 10 s approach
    // (the default approach_time_s) and 30 s, fixes from 0.
    EXPECT_NEAR(until, 40.0 - 20.0, 1e-9);
    double sum = 0, sum_all = 0;
    int n = 0;
    for (const auto& k : knots) {
      const double e = k["rudder_deg"].get<double>() - k["reference_deg"].get<double>();
      sum_all += e * e;
      if (k["time_s"].get<double>() <= until) sum += e * e, ++n;
    }
    ASSERT_GT(n, 0);
    ASSERT_LT(n, int(knots.size()));
    EXPECT_NEAR(at(r, "/inverse/0/reference_rms_error_deg").get<double>(), std::sqrt(sum / n), 1e-9);
    EXPECT_NEAR(at(r, "/inverse/0/reference_rms_error_all_knots_deg").get<double>(), std::sqrt(sum_all / double(knots.size())), 1e-9);
  }
  EXPECT_EQ(at(r, "/inverse/0/rudder_prior"), "smooth");  // the default prior, said in the report
  EXPECT_TRUE(at(r, "/inverse/0/initial_rudder_deg").is_null());
  // Calibration: fitted constant, intervals, correlation, cross-validation.
  EXPECT_EQ(at(r, "/calibration/constants/0/name"), "k_s");
  EXPECT_EQ(at(r, "/calibration/correlation").size(), 2u);
  // The constant with no effect on the data (rudder_blocking.c1: captive runs have no yaw
  // rate) is not "fitted" anywhere: not in the calibration, the summary or the ship's table.
  ASSERT_EQ(at(r, "/calibration/constants/1/name"), "rudder_blocking.c1");
  EXPECT_TRUE(at(r, "/calibration/constants/1/no_effect").get<bool>());
  EXPECT_EQ(at(r, "/summary/constants/1/determination").get<std::string>().rfind("not determined", 0), 0u);
  for (const auto& k : at(r, "/ship/constants"))
    if (k.at("name") == "/model_constants/rudder_blocking/c/0") {
      EXPECT_EQ(k.at("source").get<std::string>().find("fitted"), std::string::npos) << k.dump();
      EXPECT_NE(k.at("source").get<std::string>().find("no effect"), std::string::npos) << k.dump();
    }
  EXPECT_FALSE(at(r, "/calibration/cross_validation/cases").empty());
  // Reproducibility: version, commit, the command line, a SHA-256 of every input.
  EXPECT_EQ(at(r, "/reproducibility/version"), "0.1.0");
  EXPECT_NE(at(r, "/reproducibility/command_line").get<std::string>().find("report"), std::string::npos);
  const Json& inputs = at(r, "/reproducibility/inputs");
  EXPECT_GE(inputs.size(), 5u);  // campaign, calibration, ship, hull offsets, captive data
  // Input paths are relative to the working directory the report records.
  const fs::path cwd = at(r, "/reproducibility/working_directory").get<std::string>();
  for (const auto& f : inputs) {
    EXPECT_TRUE(std::regex_match(f.at("sha256").get<std::string>(), std::regex("[0-9a-f]{64}"))) << f.dump();
    EXPECT_TRUE(fs::path(f.at("path").get<std::string>()).is_relative()) << f.dump();
    EXPECT_EQ(f.at("bytes").get<std::uintmax_t>(), fs::file_size(cwd / f.at("path").get<std::string>()));
  }
  // A checksum the test computes itself, for the campaign file.
  const Proc sum = shell("sha256sum " + quoted((cwd / inputs.at(0).at("path").get<std::string>()).string()), dir_ / "sum.err");
  EXPECT_EQ(sum.out.substr(0, 64), inputs.at(0).at("sha256").get<std::string>());
  // The summary: every number is the one of the section it summarises (its "from" pointer);
  // the IMO margins are limit - value; a constant the data did not move is not "fitted".
  {
    const Json& sm = at(r, "/summary");
    ASSERT_FALSE(sm.at("imo").is_null());
    EXPECT_EQ(sm.at("imo").at("overall"), at(r, "/imo/overall"));
    ASSERT_EQ(sm.at("imo").at("criteria").size(), at(r, "/imo/criteria").size());
    for (const auto& c : sm.at("imo").at("criteria")) {
      const Json& src = at(r, c.at("from").get<std::string>());
      EXPECT_EQ(c.at("value"), src.at("value"));
      EXPECT_EQ(c.at("limit"), src.at("limit"));
      EXPECT_EQ(c.at("result"), src.at("result"));
      if (c.at("value").is_number()) {
        EXPECT_NEAR(c.at("margin").get<double>(), src.at("limit").get<double>() - src.at("value").get<double>(), 1e-9);
        EXPECT_NEAR(c.at("margin_pct").get<double>(), c.at("margin").get<double>() / src.at("limit").get<double>() * 100.0, 1e-9);
      } else {
        EXPECT_TRUE(c.at("margin").is_null());
      }
    }
    EXPECT_FALSE(sm.at("imo").at("speed_basis").get<std::string>().empty());
    int compared = 0;
    for (const auto& a : sm.at("agreement")) {
      if (a.at("value").is_null()) continue;
      EXPECT_EQ(a.at("value"), at(r, a.at("from").get<std::string>())) << a.dump();
      ++compared;
    }
    EXPECT_GE(compared, 4);  // sway, yaw, roll, the inverse, the calibration
    ASSERT_EQ(sm.at("constants").size(), at(r, "/calibration/constants").size());
    for (std::size_t i = 0; i < sm.at("constants").size(); ++i) {
      const Json& k = sm.at("constants")[i];
      EXPECT_EQ(k.at("value"), at(r, k.at("from").get<std::string>()));
      const std::string det = k.at("determination").get<std::string>();
      const Json& src = at(r, "/calibration/constants/" + std::to_string(i));
      EXPECT_EQ(k.at("name"), src.at("name"));
      if (src.value("no_effect", false) || !src.value("identifiable", true)) {
        EXPECT_NE(det, "fitted");
      }
    }
    // The warnings of the report are the first of the summary's.
    for (std::size_t i = 0; i < r.at("warnings").size(); ++i) EXPECT_EQ(sm.at("warnings").at(i), r.at("warnings").at(i));
  }
  // Plot files are named by kind, and every one that report.json names exists and is a PNG.
  {
    std::vector<std::string> named;
    std::function<void(const Json&, const std::string&)> walk = [&](const Json& j, const std::string& key) {
      if (j.is_string() && j.get<std::string>().rfind("plots/", 0) == 0) named.push_back(j.get<std::string>());
      if (j.is_object())
        for (auto it = j.begin(); it != j.end(); ++it) walk(it.value(), it.key());
      if (j.is_array())
        for (const auto& e : j) walk(e, key);
    };
    walk(r, "");
    EXPECT_GE(named.size(), 9u);
    const std::regex kind("plots/(hull|captive-parity-[0-9]+|captive-drift-[0-9]+|captive-rudder-[0-9]+|turning-.+|zigzag-.+|inverse-.+)\\.png");
    for (const std::string& f : named) {
      EXPECT_TRUE(std::regex_match(f, kind)) << f;
      const std::string png = read_text(out() / f);
      EXPECT_GT(png.size(), 5000u) << f;
      EXPECT_EQ(png.compare(0, 8, "\x89PNG\r\n\x1a\n"), 0) << f;
    }
  }
  // No absolute path in the report but the working directory it records.
  {
    std::function<void(const Json&, const std::string&)> walk = [&](const Json& j, const std::string& ptr) {
      if (j.is_string() && ptr != "/reproducibility/working_directory" && ptr != "/reproducibility/command_line") {
        const std::string v = j.get<std::string>();
        for (const std::string& abs : {cwd.string() + "/", std::string(DISSEL_SOURCE_DIR) + "/"}) {
          EXPECT_NE(v.rfind(abs, 0), 0u) << ptr << ": " << j;
          EXPECT_EQ(v.find(" " + abs), std::string::npos) << ptr << ": " << j;
        }
      }
      if (j.is_object())
        for (auto it = j.begin(); it != j.end(); ++it) walk(it.value(), ptr + "/" + it.key());
      if (j.is_array())
        for (std::size_t i = 0; i < j.size(); ++i) walk(j[i], ptr + "/" + std::to_string(i));
    };
    walk(r, "");
  }
  // The page (one campaign run for all these checks keeps the test short).
  {
    SCOPED_TRACE("every number of the page is in report.json");
    check_page_numbers(out(), r);
  }
  {
    SCOPED_TRACE("the page is self-contained");
    check_self_contained(out());
  }
}

TEST(ReportChromium, ConsoleErrorsAreDetected) {
  if (!fs::exists(kChromium)) GTEST_SKIP() << kChromium << " is absent (Debian package chromium; scripts/install-deps.sh)";
  const fs::path dir = fs::temp_directory_path() / ("dissel_report_chromium_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_text(dir / "error.html", "<!DOCTYPE html><html><body><p>x</p><script>console.error('deliberate');</script></body></html>");
  write_text(dir / "throw.html", "<!DOCTYPE html><html><body><script>throw new Error('deliberate');</script></body></html>");
  write_text(dir / "clean.html", "<!DOCTYPE html><html><body><p>clean</p></body></html>");
  EXPECT_NE(chromium(dir / "error.html", dir, "--dump-dom").console, "") << "console.error was not detected";
  EXPECT_NE(chromium(dir / "throw.html", dir, "--dump-dom").console.find("Uncaught"), std::string::npos)
      << "an uncaught exception was not detected";
  const Chromium clean = chromium(dir / "clean.html", dir, "--dump-dom");
  EXPECT_EQ(clean.console, "");
  EXPECT_NE(clean.dom.find("clean"), std::string::npos);
  std::error_code ec;
  fs::remove_all(dir, ec);
}

TEST_F(ReportTest, ChromiumRendersThePageWithoutConsoleErrors) {
  if (!fs::exists(kChromium)) GTEST_SKIP() << kChromium << " is absent (Debian package chromium; scripts/install-deps.sh)";
  ASSERT_EQ(run_.exit_code, 0) << run_.err;
  const fs::path page = out() / "report.html";
  const fs::path shot = dir_ / "screenshot.png";
  const Chromium s = chromium(page, dir_, "--screenshot=" + quoted(shot.string()) + " --window-size=1280,4000");
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_EQ(s.console, "");
  ASSERT_TRUE(fs::exists(shot));
  const std::string png = read_text(shot);
  EXPECT_EQ(png.compare(0, 8, "\x89PNG\r\n\x1a\n"), 0);
  EXPECT_GT(png.size(), 20000u) << "the screenshot looks empty";
  const Chromium d = chromium(page, dir_, "--dump-dom");
  EXPECT_EQ(d.exit_code, 0);
  EXPECT_EQ(d.console, "");
  EXPECT_GT(check_against_report(d.dom, report(), "Chromium's DOM"), 200);
  // The first section a reader meets is the summary, and it opens with the IMO verdict.
  const std::size_t h2 = d.dom.find("<h2");
  ASSERT_NE(h2, std::string::npos);
  const std::string heading = "<h2 id=\"summary\">Summary</h2>";
  EXPECT_EQ(d.dom.compare(h2, heading.size(), heading), 0) << d.dom.substr(h2, 60);
  const std::size_t verdict = d.dom.find("data-key=\"/summary/imo/overall\"");
  EXPECT_NE(verdict, std::string::npos);
  EXPECT_LT(verdict, d.dom.find("<h2", h2 + 1));
}

// The PDF beside the page: printed by headless Chromium, A4, readable by poppler.
TEST_F(ReportTest, PdfIsWrittenAndRendersToAPicture) {
  if (!fs::exists(kChromium)) GTEST_SKIP() << kChromium << " is absent (Debian package chromium; scripts/install-deps.sh)";
  ASSERT_EQ(run_.exit_code, 0) << run_.err;
  const std::string pdf = read_text(out() / "report.pdf");
  ASSERT_GT(pdf.size(), 50000u);
  EXPECT_EQ(pdf.compare(0, 5, "%PDF-"), 0);
  const Proc info = shell("pdfinfo " + quoted((out() / "report.pdf").string()), dir_ / "pdfinfo.err");
  ASSERT_EQ(info.exit_code, 0) << "pdfinfo (Debian package poppler-utils) failed: " << info.err;
  const std::smatch m = [&] {
    std::smatch x;
    std::regex_search(info.out, x, std::regex("Pages:\\s+(\\d+)"));
    return x;
  }();
  ASSERT_EQ(m.size(), 2u) << info.out;
  EXPECT_GE(std::stoi(m[1].str()), 4) << info.out;
  // A4 is 595 x 842 pt.
  EXPECT_NE(info.out.find("pts (A4)"), std::string::npos) << info.out;
  const fs::path png = dir_ / "page1";
  const Proc r = shell("pdftoppm -r 50 -f 1 -l 1 -singlefile -png " + quoted((out() / "report.pdf").string()) + " " + quoted(png.string()),
                       dir_ / "pdftoppm.err");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string page1 = read_text(dir_ / "page1.png");
  EXPECT_EQ(page1.compare(0, 8, "\x89PNG\r\n\x1a\n"), 0);
  EXPECT_GT(page1.size(), 10000u) << "the first page looks empty";
}

// The page checks can fail: a wrong number, a missing pointer and a number without data-key
// are each caught.
TEST(ReportPageCheck, WrongNumbersAndUnkeyedNumbersAreCaught) {
  Json report = {{"a", 1.7}, {"s", "x"}};
  std::string html;
  for (int i = 0; i < 60; ++i) html += "<span data-key=\"/s\">x</span>";
  EXPECT_EQ(check_against_report(html + "<span class=\"num\" data-key=\"/a\">1.700</span>", report, "good"), 1);
  EXPECT_NONFATAL_FAILURE(check_against_report(html + "<span data-key=\"/a\">1.5</span>", report, "wrong"), "shows '1.5'");
  EXPECT_NONFATAL_FAILURE(check_against_report(html + "<span data-key=\"/b\">1.7</span>", report, "missing"),
                          "not in report.json");
  // 1.7 shown as "2" is within half a unit of its last digit; as "1.8" it is not.
  EXPECT_NONFATAL_FAILURE(check_against_report(html + "<span data-key=\"/a\">1.8</span>", report, "rounding"), "1.8");
  EXPECT_EQ(check_against_report(html + "<span data-key=\"/a\">2</span>", report, "rounded"), 1);
  EXPECT_NE(without_names(unkeyed_text("<p>speed <span data-key=\"/a\">1.7</span> at 12 kn</p>")).find('1'), std::string::npos);
  EXPECT_EQ(without_names(unkeyed_text("<style>p{margin:1em}</style><p>see MSC.137(76) <span data-key=\"/a\">1.7</span></p>"))
                .find_first_of("0123456789"),
            std::string::npos);
}

// A calibration on a free-running time series (a twin: a 20/20 zigzag of the MMG KVLCC2 at
// its f_alpha 2.747, fitted from a start of 2.0) gets a section that compares the measured
// heading and track with one run over the whole series before and after the fit: the fit
// must have moved the prediction onto the measurement, the page must show every number of
// it with its key, and the rows and the figure must be in the folder.
TEST(ReportTimeSeries, ShowsTheSeriesMeasuredAndPredictedBeforeAndAfterTheFit) {
  const fs::path dir = fs::temp_directory_path() / ("dissel_report_series_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string ship = (fs::path(DISSEL_SOURCE_DIR) / "data/ships/kvlcc2-l7.json").string();
  const Proc zigzag = shell("cd " + quoted(dir.string()) + " && " + quoted(DISSEL_CLI_PATH) + " zigzag " + quoted(ship) +
                                " --speed-m-s 1.1725 --rudder-deg 20 --heading-deg 20 --duration-s 60 --integrator rk4 "
                                "--time-step-s 0.05 --output-interval-s 0.5 --out zz",
                            dir / "stderr.txt");
  ASSERT_EQ(zigzag.exit_code, 0) << zigzag.err;
  write_text(dir / "cal.json", R"({"ship": ")" + ship + R"(",
    "ship_overrides": {"/forces/rudder/mmg/f_alpha": 2.0},
    "constants": [{"name": "/forces/rudder/mmg/f_alpha", "lower": 1.5, "upper": 4.5, "start": 2.0}],
    "data": [{"type": "time_series", "name": "twin 20/20", "file": "zz/timeseries.csv", "speed_m_s": 1.1725,
              "time_step_s": 0.05, "output_interval_s": 0.5, "channels": {"heading_deg": 0.1, "x_m": 0.02, "y_m": 0.02}}],
    "optimizer": {"global": "none", "local": "LN_BOBYQA", "local_evaluations": 60},
    "statistics": {"interval_basis": "stated", "cross_validation": "none"}})");
  write_text(dir / "campaign.json", R"({"name": "time-series report test", "calibration": "cal.json"})");
  const Proc r = shell("cd " + quoted(dir.string()) + " && " + quoted(DISSEL_CLI_PATH) + " report campaign.json --out out",
                       dir / "stderr.txt");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json report = Json::parse(read_text(dir / "out" / "report.json"));
  ASSERT_EQ(report["time_series"].size(), 1u);
  const Json& s = report["time_series"][0];
  EXPECT_EQ(s["data_set"], "twin 20/20");
  EXPECT_EQ(s["before"]["status"], "completed");
  ASSERT_TRUE(s["after"].is_object()) << s.dump(2);
  EXPECT_EQ(s["after"]["status"], "completed");
  // At the start (f_alpha 2.0 against 2.747) the zigzag's heading is off by degrees; fitted,
  // the prediction is the twin's own to a tenth of a degree (against 6.2) and within 0.2 % of the
  // 80 m run in position (the measured rudder is applied linearly between the 0.5 s rows,
  // not as the steering gear moved it).
  EXPECT_GT(s["before"]["rms_heading_error_deg"].get<double>(), 1.0);
  EXPECT_LT(s["after"]["rms_heading_error_deg"].get<double>(), 0.3);  // 0.093 measured
  EXPECT_LT(s["after"]["final_position_error_m"].get<double>(), 0.15);
  EXPECT_LT(s["after"]["final_position_error_m"].get<double>(), 0.1 * s["before"]["final_position_error_m"].get<double>());
  EXPECT_EQ(s["after"]["heading_samples"], s["rows"]);
  EXPECT_NEAR(report["calibration"]["constants"][0]["value"].get<double>(), 2.747, 0.01);
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / s["plot"].get<std::string>()));
  const std::string rows = read_text(dir / "out" / s["csv"].get<std::string>());
  EXPECT_NE(rows.find("time_s,rudder_deg,x_m,y_m,heading_deg,before_x_m"), std::string::npos);
  const std::string html = read_text(dir / "out" / "report.html");
  EXPECT_NE(html.find("data-key=\"/time_series/0/after/rms_heading_error_deg\""), std::string::npos);
  check_page_numbers(dir / "out", report, 10);
  std::error_code ec;
  fs::remove_all(dir, ec);
}

// A bad campaign stops before anything runs: exit code 2, a message naming the file and the
// place, and no output folder.
class ReportBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dissel_report_bad_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  Proc report(const std::string& campaign_text) {
    write_text(dir_ / "campaign.json", campaign_text);
    return shell("cd " + quoted(dir_.string()) + " && " + quoted(DISSEL_CLI_PATH) + " report campaign.json --out out",
                 dir_ / "stderr.txt");
  }
  std::string ship() const { return (fs::path(DISSEL_SOURCE_DIR) / "data/ships/5514.json").string(); }
  void expect_refused(const Proc& r, const std::vector<std::string>& words) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    for (const auto& w : words) EXPECT_NE(r.err.find(w), std::string::npos) << "'" << w << "' not in: " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "out"));
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find(".out.tmp"), std::string::npos) << e.path();
  }
  fs::path dir_;
};

TEST_F(ReportBadInput, UnknownKey) {
  expect_refused(report(R"({"name": "x", "ship": ")" + ship() + R"(", "zigzags": []})"),
                 {"campaign.json", "/zigzags", "unknown key"});
}

TEST_F(ReportBadInput, MissingFile) {
  expect_refused(report(R"({"name": "x", "ship": ")" + ship() +
                        R"(", "captive": [{"name": "c", "file": "no-such-file.csv"}]})"),
                 {"campaign.json", "/captive/0/file", "no-such-file.csv"});
}

TEST_F(ReportBadInput, BadValue) {
  expect_refused(report(R"({"name": "x", "ship": ")" + ship() +
                        R"(", "zigzag": [{"name": "z", "rudder_deg": 10, "check_deg": 10, "speed_kn": -3, "duration_s": 60}]})"),
                 {"campaign.json", "/zigzag/0/speed_kn", "positive", "-3"});
}

TEST_F(ReportBadInput, UnknownRudderPrior) {
  expect_refused(report(R"({"name": "x", "ship": ")" + ship() +
                        R"(", "inverse": [{"name": "i", "speed_kn": 18, "rudder_prior": "stepwise",
                             "synthetic": {"manoeuvre": "zigzag", "rudder_deg": 10, "check_deg": 10, "duration_s": 30}}]})"),
                 {"campaign.json", "/inverse/0/rudder_prior", "stepwise"});
}

// A rudder order beyond the ship's stop (the 5514's 40 deg) is refused, as on every command.
TEST_F(ReportBadInput, RudderBeyondTheStop) {
  expect_refused(report(R"({"name": "x", "ship": ")" + ship() +
                        R"(", "turning": [{"name": "t", "rudder_deg": 45, "speed_kn": 18, "duration_s": 60}]})"),
                 {"campaign.json", "/turning/0", "rudder_deg", "40 deg", "45 deg"});
  expect_refused(report(R"({"name": "x", "ship": ")" + ship() +
                        R"(", "inverse": [{"name": "i", "speed_kn": 18,
                             "synthetic": {"manoeuvre": "zigzag", "rudder_deg": 50, "check_deg": 10, "duration_s": 30}}]})"),
                 {"campaign.json", "/inverse/0/synthetic/rudder_deg", "40 deg"});
}

// The PDF is a second output: a Chromium that fails to print leaves the report standing,
// without report.pdf, and says so in its warnings (here a stand-in `chromium` that exits 3,
// found first on the PATH).
TEST_F(ReportBadInput, AChromiumThatFailsLeavesTheReportWithoutThePdfAndSaysSo) {
  fs::create_directories(dir_ / "fakebin");
  write_text(dir_ / "fakebin" / "chromium", "#!/bin/sh\nexit 3\n");
  fs::permissions(dir_ / "fakebin" / "chromium", fs::perms::owner_all);
  // The KVLCC2 on the MMG hull: no potential-flow precompute (this test also runs under the sanitizers).
  const std::string kvlcc2 = (fs::path(DISSEL_SOURCE_DIR) / "data/ships/kvlcc2-l7.json").string();
  write_text(dir_ / "campaign.json", R"({"name": "x", "ship": ")" + kvlcc2 +
                                         R"(", "zigzag": [{"name": "z", "rudder_deg": 10, "check_deg": 10, "speed_m_s": 1.1725, "duration_s": 30}]})");
  const Proc r = shell("cd " + quoted(dir_.string()) + " && PATH=" + quoted((dir_ / "fakebin").string()) + ":\"$PATH\" " +
                           quoted(DISSEL_CLI_PATH) + " report campaign.json --out out",
                       dir_ / "stderr.txt");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "report.html"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "report.pdf"));
  const Json j = Json::parse(read_text(dir_ / "out" / "report.json"));
  bool said = false;
  for (const auto& w : j.at("warnings")) said = said || w.get<std::string>().find("No report.pdf") != std::string::npos;
  EXPECT_TRUE(said) << j.at("warnings").dump();
  EXPECT_EQ(j.at("summary").at("warnings").back(), j.at("warnings").back());
  EXPECT_NE(j.at("warnings").back().get<std::string>().find("exit status 3"), std::string::npos) << j.at("warnings").dump();
  EXPECT_NE(read_text(dir_ / "out" / "report.html").find("No report.pdf"), std::string::npos);
}

TEST_F(ReportBadInput, UnknownMeasuredQuantity) {
  expect_refused(report(R"({"name": "x", "ship": ")" + ship() +
                        R"(", "turning": [{"name": "t", "rudder_deg": 35, "speed_kn": 18, "duration_s": 60,
                             "measured": {"advance_lpp": 3.0}}]})"),
                 {"campaign.json", "/turning/0/measured/advance_lpp", "unknown key"});
}

TEST_F(ReportBadInput, BadRowInADataFile) {
  write_text(dir_ / "captive.csv", "run,beta_deg,delta_deg,heel_deg,speed_kn\nA,0,0,0,-1\n");
  expect_refused(report(R"({"name": "x", "ship": ")" + ship() +
                        R"(", "captive": [{"name": "c", "file": "captive.csv"}]})"),
                 {"captive.csv", "line 2, column speed_kn", "positive"});
}

TEST_F(ReportBadInput, NotAReportFolder) {
  fs::create_directories(dir_ / "out");
  write_text(dir_ / "out" / "precious.txt", "keep me");
  const Proc r = report(R"({"name": "x", "ship": ")" + ship() +
                       R"(", "zigzag": [{"name": "z", "rudder_deg": 10, "check_deg": 10, "speed_kn": 18, "duration_s": 20}]})");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(dir_ / "out" / "precious.txt"), "keep me");
}


// A run killed by a signal leaves its staging folder; the next run removes it once that
// process is gone, and a finished report replaces the previous one.
TEST_F(ReportBadInput, StaleStagingFolderIsRemovedAndAReportReplaced) {
  fs::create_directories(dir_ / ".out.tmp-4194303" / "plots");
  fs::create_directories(dir_ / "out");
  write_text(dir_ / "out" / "report.json", "{}");  // a previous report
  write_text(dir_ / "out" / "old-plot.png", "old");
  const Proc r = report(R"({"name": "x", "ship": ")" + ship() +
                        R"(", "zigzag": [{"name": "z", "rudder_deg": 10, "check_deg": 10, "speed_kn": 18, "duration_s": 20}]})");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / ".out.tmp-4194303"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / "report.html"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "old-plot.png"));
  EXPECT_NE(read_text(dir_ / "out" / "report.json"), "{}");
  for (const auto& e : fs::directory_iterator(dir_)) EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
}

}  // namespace
}  // namespace dissel::test
