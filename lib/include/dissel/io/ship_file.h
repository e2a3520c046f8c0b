// Reading and writing ship files: the JSON description of a ship (docs/ship-file.md) that
// every tool takes as input and calibration writes back. The reader is strict: every key
// carries its unit in its name, is converted to SI once here, and anything unknown,
// missing, mistyped or out of range stops with an InputError that names the file and the
// JSON pointer of the offending value.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "dissel/core/ship.h"

namespace dissel {

struct ShipParseOptions {
  // Build Ship::hull from the hull source (read the STL or offsets file, or generate the
  // Wigley hull). Without it the hull file is not opened; Ship::hull stays empty.
  bool build_hull = true;
};

// Reads and parses a ship file; hull paths inside it are relative to its folder.
Ship load_ship(const std::string& path, const ShipParseOptions& options = {});

// Parses ship JSON held in memory. `source` names it in messages (and becomes
// Ship::source_file); `base_dir` is the folder against which the hull path is resolved.
// Throws InputError(source, "/json/pointer", expected, found) for a schema fault and
// InputError(source, "line L, column C", "valid JSON", ...) for a syntax error; faults in
// the hull file itself are reported against that file.
Ship parse_ship_text(std::string_view text, const std::string& source,
                     const std::filesystem::path& base_dir, const ShipParseOptions& options = {});

// The ship in the same schema, SI values written in the file's units (angles in degrees,
// gyradii in metres, mass in kg), so that parse_ship_text(ship_to_json(s)) gives s back.
// The hull path is written relative to `relative_to` when that is given (the folder the
// file will be written to), else as the absolute path held in Ship::hull_source.
std::string ship_to_json(const Ship& ship, const std::filesystem::path& relative_to = {});

}  // namespace dissel
