// Scalar-type helpers for code templated on T (double or ceres::Jet). Branches in such
// code (which facets are wet, for example) are taken on the value part only, so that a
// Jet carries the derivative of the smooth branch it is on.
#pragma once

#include <ceres/jet.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dissel {

inline double value_of(double x) { return x; }
template <typename T, int N>
double value_of(const ceres::Jet<T, N>& x) {
  return value_of(x.a);
}

// The inverse's Jet (12 fitted states and the rudder angle): the width for which the
// right-hand side and the potential-flow hull are compiled once, in the library
// (extern template in dynamics/rhs.h and forces/dissel_hull.h).
using Jet13 = ceres::Jet<double, 13>;

template <typename T>
using Vector3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Vector2 = Eigen::Matrix<T, 2, 1>;
template <typename T>
using Matrix3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using Matrix2 = Eigen::Matrix<T, 2, 2>;

}  // namespace dissel
