#include "dissel/io/csv.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>
#include <unordered_set>

#include "dissel/core/error.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/text.h"

namespace dissel {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

std::string line_name(int line) { return "line " + std::to_string(line); }

// Splits one line (without its line end) into cells; see csv.h for the rules.
std::vector<std::string> split_cells(std::string_view line, int line_number,
                                     const std::string& source) {
  std::vector<std::string> cells;
  std::size_t pos = 0;
  for (;;) {
    while (pos < line.size() && is_blank(line[pos])) ++pos;
    std::string cell;
    if (pos < line.size() && line[pos] == '"') {
      const std::size_t open = pos++;
      bool closed = false;
      while (pos < line.size()) {
        if (line[pos] == '"') {
          if (pos + 1 < line.size() && line[pos + 1] == '"') {
            cell += '"';
            pos += 2;
            continue;
          }
          ++pos;
          closed = true;
          break;
        }
        cell += line[pos++];
      }
      if (!closed) {
        throw InputError(
            source, line_name(line_number),
            "a closing '\"' on the same line (cell " + std::to_string(cells.size() + 1) + ")",
            quote_for_message(line.substr(open)));
      }
      while (pos < line.size() && is_blank(line[pos])) ++pos;
      if (pos < line.size() && line[pos] != ',') {
        throw InputError(source, line_name(line_number),
                         "',' or the end of the line after a quoted cell (cell " +
                             std::to_string(cells.size() + 1) + ")",
                         quote_for_message(line.substr(open)));
      }
    } else {
      const std::size_t begin = pos;
      while (pos < line.size() && line[pos] != ',') ++pos;
      const std::string_view text = trim(line.substr(begin, pos - begin));
      if (text.find('"') != std::string_view::npos) {
        throw InputError(source, line_name(line_number),
                         "a '\"' only at the start and end of a quoted cell (cell " +
                             std::to_string(cells.size() + 1) + ")",
                         quote_for_message(text));
      }
      cell.assign(text);
    }
    cells.push_back(std::move(cell));
    if (pos >= line.size()) break;
    ++pos;  // the comma; a comma at the very end opens one more, empty, cell
  }
  return cells;
}

}  // namespace

std::optional<double> parse_number(std::string_view text) {
  // from_chars does not take a leading '+', which people do write ("+0.5").
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, std::chars_format::general);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

CsvTable parse_csv(std::string_view text, const std::string& source) {
  CsvTable table;
  table.source = source;
  // Spreadsheet programs put a byte-order mark in front of UTF-8 files.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);

  int line_number = 0;
  std::size_t pos = 0;
  bool have_header = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);

    const std::string_view content = trim(line);
    if (content.empty()) continue;
    if (content.front() == '#') {
      std::string_view comment = content.substr(1);
      if (!comment.empty() && comment.front() == ' ') comment.remove_prefix(1);
      table.comments.emplace_back(comment);
      continue;
    }

    std::vector<std::string> cells = split_cells(line, line_number, source);
    if (!have_header) {
      std::unordered_set<std::string> seen;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty()) {
          throw InputError(source, line_name(line_number) + " (header)",
                           "a non-empty name for every column",
                           "column " + std::to_string(i + 1) + " unnamed");
        }
        if (!seen.insert(cells[i]).second) {
          throw InputError(source, line_name(line_number) + " (header)", "distinct column names",
                           quote_for_message(cells[i]) + " twice");
        }
      }
      table.columns = std::move(cells);
      table.header_line = line_number;
      have_header = true;
      continue;
    }
    if (cells.size() != table.columns.size()) {
      throw InputError(source, line_name(line_number),
                       std::to_string(table.columns.size()) + " cells, as in the header on line " +
                           std::to_string(table.header_line),
                       std::to_string(cells.size()) + " cells");
    }
    table.rows.push_back({line_number, std::move(cells)});
  }
  if (!have_header) {
    throw InputError(source, "", "a header line naming the columns",
                     text.empty() ? "an empty file" : "only comments and blank lines");
  }
  return table;
}

CsvTable read_csv(const std::string& path) { return parse_csv(read_file(path), path); }

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  std::string available;
  for (const auto& c : columns) available += (available.empty() ? "" : ", ") + c;
  throw InputError(source, line_name(header_line) + " (header)", "a column named '" + name + "'",
                   "columns " + available);
}

bool CsvTable::has_column(const std::string& name) const {
  for (const auto& c : columns) {
    if (c == name) return true;
  }
  return false;
}

double CsvTable::number(std::size_t row, int col) const {
  const Row& r = rows.at(row);
  const std::string& name = columns.at(static_cast<std::size_t>(col));
  const std::string& cell = r.cells.at(static_cast<std::size_t>(col));
  const std::optional<double> value = parse_number(cell);
  if (!value || !std::isfinite(*value)) {
    throw InputError(source, line_name(r.line) + ", column " + name, "a finite number",
                     cell.empty() ? "an empty cell" : quote_for_message(cell));
  }
  return *value;
}

std::optional<double> CsvTable::optional_number(std::size_t row, int col) const {
  const std::string& cell = rows.at(row).cells.at(static_cast<std::size_t>(col));
  if (cell.empty()) return std::nullopt;
  return number(row, col);
}

}  // namespace dissel
