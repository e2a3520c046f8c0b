// Small helpers for showing input text in error messages: a piece of a file quoted so that
// it stays short and printable whatever the file holds, and a byte offset turned into the
// "line L, column C" that the readers put in InputError's location.
//
//   throw InputError(path, "line 12", "a finite number", quote_for_message(cell));
//   // -> "data.csv: line 12: expected a finite number, found '1.2.3'"
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace dissel {

// `text` in single quotes for a message: at most its first 60 bytes (then "..."), control
// bytes (below 0x20, and 0x7f) written as \xNN. With `escape_non_ascii`, bytes from 0x80
// up are escaped too, so that a binary file read as text still gives a readable message;
// without it UTF-8 text is shown as it is.
std::string quote_for_message(std::string_view text, bool escape_non_ascii = false);

// "line L, column C" of the byte at `offset` in `text` (both from 1; columns count bytes;
// an offset past the end is taken as the end).
std::string line_and_column(std::string_view text, std::size_t offset);

// A number as messages show it: up to 9 significant digits ("%.9g").
std::string format_number(double v);

}  // namespace dissel
