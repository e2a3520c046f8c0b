#include "dissel/hydro/radiation_damping.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "dissel/core/error.h"
#include "dissel/geometry/clip.h"

namespace dissel {

Eigen::Matrix3d radiation_damping_froude_krylov(const TriangleMesh& hull, const Placement<double>& rest,
                                                const Eigen::Vector3d& centre_hull, const Water& water,
                                                double omega_rad_s, const RadiationDampingOptions& options) {
  if (!(omega_rad_s > 0.0) || !std::isfinite(omega_rad_s))
    throw InputError("radiation damping", "omega_rad_s", "a positive, finite frequency", std::to_string(omega_rad_s));
  if (options.headings != 0 && options.headings < 8)
    throw InputError("radiation damping", "headings", "0 (automatic) or at least 8", std::to_string(options.headings));
  const WettedSurface wet = clip_below_plane(hull, rest);
  if (wet.facets.empty()) throw InputError("radiation damping", "hull", "a hull wetted at rest", "none below the water");
  const double rho = water.density_kg_m3, g = water.gravity_m_s2;
  const double k = omega_rad_s * omega_rad_s / g;

  // Per wetted piece: earth position of its centroid (phase and depth), and its generalised
  // normal for (heave, roll, pitch): the force on the body of a pressure p is -p n dA, and
  // its moment about the centre -p (r - c) x n dA. One point per piece: the pieces are small
  // against the wavelength at a ship's natural periods (docs/radiation-damping.md).
  struct Piece {
    double x, y;
    Eigen::Vector3d weight;  // -(n_z, ((r - c) x n)_x, ((r - c) x n)_y) A e^{k z}
  };
  std::vector<Piece> pieces;
  pieces.reserve(wet.facets.size());
  for (const WettedFacet& f : wet.facets) {
    const Eigen::Vector3d e = rest.to_earth(f.centroid_m);
    const Eigen::Vector3d m = (f.centroid_m - centre_hull).cross(f.normal);
    Piece p;
    p.x = e.x(), p.y = e.y();
    p.weight = -f.area_m2 * std::exp(k * std::min(e.z(), 0.0)) * Eigen::Vector3d(f.normal.z(), m.x(), m.y());
    pieces.push_back(p);
  }

  // B_ij = k omega / (4 pi rho g^2) int Re(X_i conj(X_j)) dbeta, X = rho g sum e^{-i k (x cos + y sin)} w.
  // The phase is taken about the pieces' mean horizontal position, which changes no |X|.
  double cx = 0.0, cy = 0.0;
  for (const Piece& p : pieces) cx += p.x, cy += p.y;
  cx /= double(pieces.size()), cy /= double(pieces.size());
  double reach = 0.0;
  for (Piece& p : pieces) {
    p.x -= cx, p.y -= cy;
    reach = std::max(reach, std::hypot(p.x, p.y));
  }
  const int n = options.headings > 0 ? options.headings : int(std::ceil(2.0 * k * reach)) + 32;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (int h = 0; h < n; ++h) {
    const double beta = 2.0 * std::numbers::pi * h / n;
    const double cb = std::cos(beta), sb = std::sin(beta);
    Eigen::Vector3cd x = Eigen::Vector3cd::Zero();
    for (const Piece& p : pieces) {
      const double phase = -k * (p.x * cb + p.y * sb);
      x += std::complex<double>(std::cos(phase), std::sin(phase)) * p.weight.cast<std::complex<double>>();
    }
    x *= rho * g;
    sum += (x * x.adjoint()).real();
  }
  const double dbeta = 2.0 * std::numbers::pi / n;
  Eigen::Matrix3d b = k * omega_rad_s / (4.0 * std::numbers::pi * rho * g * g) * dbeta * sum;
  return 0.5 * (b + b.transpose());
}

}  // namespace dissel
