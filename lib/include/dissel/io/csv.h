// A small reader for the project's CSV data files (captive tests, offsets, particulars).
// Lines whose first non-blank character is '#' are comments and are kept; blank lines are
// skipped; the first other line is the header, every later line a row of string cells
// that remembers its line number, so that a bad value is reported as "file: line 12,
// column speed_kn".
//
// Format rules: cells are separated by ',', and spaces or tabs around a cell are dropped.
// A cell may be enclosed in double quotes to hold commas or outer spaces ("a, b"); a
// doubled quote inside stands for one quote. A quoted cell cannot span lines, and a quote
// anywhere else in a cell is an error. Every row must have exactly as many cells as the
// header; a trailing comma counts as one more, empty, cell. CRLF line ends and a leading
// UTF-8 byte-order mark are accepted. Column names must be non-empty and distinct.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dissel {

struct CsvTable {
  std::string source;                 // file path (or description) used in messages
  std::vector<std::string> comments;  // text after '#', one leading space dropped, in order
  std::vector<std::string> columns;   // header cells
  int header_line = 0;                // 1-based line number of the header
  struct Row {
    int line = 0;                    // 1-based line number in the source
    std::vector<std::string> cells;  // exactly columns.size() of them
  };
  std::vector<Row> rows;

  // Index of the named column (exact, case-sensitive match). Throws InputError naming the
  // source and listing the available columns when there is none.
  int column(const std::string& name) const;
  bool has_column(const std::string& name) const;

  // The cell as a finite number; throws InputError(source, "line L, column NAME",
  // "a finite number", "'abc'") otherwise, also for an empty cell. `row` and `col` must
  // be valid indices (std::out_of_range otherwise: that is a programming error).
  double number(std::size_t row, int col) const;
  // As number(), but an empty cell gives std::nullopt.
  std::optional<double> optional_number(std::size_t row, int col) const;
};

// Parses CSV text; `source` names it in error messages. Throws InputError for a missing
// header, bad quoting, duplicate or empty column names, or a row of the wrong length.
CsvTable parse_csv(std::string_view text, const std::string& source);

// Reads and parses a CSV file; an unreadable file throws InputError.
CsvTable read_csv(const std::string& path);

// Parses the whole of `text` as a decimal number (an optional sign, digits, an optional
// exponent; "inf" and "nan" are returned as such so that callers can name them). Returns
// std::nullopt for anything else, including leading or trailing spaces and values beyond
// the range of double.
std::optional<double> parse_number(std::string_view text);

}  // namespace dissel
