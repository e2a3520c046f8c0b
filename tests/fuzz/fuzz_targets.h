// One fuzzing entry point per input reader. Each takes arbitrary bytes, runs the reader and
// whatever the toolkit does next with a successful result, and swallows dissel::InputError
// only: any other exception, like a crash or a sanitizer report, escapes to libFuzzer (or
// to the regression test that replays the saved inputs) as a bug.
#pragma once

#include <cstddef>
#include <cstdint>

namespace dissel {

// parse_stl, then weld, validate_and_orient, signed_volume and bounding_box.
int fuzz_stl(const std::uint8_t* data, std::size_t size);
// parse_csv, then every column lookup and every cell through number() and optional_number().
int fuzz_csv(const std::uint8_t* data, std::size_t size);
// parse_offsets_csv, then mesh_from_offsets(table, 8).
int fuzz_offsets(const std::uint8_t* data, std::size_t size);
// parse_ship_text without building the hull, then checks that ship_to_json of the result
// parses back (a failure there is a bug in the writer and escapes as std::logic_error).
int fuzz_ship_json(const std::uint8_t* data, std::size_t size);

}  // namespace dissel
