// The ship files of the tests that build a potential-flow hull (the double body: a dense
// panel solve, O(N^2) influences and an O(N^3) LU), for the stage they run in.
//
// In the Release stage of scripts/test.sh they are the files of data/ships/ as they are. In
// the sanitizer stage (a build with -DDISSEL_SANITIZE=ON, which defines
// DISSEL_TEST_UNDER_SANITIZERS) they are the same ships on a coarser mesh of the same hull:
// the Wigley with 21 stations and 9 waterlines instead of 41 and 17, an offsets hull with 9
// girth points instead of 25. The code under test is the same; only the panel count falls
// (the Wigley's double body from 2875 panels, 110 s of CPU under ASan at -O1, to about 700).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "dissel/io/ship_file.h"
#include "support/test_util.h"
#include "support/text_files.h"

namespace dissel::test {

#ifdef DISSEL_TEST_UNDER_SANITIZERS
inline constexpr bool kUnderSanitizers = true;
#else
inline constexpr bool kUnderSanitizers = false;
#endif

// data/ships/NAME as JSON; under the sanitizers with the coarser hull mesh. A relative hull
// path is made absolute, so that the text can be written or parsed anywhere.
inline nlohmann::json hull_test_ship_json(const std::string& name) {
  const std::filesystem::path ships = project_path("data/ships");
  nlohmann::json j = nlohmann::json::parse(read_text(ships / name));
  nlohmann::json& hull = j["hull"];
  if (hull.contains("offsets")) {
    const std::filesystem::path p = hull["offsets"].get<std::string>();
    if (p.is_relative()) hull["offsets"] = (ships / p).lexically_normal().string();
  }
  if (hull.contains("stl")) {
    const std::filesystem::path p = hull["stl"].get<std::string>();
    if (p.is_relative()) hull["stl"] = (ships / p).lexically_normal().string();
  }
  if (kUnderSanitizers) {
    if (hull.contains("wigley")) {
      hull["wigley"]["stations"] = 21;
      hull["wigley"]["waterlines"] = 9;
    } else if (hull.contains("offsets")) {
      hull["girth_points"] = 9;
    }
  }
  return j;
}

// The path of data/ships/NAME for a test that builds its potential-flow hull: the file itself
// in the Release stage; under the sanitizers the coarser copy, written to DIR/NAME.
inline std::string hull_test_ship(const std::filesystem::path& dir, const std::string& name) {
  if (!kUnderSanitizers) return project_path("data/ships/" + name);
  const std::filesystem::path out = dir / name;
  write_text(out, hull_test_ship_json(name).dump(2));
  return out.string();
}

// data/ships/NAME loaded for a library test: the file itself in the Release stage, the
// coarser mesh of the same hull under the sanitizers.
inline Ship load_hull_test_ship(const std::string& name) {
  if (!kUnderSanitizers) return load_ship(project_path("data/ships/" + name));
  return parse_ship_text(hull_test_ship_json(name).dump(), name, project_path("data/ships"));
}

}  // namespace dissel::test
