// Content keys for what the program stores on disk and reads back (the potential-flow hull's
// precompute cache, hydro/double_body_cache.h; the cases of a sweep, dissel/report/sweep.h): a
// fast 64-bit hash of bytes, and the identity of the program that holds this code, so that
// what one build wrote is never taken for what another would compute.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace dissel {

// A 64-bit hash of bytes (8-byte words mixed with multiply-rotate, the tail byte-wise, the
// length folded in). Not cryptographic: a reader that finds an entry by this hash compares
// the entry's whole key, so a collision costs a rebuild, never a wrong result.
std::uint64_t hash_bytes(std::string_view bytes);

// hash_bytes as 16 lower-case hexadecimal digits.
std::string hash_hex(std::string_view bytes);

// "program <hash>:<size>" of the whole file that holds this code (the program, or the
// shared library it is linked into, such as the Python module), computed once per process;
// empty when that file cannot be read (replaced or deleted while running): nothing then
// tells two builds apart, and stored results must not be used.
const std::string& program_identity();

}  // namespace dissel
