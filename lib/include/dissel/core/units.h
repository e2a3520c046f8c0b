// The two non-SI units users give and read everywhere: the degree and the knot. Inside the
// library every angle is in radians and every speed in m/s; these convert at the edges.
#pragma once

namespace dissel {

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;  // one degree [rad]
inline constexpr double kKnot = 1852.0 / 3600.0;                 // one knot [m/s]

}  // namespace dissel
