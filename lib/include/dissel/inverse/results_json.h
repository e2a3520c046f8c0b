// The inverse's result as the JSON that `dissel invert --json` prints (with the program's
// file keys added there) and the Python module's `invert` returns, and the checks of its
// arguments both apply, each message naming the argument as its caller spells it.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dissel/core/ship.h"
#include "dissel/inverse/inverse.h"
#include "dissel/inverse/track.h"

namespace dissel {

// What the inverse's rudder band is, said wherever it is shown (invert, report, Python).
inline constexpr const char* kInverseBandDescription =
    "95 %: +-1.96 sqrt(sigma^2 + bias^2), the posterior sigma from the noise and the estimated smoothing bias; "
    "excludes model error";

// How the caller names the arguments in messages: the program's flags by default, the
// Python module's keywords there.
struct InverseArgumentNames {
  std::string source = "command line";
  std::string speed_kn = "--speed-kn", speed_m_s = "--speed-m-s", threads = "--threads",
              function_tolerance = "--function-tolerance", stall_chi2 = "--stall-chi2",
              heading_noise = "--heading-noise-deg", speed_noise = "--speed-noise-m-s",
              initial_rudder = "--initial-rudder-deg";
};

// The approach speed [m/s] from exactly one of a speed in knots and one in m/s, positive and
// finite; InputError naming the argument otherwise.
double inverse_approach_speed(std::optional<double> speed_kn, std::optional<double> speed_m_s,
                              const InverseArgumentNames& names = {});

// Checks what the inverse cannot check itself: the thread count, the tolerances and noises,
// and the initial rudder angle against the ship's stop. InputError naming the argument.
void check_inverse_options(const InverseOptions& options, const Ship& ship, const InverseArgumentNames& names = {});

// The summary: status, fit, noise, iterations, knots, segments, limits, band and the options
// that shaped it. The keys carry their units.
nlohmann::json inverse_result_json(const Ship& ship, const InverseOptions& options, const InverseResult& result);

}  // namespace dissel
