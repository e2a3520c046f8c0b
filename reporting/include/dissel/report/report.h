// The validation report engine (docs/report.md): runs a report campaign (calibration,
// hydrostatics, captive comparisons, turning circles, zigzags, the IMO check, inverse cases)
// and writes its folder: report.html (self-contained), report.json (every number of the
// page), plots/*.png (gnuplot), timeseries/*.csv, and report.pdf where headless Chromium is
// installed. `dissel report`, the Python module's `report` and `dissel sweep` with a report
// campaign call it.
//
// Everything is written into a staging folder beside the output folder and moved into place
// only when the report is complete; on any failure the staging folder is removed, so no
// partial report is ever left.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "dissel/calibration/campaign.h"
#include "dissel/report/campaign.h"

namespace dissel::report {

struct RunOptions {
  std::string out_dir;  // the report folder: new, empty, or a previous report's (replaced)
  // Where out_dir was given, for messages about it: "command line" and "--out" for the CLI.
  std::string out_source = "command line", out_field = "--out";
  std::string command_line;          // recorded in the reproducibility section as given
  std::ostream* progress = nullptr;  // "[3/9] turning circle ... 4.2 s" lines; null: silent
  bool pdf = true;                   // print report.pdf when Chromium is installed
  // Values set in the campaign's ship (its ship file, or its calibration's ship after the
  // calibration's ship_overrides) before anything runs, with their source for messages (a
  // sweep's case).
  calibration::ShipPatches ship_patches;
};

struct Outcome {
  nlohmann::json report;             // report.json as written
  std::filesystem::path folder;      // the report folder, absolute
  bool pdf = false;                  // report.pdf was written
  std::vector<std::string> warnings; // also in report["warnings"]
};

// Reads and checks the campaign and every file it names (InputError before anything runs or
// is written), runs it and writes the folder. Throws SimulationFailed where a synthetic
// inverse track diverges; a diverged manoeuvre is reported in the page instead.
Outcome run_report(const std::string& campaign_path, const RunOptions& options);
Outcome run_report(const ReportCampaign& campaign, const RunOptions& options);

// The ship file the campaign's ship comes from: its "ship", or its calibration's "ship" (to
// which the calibration applies its ship_overrides). Absolute.
std::string report_ship_file(const ReportCampaign& campaign);

// Every file the report reads but the hull's, absolute, each once: the campaign's own
// (ReportCampaign::input_files), then a calibration's ship file and data files. The report
// checksums them, with the hull file, in its reproducibility section.
std::vector<std::string> report_input_files(const ReportCampaign& campaign);

// Throws std::runtime_error saying what to install where gnuplot (pngcairo) or sha256sum,
// which every report needs, is missing.
void require_report_tools();

// The command line as typed, shell-quoted, for RunOptions::command_line.
std::string quoted_command_line(int argc, char** argv);

}  // namespace dissel::report
