// Wave-radiation damping of heave, roll and pitch at zero forward speed, in deep water, from
// the Haskind relation with the Froude-Krylov exciting force (docs/radiation-damping.md).
//
// A floating body that oscillates makes waves, and the waves carry energy away: the damping
// B_ij(omega). The Haskind relation gives it from the exciting forces X_j(beta) of regular
// waves of unit amplitude from every heading beta (Newman 1962; Newman 1977, section 6.19):
//     B_ij = k omega / (4 pi rho g^2)  int_0^{2 pi} Re(X_i(beta) conj(X_j(beta))) dbeta,
// k = omega^2 / g. X_j is taken as the Froude-Krylov part only, the incident wave's pressure
//     p = rho g e^{k z} e^{-i k (x cos beta + y sin beta)}
// integrated over the wetted surface at rest: the diffraction part is left out. That is exact
// in the long-wave limit (where B_33 -> rho omega^3 A_wp^2 / (2 g)) and an approximation of
// the order of the diffraction force elsewhere (docs/radiation-damping.md has its size).
//
// The double-body (rigid free surface) hull model radiates no waves, so this is the damping
// its heave, roll and pitch lack. The simulator applies it as a linear damping evaluated at
// each mode's natural frequency (dynamics/model.cpp).
#pragma once

#include <Eigen/Core>

#include "dissel/core/frames.h"
#include "dissel/core/ship.h"
#include "dissel/geometry/mesh.h"

namespace dissel {

struct RadiationDampingOptions {
  // Trapezoidal nodes on [0, 2 pi). 0: chosen from the frequency, ceil(2 k R) + 32 with R the
  // largest horizontal distance of a wetted piece from the waterplane's centroid. |X(beta)|^2
  // holds harmonics of beta up to about 2 k R (Jacobi-Anger: J_m(2 k R) falls faster than
  // exponentially for m > 2 k R), and the trapezoidal rule integrates exactly every harmonic
  // below its node count, so the rule is converged to round-off.
  int headings = 0;
};

// The 3 x 3 damping matrix [N s/m, N s, N m s] in (heave w, roll p, pitch q) about `centre_hull`
// (hull frame), at the wave frequency omega [rad/s], of the hull mesh wetted below the calm
// free surface at `rest`. The forces are in the hull frame. Throws InputError for omega <= 0
// or non-finite, or a hull with no wetted surface.
Eigen::Matrix3d radiation_damping_froude_krylov(const TriangleMesh& hull, const Placement<double>& rest,
                                                const Eigen::Vector3d& centre_hull, const Water& water,
                                                double omega_rad_s, const RadiationDampingOptions& options = {});

}  // namespace dissel
