// Whole-file input and output with clean failure. Readers load a file into memory in one
// call so that parsers work on bytes, and writers replace a file atomically (write a
// temporary file in the same folder, flush, rename) so that a crash or a full disk never
// leaves a half-written result behind.
#pragma once

#include <string>
#include <string_view>

namespace dissel {

// Writes `content` to `path + ".tmp-<pid>"` in the same folder, flushes it to disk and
// renames it over `path`. On any failure the temporary file is removed and
// InputError(path, "", "a writable file", <system error text>) is thrown; `path` then
// still holds its previous content (or does not exist). If `path` is a symbolic link,
// the link itself is replaced.
void write_file_atomic(const std::string& path, std::string_view content);

// Reads the whole file as bytes (no newline translation). A missing, unreadable or
// non-regular file throws InputError(path, "", "a readable file", <system error text>).
std::string read_file(const std::string& path);

}  // namespace dissel
