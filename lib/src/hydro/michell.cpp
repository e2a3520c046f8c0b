#include "dissel/hydro/michell.h"

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "dissel/core/error.h"
#include "dissel/io/text.h"

namespace dissel {
namespace {

const char* const kSource = "Michell wave resistance";
// Finer grids than this are a mistake, not a refinement (the cost is x * z * lambda).
constexpr int kMaxPoints = 1'000'000;

void require_positive(double value, const char* field) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw InputError(kSource, field, "a finite value > 0", format_number(value));
  }
}

void require_count(int value, int minimum, const char* field) {
  if (value < minimum || value > kMaxPoints) {
    throw InputError(
        kSource, field,
        "an integer from " + std::to_string(minimum) + " to " + std::to_string(kMaxPoints),
        std::to_string(value));
  }
}

void check_lambda_options(const MichellOptions& options) {
  require_count(options.lambda_points, 2, "options.lambda_points");
  if (!(std::isfinite(options.lambda_max) && options.lambda_max > 1.0)) {
    throw InputError(kSource, "options.lambda_max", "a finite value > 1",
                     format_number(options.lambda_max));
  }
}

// int_1^lambda_max f(lambda) lambda^2 / sqrt(lambda^2 - 1) dlambda, f = |A|^2. With
// lambda = 1 + u^2, dlambda / sqrt(lambda^2 - 1) = 2 du / sqrt(2 + u^2): the integrand is
// smooth at u = 0, so composite Simpson converges as h^4. The tail oscillates (|A|^2 holds
// cos^2(k0 lambda L / 2)) with period 2 pi Fn^2 in lambda; the default 4000 intervals
// resolve it with > 20 nodes a period up to lambda_max = 40 at Fn = 0.2.
template <class F>
double lambda_integral(const F& abs_a_squared, const MichellOptions& options) {
  const int n = options.lambda_points + options.lambda_points % 2;  // Simpson: even count
  const double h = std::sqrt(options.lambda_max - 1.0) / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double u = i * h;
    const double lambda = 1.0 + u * u;
    const double weight = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sum += weight * abs_a_squared(lambda) * lambda * lambda * 2.0 / std::sqrt(2.0 + u * u);
  }
  return sum * h / 3.0;
}

// E0(s) = int_0^1 exp(-s t) dt and E1(s) = int_0^1 t exp(-s t) dt, s >= 0: the exact
// weights of a linear interpolant against exp(m z) on one cell. The series avoids the
// cancellation in (1 - e^-s (1 + s)) / s^2 for small s.
double e0(double s) { return s == 0.0 ? 1.0 : -std::expm1(-s) / s; }

double e1(double s) {
  if (s < 0.5) {
    // sum_n (-s)^n / (n! (n + 2)); 20 terms reach 1e-19 at s = 0.5.
    double term = 1.0, sum = 0.0;
    for (int n = 0; n < 20; ++n) {
      sum += term / (n + 2);
      term *= -s / (n + 1);
    }
    return sum;
  }
  return (1.0 - std::exp(-s) * (1.0 + s)) / (s * s);
}

// P(p) = sin p - p cos p, from the x-integral of the Wigley's dY/dx against e^{ikx}; the
// series sum_{n>=1} (-1)^{n+1} 2n p^{2n+1} / (2n+1)! avoids cancellation for small p.
double sin_minus_p_cos(double p) {
  if (p < 0.5) {
    double sum = 0.0;
    double power = p;  // p^{2n+1} / (2n+1)!
    for (int n = 1; n < 12; ++n) {
      power *= p * p / ((2 * n) * (2 * n + 1));
      sum += (n % 2 == 1 ? 1.0 : -1.0) * 2.0 * n * power;
    }
    return sum;
  }
  return std::sin(p) - p * std::cos(p);
}

// J(s) = int_{-1}^0 (1 - u^2) e^{s u} du = 1/s - 2/s^3 + e^{-s} (2/s^2 + 2/s^3), the
// z-integral of the Wigley's sections (by parts twice); the series
// sum_n (-s)^n / n! * 2 / ((n + 1)(n + 3)) replaces it where the closed form cancels.
double wigley_section_integral(double s) {
  if (s < 1.0) {
    double term = 1.0, sum = 0.0;  // term = (-s)^n / n!
    for (int n = 0; n < 30; ++n) {
      sum += term * 2.0 / ((n + 1.0) * (n + 3.0));
      term *= -s / (n + 1);
    }
    return sum;
  }
  const double s2 = s * s, s3 = s2 * s;
  return 1.0 / s - 2.0 / s3 + std::exp(-s) * (2.0 / s2 + 2.0 / s3);
}

}  // namespace

double michell_wave_resistance_n(const std::function<double(double x, double z)>& half_breadth,
                                 double length_m, double draft_m, double speed_m_s, double g,
                                 double rho, const MichellOptions& options) {
  require_positive(length_m, "length_m");
  require_positive(draft_m, "draft_m");
  require_positive(speed_m_s, "speed_m_s");
  require_positive(g, "g");
  require_positive(rho, "rho");
  require_count(options.x_points, 2, "options.x_points");
  require_count(options.z_points, 2, "options.z_points");
  check_lambda_options(options);
  const int nx = options.x_points, nz = options.z_points;
  const double hx = length_m / (nx - 1), hz = draft_m / (nz - 1);

  // Y on the grid, then dY/dx of its piecewise-linear interpolant: constant on each cell,
  // slope[j][i] on cell (x_i, x_{i+1}) at level z_j.
  std::vector<double> slope(static_cast<size_t>(nz) * (nx - 1));
  std::vector<double> row(nx);
  for (int j = 0; j < nz; ++j) {
    const double z = -draft_m + j * hz;
    for (int i = 0; i < nx; ++i) {
      const double x = -0.5 * length_m + i * hx;
      row[i] = half_breadth(x, z);
      if (!std::isfinite(row[i])) {
        throw InputError(kSource,
                         "half_breadth(" + format_number(x) + ", " + format_number(z) + ")",
                         "a finite half-breadth", format_number(row[i]));
      }
    }
    for (int i = 0; i + 1 < nx; ++i)
      slope[static_cast<size_t>(j) * (nx - 1) + i] = (row[i + 1] - row[i]) / hx;
  }

  const double k0 = g / (speed_m_s * speed_m_s);
  std::vector<std::complex<double>> cell_x(nx - 1);
  std::vector<std::complex<double>> level(nz);
  std::vector<double> weight_z(nz);
  const auto abs_a_squared = [&](double lambda) {
    const double k = k0 * lambda, m = k0 * lambda * lambda;
    // int over a cell of e^{ikx} = e^{ik x_mid} * 2 sin(k hx / 2) / k, exact.
    const double cell_factor = hx * std::sin(0.5 * k * hx) / (0.5 * k * hx);
    for (int i = 0; i + 1 < nx; ++i) {
      const double x_mid = -0.5 * length_m + (i + 0.5) * hx;
      cell_x[i] = std::polar(cell_factor, k * x_mid);
    }
    // Exact weights of the z interpolant against e^{mz}: on (z_j, z_{j+1}) with
    // t = (z_{j+1} - z) / hz, e^{mz} = e^{m z_{j+1}} e^{-s t}, s = m hz.
    const double s = m * hz;
    const double w_lower = hz * e1(s), w_upper = hz * (e0(s) - e1(s));
    for (int j = 0; j < nz; ++j) weight_z[j] = 0.0;
    for (int j = 0; j + 1 < nz; ++j) {
      const double scale = std::exp(m * (-draft_m + (j + 1) * hz));
      weight_z[j] += w_lower * scale;
      weight_z[j + 1] += w_upper * scale;
    }
    std::complex<double> a = 0.0;
    for (int j = 0; j < nz; ++j) {
      if (weight_z[j] == 0.0) continue;  // underflow deep down at large lambda
      const double* sl = &slope[static_cast<size_t>(j) * (nx - 1)];
      std::complex<double> gx = 0.0;
      for (int i = 0; i + 1 < nx; ++i) gx += sl[i] * cell_x[i];
      a += weight_z[j] * gx;
    }
    return std::norm(a);
  };
  const double integral = lambda_integral(abs_a_squared, options);
  return 4.0 * rho * g * g / (std::numbers::pi * speed_m_s * speed_m_s) * integral;
}

double michell_wigley_cw(double froude, double beam_over_length, double draft_over_length,
                         double wetted_area_over_length_squared, const MichellOptions& options) {
  require_positive(froude, "froude");
  require_positive(beam_over_length, "beam_over_length");
  require_positive(draft_over_length, "draft_over_length");
  require_positive(wetted_area_over_length_squared, "wetted_area_over_length_squared");
  check_lambda_options(options);
  // In units of L: k0 L = 1 / Fn^2. With xi = 2x/L, dY/dx = -(2B/L) xi (1 - (z/T)^2), and
  //   int_{-1/2}^{1/2} x e^{ikx} dx = 2i (sin p - p cos p) / k^2, p = k / 2,
  // so |A_x|^2 = 64 b^2 P(p)^2 / k^4; the z factor is t J(k0 lambda^2 t) with t = T/L.
  const double b = beam_over_length, t = draft_over_length;
  const double k0 = 1.0 / (froude * froude);
  const auto abs_a_squared = [&](double lambda) {
    const double k = k0 * lambda;
    const double p = sin_minus_p_cos(0.5 * k);
    const double zf = t * wigley_section_integral(k0 * lambda * lambda * t);
    const double k2 = k * k;
    return 64.0 * b * b * p * p / (k2 * k2) * zf * zf;
  };
  // C_w = R_w / ((1/2) rho U^2 S) = 8 k0^2 / (pi S) * integral, from the prefactor of R_w.
  const double integral = lambda_integral(abs_a_squared, options);
  return 8.0 * k0 * k0 / (std::numbers::pi * wetted_area_over_length_squared) * integral;
}

}  // namespace dissel
