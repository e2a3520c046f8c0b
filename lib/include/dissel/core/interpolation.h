// Linear interpolation in a table, once for the whole toolkit: the propeller's open-water
// curve and the hull's wave-resistance table (extended beyond their ends), a rudder table and
// a track's samples (held at their ends). x strictly increasing, at least two points; the
// callers check their tables when they read them.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "dissel/core/scalar.h"

namespace dissel {

// The segment [xs[i - 1], xs[i]] that holds x, 1 <= i <= xs.size() - 1 (the first or the last
// segment for x beyond the table).
inline std::size_t table_segment(const std::vector<double>& xs, double x) {
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t i = std::size_t(it - xs.begin());
  return std::clamp<std::size_t>(i, 1, xs.size() - 1);
}

// Linear, and extended linearly beyond the table's ends (an open-water K_T keeps falling past
// the last advance ratio). T may be a ceres::Jet: the derivative is the segment's slope.
template <typename T>
T interpolate_extended(const std::vector<double>& xs, const std::vector<double>& ys, const T& x) {
  const std::size_t i = table_segment(xs, value_of(x));
  const T s = (x - T(xs[i - 1])) / T(xs[i] - xs[i - 1]);
  return T(ys[i - 1]) + s * T(ys[i] - ys[i - 1]);
}

// Linear, and held at the first and last values beyond the table's ends.
inline double interpolate_held(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  return interpolate_extended(xs, ys, x);
}

}  // namespace dissel
