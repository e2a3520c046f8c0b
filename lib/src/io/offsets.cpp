#include "dissel/io/offsets.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "dissel/core/error.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/text.h"
#include "dissel/io/csv.h"

namespace dissel {
namespace {

constexpr std::string_view kWaterlinePrefix = "hb_z";

std::string cell_location(int line, const std::string& column) {
  return "line " + std::to_string(line) + ", column " + column;
}

std::string quoted(const std::string& text) { return quote_for_message(text); }

// The header is the format's only self-description, so it is held to the letter.
std::vector<double> parse_header(const CsvTable& csv) {
  const std::string header = "line " + std::to_string(csv.header_line) + " (header)";
  const char* fixed[] = {"x_m", "zmin_m", "zmax_m"};
  for (std::size_t c = 0; c < 3; ++c) {
    if (c >= csv.columns.size() || csv.columns[c] != fixed[c]) {
      throw InputError(csv.source, header + ", column " + std::to_string(c + 1),
                       std::string("the column '") + fixed[c] +
                           "' (the header is x_m,zmin_m,zmax_m,hb_z<z>,...)",
                       c < csv.columns.size() ? quoted(csv.columns[c]) : "no such column");
    }
  }
  if (csv.columns.size() < 4) {
    throw InputError(csv.source, header, "at least one waterline column hb_z<z> after zmax_m",
                     "none");
  }
  std::vector<double> z;
  for (std::size_t c = 3; c < csv.columns.size(); ++c) {
    const std::string& name = csv.columns[c];
    const std::string where = header + ", column " + std::to_string(c + 1);
    std::optional<double> value;
    if (name.compare(0, kWaterlinePrefix.size(), kWaterlinePrefix) == 0) {
      value = parse_number(std::string_view(name).substr(kWaterlinePrefix.size()));
    }
    if (!value || !std::isfinite(*value)) {
      throw InputError(csv.source, where,
                       "a waterline column named hb_z<z> with z a finite number in metres",
                       quoted(name));
    }
    if (!z.empty() && !(*value > z.back())) {
      throw InputError(csv.source, where,
                       "waterlines in increasing z (after z = " + format_number(z.back()) + " m)",
                       quoted(name));
    }
    z.push_back(*value);
  }
  return z;
}

}  // namespace

OffsetsTable parse_offsets_csv(std::string_view text, const std::string& source) {
  const CsvTable csv = parse_csv(text, source);
  OffsetsTable table;
  table.source = source;
  table.comments = csv.comments;
  table.waterlines_z_m = parse_header(csv);
  const std::size_t n_waterlines = table.waterlines_z_m.size();

  table.stations.reserve(csv.rows.size());
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const int line = csv.rows[r].line;
    OffsetsTable::Station st;
    st.line = line;
    st.x_m = csv.number(r, 0);
    st.zmin_m = csv.number(r, 1);
    st.zmax_m = csv.number(r, 2);
    if (!table.stations.empty() && !(st.x_m > table.stations.back().x_m)) {
      throw InputError(source, cell_location(line, "x_m"),
                       "x greater than that of the previous station (" +
                           format_number(table.stations.back().x_m) + " m, line " +
                           std::to_string(table.stations.back().line) + ")",
                       quoted(csv.rows[r].cells[0]));
    }
    if (st.zmin_m > st.zmax_m) {
      throw InputError(source, cell_location(line, "zmax_m"),
                       "zmax_m >= zmin_m = " + format_number(st.zmin_m) + " m",
                       quoted(csv.rows[r].cells[2]));
    }
    st.half_breadth_m.resize(n_waterlines);
    for (std::size_t w = 0; w < n_waterlines; ++w) {
      const int col = static_cast<int>(w + 3);
      const std::optional<double> hb = csv.optional_number(r, col);
      if (!hb) continue;
      const std::string& name = csv.columns[w + 3];
      if (*hb < 0.0) {
        throw InputError(source, cell_location(line, name),
                         "a half-breadth >= 0 m (or an empty cell)",
                         quoted(csv.rows[r].cells[w + 3]));
      }
      const double z = table.waterlines_z_m[w];
      if (z < st.zmin_m || z > st.zmax_m) {
        throw InputError(source, cell_location(line, name),
                         "an empty cell: waterline z = " + format_number(z) +
                             " m lies outside the section's [zmin_m, zmax_m] = [" +
                             format_number(st.zmin_m) + ", " + format_number(st.zmax_m) + "] m",
                         quoted(csv.rows[r].cells[w + 3]));
      }
      st.half_breadth_m[w] = *hb;
    }
    table.stations.push_back(std::move(st));
  }
  if (table.stations.size() < 2) {
    throw InputError(source, "", "at least two stations (rows after the header)",
                     std::to_string(table.stations.size()));
  }
  return table;
}

OffsetsTable read_offsets_csv(const std::string& path) {
  return parse_offsets_csv(read_file(path), path);
}

std::vector<Section> sections_from_offsets(const OffsetsTable& table) {
  std::vector<Section> sections;
  sections.reserve(table.stations.size());
  for (const auto& st : table.stations) {
    Section sec;
    sec.x_m = st.x_m;
    sec.name = "line " + std::to_string(st.line) + " (x = " + format_number(st.x_m) + " m)";
    auto& pts = sec.half_breadth_yz;
    pts.emplace_back(0.0, st.zmin_m);
    std::optional<double> top;
    const std::size_t n = std::min(st.half_breadth_m.size(), table.waterlines_z_m.size());
    for (std::size_t w = 0; w < n; ++w) {
      if (!st.half_breadth_m[w]) continue;
      const double hb = *st.half_breadth_m[w];
      const double z = table.waterlines_z_m[w];
      top = hb;
      const bool inside = z > st.zmin_m && z < st.zmax_m;
      const bool flat_bottom = z == st.zmin_m && hb > 0.0 && z < st.zmax_m;
      if (inside || flat_bottom) pts.emplace_back(hb, z);
    }
    pts.emplace_back(top.value_or(0.0), st.zmax_m);
    sections.push_back(std::move(sec));
  }
  return sections;
}

TriangleMesh mesh_from_offsets(const OffsetsTable& table, int girth_points, SectionCurve curve) {
  return loft_sections(sections_from_offsets(table), girth_points, table.source, curve);
}

}  // namespace dissel
