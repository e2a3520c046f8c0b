// Wave resistance of a thin ship by Michell's integral (Michell 1898; the linearised steady
// free surface of docs/wave-resistance.md). One path takes any half-breadth function on the
// centre plane and integrates it numerically; the other is the Wigley hull, whose
// amplitude function has a closed form, and serves as the reference for the first.
#pragma once

#include <functional>

namespace dissel {

// The quadratures of Michell's integral. The defaults reproduce the Wigley closed form to
// about 1e-4 for 0.2 <= Fn <= 0.5 (docs/wave-resistance.md has the convergence study).
struct MichellOptions {
  // General path only: nodes of the (uniform) grid from x = -L/2 to L/2 and z = -T to 0.
  // The half-breadth is interpolated linearly between nodes and the interpolant is
  // integrated against the exponential kernel exactly (Filon's idea), so the error is
  // O(h^2) whatever the wavenumber.
  int x_points = 201;
  int z_points = 81;
  // Simpson intervals in u = sqrt(lambda - 1) on [0, sqrt(lambda_max - 1)]; the substitution
  // removes the 1/sqrt(lambda^2 - 1) singularity at lambda = 1 and crowds nodes there.
  int lambda_points = 4000;
  // Upper limit of the lambda integral (lambda = sec theta of the wave direction). The
  // integrand falls like lambda^-5 for a hull with finite entrance angle, so the truncated
  // tail is O(lambda_max^-4).
  double lambda_max = 40.0;
};

// Michell's wave resistance in newtons,
//   R_w = (4 rho g^2 / (pi U^2)) int_1^inf |A(lambda)|^2 lambda^2 / sqrt(lambda^2 - 1) dlambda,
//   A(lambda) = int_{-T}^0 int_{-L/2}^{L/2} dY/dx exp(k0 lambda^2 z + i k0 lambda x) dx dz,
// k0 = g / U^2 (Michell 1898; docs/wave-resistance.md). half_breadth(x, z) is
// Y >= 0 on the centre plane with x from -L/2 (aft) to L/2 (forward) and z from -T (keel)
// to 0 (waterline); the sign convention of x does not change R_w. The hull is symmetric
// about y = 0 and wall-sided above z = 0 in the linear theory.
//
// Throws InputError("Michell wave resistance", "<argument>", ...) for a non-positive or
// non-finite length, draft, speed, g or rho, for fewer than 2 x or z points or 2 lambda
// intervals, lambda_max <= 1, or a non-finite half-breadth value.
double michell_wave_resistance_n(const std::function<double(double x, double z)>& half_breadth,
                                 double length_m, double draft_m, double speed_m_s, double g,
                                 double rho, const MichellOptions& options = {});

// The wetted area at rest of the Wigley hull with B/L = 0.1, T/L = 0.0625, divided by L^2
// (docs/methods: 0.14879), the usual reference area of its C_w.
inline constexpr double kWigleyWettedAreaOverLengthSquared = 0.14879;

// C_w = R_w / ((1/2) rho U^2 S) of the Wigley hull Y = (B/2)(1 - (2x/L)^2)(1 - (z/T)^2) by
// Michell's integral, with the x and z integrals of A(lambda) in closed form and only the
// lambda integral numerical (x_points and z_points of `options` are unused).
// froude = U / sqrt(g L); wetted_area_over_length_squared = S / L^2 (for the standard
// proportions, kWigleyWettedAreaOverLengthSquared). C_w depends on nothing else.
//
// Throws InputError("Michell wave resistance", "<argument>", ...) for a non-positive or
// non-finite argument, fewer than 2 lambda intervals or lambda_max <= 1.
double michell_wigley_cw(double froude, double beam_over_length, double draft_over_length,
                         double wetted_area_over_length_squared,
                         const MichellOptions& options = {});

}  // namespace dissel
