// dissel report CAMPAIGN.json --out DIR: the command around the report engine
// (dissel/report/report.h, docs/report.md). Progress goes to stderr; the folder and the
// warnings to stdout.
#include <iostream>
#include <memory>
#include <string>

#include "commands.h"
#include "dissel/report/report.h"

namespace dissel::cli {

namespace {

std::string g_command_line;

struct ReportOptions {
  std::string campaign_path, out_dir;
};

int run_report(const ReportOptions& o) {
  report::RunOptions options;
  options.out_dir = o.out_dir;
  options.command_line = g_command_line;
  options.progress = &std::cerr;
  const report::ReportCampaign campaign = report::load_report_campaign(o.campaign_path);
  const report::Outcome out = report::run_report(campaign, options);
  std::cout << "Report of " << campaign.name << ": " << (out.folder / "report.html").string() << " (and report.json"
            << (out.pdf ? ", report.pdf" : "") << ", plots/)\n";
  for (const auto& w : out.warnings) std::cout << "  warning: " << w << "\n";
  return 0;
}

}  // namespace

void set_command_line(int argc, char** argv) { g_command_line = report::quoted_command_line(argc, argv); }
const std::string& command_line() { return g_command_line; }

void register_report_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions) {
  auto* sub = app.add_subcommand("report", "Run a validation campaign and write an HTML report (docs/report.md)");
  auto o = std::make_shared<ReportOptions>();
  sub->add_option("CAMPAIGN", o->campaign_path, "Report campaign file (JSON, docs/report.md), e.g. data/campaigns/5514.json")
      ->required();
  sub->add_option("--out", o->out_dir, "Folder for report.html, report.json and plots/ (replaced when complete)")->required();
  actions.emplace_back(sub, [o]() { return run_report(*o); });
}

}  // namespace dissel::cli
