#include "dissel/core/local_fit.h"

#include <Eigen/Dense>
#include <cmath>

namespace dissel {

Eigen::Vector3d local_fit(const std::vector<double>& t, const std::vector<double>& v, std::size_t i,
                          double w, int degree) {
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Vector4d atb = Eigen::Vector4d::Zero();
  const int m = degree + 1;
  std::size_t lo = i, hi = i;
  while (lo > 0 && t[i] - t[lo - 1] <= w) --lo;
  while (hi + 1 < t.size() && t[hi + 1] - t[i] <= w) ++hi;
  // At least degree + 3 points, widening on the side that has them.
  while (int(hi - lo + 1) < degree + 3) {
    if (lo > 0) --lo;
    if (hi + 1 < t.size()) ++hi;
    if (lo == 0 && hi + 1 == t.size()) break;
  }
  const double span = std::max(t[i] - t[lo], t[hi] - t[i]) * 1.0001 + 1e-12;
  for (std::size_t j = lo; j <= hi; ++j) {
    const double dt = t[j] - t[i];
    const double q = 1.0 - std::pow(std::abs(dt) / span, 3.0);
    const double wt = q * q * q;
    const Eigen::Vector4d phi(1.0, dt, dt * dt, dt * dt * dt);
    for (int a = 0; a < m; ++a) {
      atb(a) += wt * phi(a) * v[j];
      for (int b = 0; b < m; ++b) ata(a, b) += wt * phi(a) * phi(b);
    }
  }
  const Eigen::VectorXd c = ata.topLeftCorner(m, m).ldlt().solve(atb.head(m));
  return Eigen::Vector3d(c(0), m > 1 ? c(1) : 0.0, m > 2 ? 2 * c(2) : 0.0);
}

}  // namespace dissel
