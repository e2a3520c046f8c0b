// dissel: the command-line program. One handler here turns every kind of failure into a
// message on stderr and a non-zero exit code: 2 for bad input (the message names the file,
// the field or line, what was expected and what was found), 3 for a solver that did not
// converge, 4 for a simulation that diverged (with the time and state), 1 for anything else.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>

#include "commands.h"
#include "dissel/core/error.h"
#include "dissel/hydro/double_body_cache.h"

namespace {

// Every floating-point flag of every subcommand takes a finite number: "nan" and "inf" parse
// as doubles, and would otherwise reach the model (a NaN rudder diverges, an infinite
// duration never ends). CLI11 types such options "FLOAT"; the check runs on the text before
// conversion, and its failure is a parse error (exit code 2, the flag named).
void require_finite_numbers(CLI::App& app) {
  static const CLI::Validator finite(
      [](std::string& text) -> std::string {
        try {
          std::size_t used = 0;
          const double v = std::stod(text, &used);
          if (used == text.size() && !std::isfinite(v)) return "a finite number expected, found " + text;
        } catch (const std::exception&) {
          // Not a number at all: CLI11's own conversion reports it.
        }
        return {};
      },
      "FINITE");
  for (CLI::Option* option : app.get_options()) {
    if (option->get_type_name().rfind("FLOAT", 0) == 0) option->check(finite);
  }
  for (CLI::App* sub : app.get_subcommands({})) require_finite_numbers(*sub);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dissel: ship manoeuvring prediction, inverse steering and calibration"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("dissel ") + DISSEL_VERSION);
  dissel::cli::set_command_line(argc, argv);
  // The potential-flow hull's precompute cache (hydro/double_body_cache.h), for every command;
  // the flags may also follow the command's own (fallthrough).
  bool no_cache = false;
  std::string cache_dir;
  app.add_flag("--no-cache", no_cache,
               "Do not read or write the on-disk cache of the potential-flow hull's precompute");
  app.add_option("--cache-dir", cache_dir,
                 "Folder of that cache (default $DISSEL_CACHE_DIR, else $XDG_CACHE_HOME/dissel, else "
                 "~/.cache/dissel)");
  app.fallthrough();
  std::vector<std::pair<CLI::App*, dissel::cli::Action>> actions;
  dissel::cli::register_hydrostatics_commands(app, actions);
  dissel::cli::register_manoeuvre_commands(app, actions);
  dissel::cli::register_stability_commands(app, actions);
  dissel::cli::register_captive_commands(app, actions);
  dissel::cli::register_simulate_commands(app, actions);
  dissel::cli::register_wave_commands(app, actions);
  dissel::cli::register_hull_commands(app, actions);
  dissel::cli::register_calibrate_commands(app, actions);
  dissel::cli::register_invert_commands(app, actions);
  dissel::cli::register_report_commands(app, actions);
  dissel::cli::register_plot_commands(app, actions);
  dissel::cli::register_sweep_commands(app, actions);
  require_finite_numbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message (or the help); a bad command line is bad input: exit code 2,
    // as for every other input error (CLI11's own codes, 105 and so on, would say nothing).
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  dissel::HullCacheSettings cache;
  cache.directory = cache_dir.empty() ? dissel::default_hull_cache_directory() : cache_dir;
  cache.enabled = !no_cache && !cache.directory.empty();
  cache.progress = true;
  dissel::set_hull_cache(cache);
  try {
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return action();
  } catch (const dissel::cli::SimulationFailed& e) {
    std::cerr << "dissel: " << e.what() << "\n";
    return 4;
  } catch (const dissel::InputError& e) {
    std::cerr << "dissel: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dissel: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
