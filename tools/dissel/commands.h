// The subcommands of the dissel program. Each file registers one family of subcommands on
// the application; they parse flags, call the library and print. All errors propagate to
// the single handler in main.cpp.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dissel/core/error.h"

namespace dissel {
struct SourceDistribution;
struct KelvinFlow;
}  // namespace dissel

namespace dissel::cli {

// A subcommand's work, run after parsing succeeds. Returns the process exit code.
using Action = std::function<int()>;

void register_hydrostatics_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions);
void register_manoeuvre_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions);
void register_captive_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions);
void register_simulate_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions);
void register_wave_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions);
void register_calibrate_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions);
void register_invert_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions);

void register_hull_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions);
void register_report_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions);
void register_plot_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions);
void register_sweep_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions);
void register_stability_commands(CLI::App& app, std::vector<std::pair<CLI::App*, Action>>& actions);

// The command line as typed (shell-quoted), for the report's reproducibility section.
void set_command_line(int argc, char** argv);
const std::string& command_line();

// The Kelvin wave elevation of `sources` around a ship of length `length_m` (8 L x 6 L,
// L / 64 spacing) as a legacy VTK image "elevation_m" (wave_cmd.cpp).
void write_kelvin_elevation_vtk(const std::string& path, const SourceDistribution& sources,
                                const KelvinFlow& flow, double length_m, bool binary);

// A run that could not finish (it diverged): dissel::SimulationFailed, exit code 4.
using dissel::SimulationFailed;

// "0:5:60" (start:step:stop, inclusive) or "0,10,30" → values in degrees.
std::vector<double> parse_angle_list(const std::string& spec, const std::string& option_name);

}  // namespace dissel::cli
