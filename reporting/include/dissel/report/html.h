// The HTML page of `dissel report`: one self-contained file (CSS inline, the PNG plots as
// base64 data URIs, no script, no external URL) rendered from report.json. Every number and
// every data string on the page is read from the report through its JSON pointer and carries
// that pointer as data-key="/json/pointer", so that a reader (or a test) can match the page
// against report.json.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace dissel::report {

// A number as the page shows it: no exponent between 1e-4 and 1e15; integers as such;
// |v| >= 1000 with no decimals; otherwise 4 significant digits; never "-0".
std::string report_number(double v);

// RFC 4648 base64 of `bytes`.
std::string base64(const std::string& bytes);

// The page. `images` maps a plot's path relative to the report folder ("plots/hull.png")
// to its PNG bytes; each plot named in the report must be there.
std::string render_report_html(const nlohmann::json& report, const std::map<std::string, std::string>& images);

}  // namespace dissel::report
