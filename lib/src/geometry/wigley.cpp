#include "dissel/geometry/wigley.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "dissel/core/error.h"
#include "dissel/io/text.h"
#include "dissel/geometry/sections.h"

namespace dissel {
namespace {

const char* const kSource = "Wigley parameters";
// More levels than this is a mistake, not a refinement (loft_sections caps the grid too).
constexpr int kMaxLevels = 100'000;

void require_positive(double value, const char* field, const char* what) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw InputError(kSource, field, what, format_number(value));
  }
}

void require_count(int value, int minimum, const char* field, const char* what) {
  if (value < minimum || value > kMaxLevels) {
    throw InputError(kSource, field,
                     std::string(what) + " between " + std::to_string(minimum) + " and " +
                         std::to_string(kMaxLevels),
                     std::to_string(value));
  }
}

}  // namespace

TriangleMesh make_wigley(const WigleyParameters& p) {
  require_positive(p.length_m, "length_m", "a positive length");
  require_positive(p.beam_m, "beam_m", "a positive beam");
  require_positive(p.draft_m, "draft_m", "a positive draft");
  require_positive(p.depth_m, "depth_m", "a positive depth");
  if (p.depth_m < p.draft_m) {
    throw InputError(kSource, "depth_m",
                     "a depth at least the draft (" + format_number(p.draft_m) + " m)",
                     format_number(p.depth_m));
  }
  require_count(p.stations, 3, "stations", "a number of stations");
  require_count(p.waterlines, 1, "waterlines", "a number of waterlines");

  const double L = p.length_m, B = p.beam_m, T = p.draft_m, D = p.depth_m;
  const int below = p.waterlines;
  // Above the waterline the wall is straight in z, so the levels there only need to keep
  // the facets' aspect ratio near that of the levels below.
  const double above_estimate = std::round((D - T) / (T / below));
  const int above =
      D > T ? static_cast<int>(std::clamp(above_estimate, 1.0, static_cast<double>(kMaxLevels)))
            : 0;

  const std::size_t levels = static_cast<std::size_t>(below) + static_cast<std::size_t>(above) + 1;
  if (levels > kMaxLoftGridPoints / static_cast<std::size_t>(p.stations)) {
    throw InputError(
        kSource, "",
        "at most " + std::to_string(kMaxLoftGridPoints) + " grid points (stations x z levels)",
        std::to_string(p.stations) + " stations x " + std::to_string(levels) + " levels");
  }

  std::vector<double> z;
  z.reserve(static_cast<std::size_t>(below + above + 1));
  for (int j = 0; j < below; ++j) z.push_back(T * j / below);
  z.push_back(T);
  for (int j = 1; j < above; ++j) z.push_back(T + (D - T) * j / above);
  if (above > 0) z.push_back(D);

  std::vector<Section> sections(static_cast<std::size_t>(p.stations));
  for (int i = 0; i < p.stations; ++i) {
    const bool end = i == 0 || i + 1 == p.stations;
    const double x = i + 1 == p.stations ? L : L * i / (p.stations - 1);
    const double u = 2.0 * (x - 0.5 * L) / L;
    // The ends are set to zero exactly so that they become knife edges.
    const double waterline_half_breadth = end ? 0.0 : 0.5 * B * std::max(0.0, 1.0 - u * u);
    Section& s = sections[static_cast<std::size_t>(i)];
    s.x_m = x;
    s.half_breadth_yz.reserve(z.size());
    for (std::size_t j = 0; j < z.size(); ++j) {
      const double zeta = std::min(z[j], T) - T;
      const double v = zeta / T;
      // At the keel (j = 0) v = -1 exactly, so the keel point lies on the centre plane.
      const double y = j == 0 ? 0.0 : waterline_half_breadth * std::max(0.0, 1.0 - v * v);
      s.half_breadth_yz.emplace_back(y, z[j]);
    }
  }
  return loft_sections(sections, kKeepSectionPoints, kSource);
}

}  // namespace dissel
