#include "fuzz_targets.h"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "dissel/core/error.h"
#include "dissel/geometry/mesh.h"
#include "dissel/io/csv.h"
#include "dissel/io/offsets.h"
#include "dissel/io/ship_file.h"
#include "dissel/io/stl.h"

namespace dissel {
namespace {

std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace

int fuzz_stl(const std::uint8_t* data, std::size_t size) {
  try {
    const TriangleSoup soup = parse_stl(as_text(data, size), "fuzz.stl");
    // Both weld paths: exact matching only, and the spatial hash.
    TriangleMesh exact = weld(soup, 0.0);
    TriangleMesh mesh = weld(soup, 1e-3);
    (void)bounding_box(exact);
    validate_and_orient(mesh, "fuzz.stl");
    if (!(signed_volume(mesh) > 0.0)) {
      throw std::logic_error("validate_and_orient accepted a mesh of non-positive volume");
    }
  } catch (const InputError&) {
  }
  return 0;
}

int fuzz_csv(const std::uint8_t* data, std::size_t size) {
  try {
    const CsvTable table = parse_csv(as_text(data, size), "fuzz.csv");
    // column() is a linear search; looking up only the first columns keeps a very wide
    // header from making every run quadratic.
    for (std::size_t c = 0; c < table.columns.size() && c < 64; ++c) {
      const std::string& name = table.columns[c];
      if (!table.has_column(name) || table.column(name) != static_cast<int>(c)) {
        throw std::logic_error("CsvTable::column does not find a header cell");
      }
    }
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      if (table.rows[r].cells.size() != table.columns.size()) {
        throw std::logic_error("parse_csv returned a row of the wrong length");
      }
      for (std::size_t c = 0; c < table.columns.size(); ++c) {
        try {
          (void)table.optional_number(r, static_cast<int>(c));
        } catch (const InputError&) {
        }
      }
    }
  } catch (const InputError&) {
  }
  return 0;
}

int fuzz_offsets(const std::uint8_t* data, std::size_t size) {
  try {
    const OffsetsTable table = parse_offsets_csv(as_text(data, size), "fuzz_offsets.csv");
    // Geometry the loft cannot close is reported as an InputError too.
    TriangleMesh mesh = mesh_from_offsets(table, 8);
    (void)signed_volume(mesh);
  } catch (const InputError&) {
  }
  return 0;
}

int fuzz_ship_json(const std::uint8_t* data, std::size_t size) {
  const ShipParseOptions options{.build_hull = false};
  const std::filesystem::path base_dir = "/nonexistent-fuzz-dir";
  Ship ship;
  try {
    ship = parse_ship_text(as_text(data, size), "fuzz.json", base_dir, options);
  } catch (const InputError&) {
    return 0;
  }
  // What the writer produces from an accepted ship must be accepted again.
  const std::string written = ship_to_json(ship, base_dir);
  try {
    (void)parse_ship_text(written, "fuzz-rewritten.json", base_dir, options);
  } catch (const InputError& e) {
    throw std::logic_error(std::string("ship_to_json output does not parse back: ") + e.what() +
                           "\n" + written);
  }
  return 0;
}

}  // namespace dissel
