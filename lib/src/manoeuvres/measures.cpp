#include "dissel/manoeuvres/measures.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <utility>

#include "dissel/core/error.h"

namespace dissel {
namespace {

using Samples = std::vector<TrackSample>;
constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180.0;

std::string number(double x) {
  std::ostringstream out;
  out.precision(10);
  out << x;
  return out.str();
}

std::string degrees(double rad) {
  std::ostringstream out;
  out.precision(4);
  out << rad / kDegree << "°";
  return out.str();
}

std::string sample_name(std::size_t i) { return "sample " + std::to_string(i); }

// Every function reads the record through these checks, so that the interpolation and
// crossing searches below can assume a clean, strictly increasing, unwrapped record.
void validate(const Samples& s, const std::string& source) {
  if (s.size() < 2) {
    throw InputError(source, "", "at least 2 samples", std::to_string(s.size()) + " sample(s)");
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    const TrackSample& a = s[i];
    const std::pair<const char*, double> fields[] = {{"time_s", a.time_s},
                                                     {"x_m", a.x_m},
                                                     {"y_m", a.y_m},
                                                     {"heading_rad", a.heading_rad},
                                                     {"drift_rad", a.drift_rad},
                                                     {"roll_rad", a.roll_rad},
                                                     {"u_m_s", a.u_m_s},
                                                     {"v_m_s", a.v_m_s},
                                                     {"yaw_rate_rad_s", a.yaw_rate_rad_s},
                                                     {"rudder_rad", a.rudder_rad}};
    for (const auto& [name, value] : fields) {
      if (!std::isfinite(value)) {
        throw InputError(source, sample_name(i) + ", field " + name, "a finite number",
                         number(value));
      }
    }
    if (i == 0) continue;
    if (!(a.time_s > s[i - 1].time_s)) {
      throw InputError(source, sample_name(i) + ", field time_s",
                       "a time after that of sample " + std::to_string(i - 1) + " (" +
                           number(s[i - 1].time_s) + " s)",
                       number(a.time_s));
    }
    // A step of π or more cannot be a ship's turn between two samples; it is a heading
    // wrapped into (-π, π], which would make every heading change below meaningless.
    const double step = a.heading_rad - s[i - 1].heading_rad;
    if (std::fabs(step) >= kPi) {
      throw InputError(
          source, sample_name(i) + ", field heading_rad",
          "an unwrapped heading (a step below π from sample " + std::to_string(i - 1) + ")",
          "a step of " + number(step) + " rad");
    }
  }
}

void check_time(const Samples& s, double t, const std::string& name, const std::string& source) {
  if (!std::isfinite(t) || t < s.front().time_s || t > s.back().time_s) {
    throw InputError(source, name,
                     "a time within the record [" + number(s.front().time_s) + ", " +
                         number(s.back().time_s) + "] s",
                     number(t));
  }
}

void check_positive_angle(double a, const std::string& name, const std::string& source) {
  if (!std::isfinite(a) || a <= 0.0) {
    throw InputError(source, name, "a positive finite angle in radians", number(a));
  }
}

// The index i of the segment [t_i, t_i+1] holding t (t within the record).
std::size_t segment(const Samples& s, double t) {
  const auto it = std::upper_bound(
      s.begin(), s.end(), t, [](double value, const TrackSample& a) { return value < a.time_s; });
  const std::size_t i = it == s.begin() ? 0 : static_cast<std::size_t>(it - s.begin()) - 1;
  return std::min(i, s.size() - 2);
}

// Position and heading between samples: the cubic through the four samples around t
// (fewer at a short record). Its error falls as h⁴, so a turn sampled every degree or two
// gives crossings and positions to a few parts per billion, where a linear interpolant
// would cut the chord (relative error ~ Δψ²/8). It passes through the samples exactly.
template <typename Field>
double cubic_at(const Samples& s, double t, Field field) {
  const std::size_t n = s.size();
  const std::size_t m = std::min<std::size_t>(n, 4);
  const std::size_t i = segment(s, t);
  const std::size_t first = std::min(i == 0 ? 0 : i - 1, n - m);
  double sum = 0.0;
  for (std::size_t j = first; j < first + m; ++j) {
    double weight = 1.0;
    for (std::size_t k = first; k < first + m; ++k) {
      if (k != j) weight *= (t - s[k].time_s) / (s[j].time_s - s[k].time_s);
    }
    sum += weight * field(s[j]);
  }
  return sum;
}

// The other channels (speeds, rates, angles) are only sampled at the execute or averaged;
// linear interpolation cannot overshoot a step such as a rudder order.
template <typename Field>
double linear_at(const Samples& s, double t, Field field) {
  const std::size_t i = segment(s, t);
  const double w = (t - s[i].time_s) / (s[i + 1].time_s - s[i].time_s);
  return (1.0 - w) * field(s[i]) + w * field(s[i + 1]);
}

double heading_of(const TrackSample& a) { return a.heading_rad; }
double x_of(const TrackSample& a) { return a.x_m; }
double y_of(const TrackSample& a) { return a.y_m; }
double speed_of(const TrackSample& a) { return std::hypot(a.u_m_s, a.v_m_s); }

// The heading change from psi0, signed so that the side of interest is positive.
struct HeadingChange {
  const Samples& s;
  double psi0;
  double sign;
  double at(double t) const { return sign * (cubic_at(s, t, heading_of) - psi0); }
  double at_sample(std::size_t k) const { return sign * (s[k].heading_rad - psi0); }
};

// A root of h(t) = level in [a, b], given h(a) < level <= h(b). Bisection, because it cannot
// fail on a noisy record where the interpolant is not monotonic.
double bisect(const HeadingChange& h, double a, double b, double level) {
  for (int it = 0; it < 200; ++it) {
    const double mid = a + 0.5 * (b - a);
    if (mid <= a || mid >= b) break;
    if (h.at(mid) >= level) {
      b = mid;
    } else {
      a = mid;
    }
  }
  return a + 0.5 * (b - a);
}

// The first time at or after t_from at which h reaches level, if any.
std::optional<double> first_crossing(const HeadingChange& h, double t_from, double level) {
  double a = t_from;
  if (h.at(a) >= level) return a;
  for (std::size_t k = segment(h.s, t_from) + 1; k < h.s.size(); ++k) {
    const double b = h.s[k].time_s;
    if (b <= a) continue;
    if (h.at_sample(k) >= level) return bisect(h, a, b, level);
    a = b;
  }
  return std::nullopt;
}

// The last upward crossing of level after t_from (h(t_from) < level <= h(end) assumed).
std::optional<double> last_crossing(const HeadingChange& h, double t_from, double level) {
  const std::size_t n = h.s.size();
  const std::size_t first = segment(h.s, t_from);
  for (std::size_t j = n - 1; j-- > first;) {
    const double a = std::max(h.s[j].time_s, t_from);
    const double b = h.s[j + 1].time_s;
    if (h.at(a) < level && h.at_sample(j + 1) >= level) return bisect(h, a, b, level);
  }
  return std::nullopt;
}

// Time mean of a channel over [t0, end of record]: trapezoidal, so that uneven sampling
// (an adaptive integrator's output) does not weight the dense parts more.
template <typename Field>
double time_mean(const Samples& s, double t0, Field field) {
  double t_prev = t0;
  double f_prev = linear_at(s, t0, field);
  double integral = 0.0;
  for (std::size_t k = segment(s, t0) + 1; k < s.size(); ++k) {
    if (s[k].time_s <= t0) continue;
    const double f = field(s[k]);
    integral += 0.5 * (f + f_prev) * (s[k].time_s - t_prev);
    t_prev = s[k].time_s;
    f_prev = f;
  }
  return integral / (s.back().time_s - t0);
}

struct Circle {
  Eigen::Vector2d centre;
  double radius = 0.0;
  double rms = 0.0;
};

// Least-squares circle: the algebraic (Kåsa) fit as a start, then Gauss–Newton on the
// geometric distances. The algebraic fit alone is biased toward small radii on a short or
// noisy arc; the geometric fit is the maximum-likelihood circle for isotropic position noise.
// Coordinates are centred and scaled first so that the normal equations stay well conditioned
// whatever the earth-frame offset.
std::optional<Circle> fit_circle(const std::vector<Eigen::Vector2d>& points) {
  const int n = static_cast<int>(points.size());
  if (n < 3) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= n;
  double scale = 0.0;
  for (const auto& p : points) scale += (p - mean).squaredNorm();
  scale = std::sqrt(scale / n);
  if (!(scale > 0.0)) return std::nullopt;
  Eigen::MatrixX2d q(n, 2);
  for (int i = 0; i < n; ++i) q.row(i) = ((points[i] - mean) / scale).transpose();

  Eigen::MatrixX3d a(n, 3);
  Eigen::VectorXd rhs(n);
  for (int i = 0; i < n; ++i) {
    a.row(i) << q(i, 0), q(i, 1), 1.0;
    rhs(i) = -q.row(i).squaredNorm();
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixX3d> qr(a);
  if (qr.rank() < 3) return std::nullopt;  // collinear points
  const Eigen::Vector3d def = qr.solve(rhs);
  Eigen::Vector3d p(-0.5 * def(0), -0.5 * def(1), 0.0);
  const double r2 = p.head<2>().squaredNorm() - def(2);
  if (!(r2 > 0.0)) return std::nullopt;
  p(2) = std::sqrt(r2);

  auto residuals = [&](const Eigen::Vector3d& c, Eigen::VectorXd& res, Eigen::MatrixX3d* jac) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d d = q.row(i).transpose() - c.head<2>();
      const double dist = d.norm();
      res(i) = dist - c(2);
      if (jac) {
        if (dist > 0.0) {
          jac->row(i) << -d(0) / dist, -d(1) / dist, -1.0;
        } else {
          jac->row(i) << 0.0, 0.0, -1.0;
        }
      }
    }
    return res.squaredNorm();
  };
  Eigen::VectorXd res(n), trial_res(n);
  Eigen::MatrixX3d jac(n, 3);
  double cost = residuals(p, res, &jac);
  for (int it = 0; it < 100; ++it) {
    const Eigen::Vector3d step = jac.colPivHouseholderQr().solve(-res);
    double length = 1.0;
    bool improved = false;
    for (int halving = 0; halving < 30; ++halving, length *= 0.5) {
      const Eigen::Vector3d trial = p + length * step;
      const double trial_cost = residuals(trial, trial_res, nullptr);
      if (trial_cost <= cost) {
        p = trial;
        cost = trial_cost;
        improved = true;
        break;
      }
    }
    if (!improved || (length * step).norm() < 1e-14 * (1.0 + p.norm())) break;
    cost = residuals(p, res, &jac);
  }
  if (!(p(2) > 0.0)) return std::nullopt;
  Circle c;
  c.centre = mean + scale * p.head<2>();
  c.radius = scale * p(2);
  residuals(p, res, nullptr);
  c.rms = scale * std::sqrt(res.squaredNorm() / n);
  return c;
}

}  // namespace

TurningMeasures turning_measures(const Samples& s, double execute_time_s,
                                 const std::string& source, const SteadyTolerances& steady) {
  validate(s, source);
  check_time(s, execute_time_s, "execute_time_s", source);
  const double te = execute_time_s;
  TurningMeasures m;
  m.execute_time_s = te;
  const double x0 = cubic_at(s, te, x_of);
  const double y0 = cubic_at(s, te, y_of);
  const double psi0 = cubic_at(s, te, heading_of);
  m.approach_speed_m_s = linear_at(s, te, speed_of);

  // The side of the largest heading change: robust against the small transient of the
  // wrong sign some records show just after the order.
  double largest = 0.0;
  for (std::size_t k = segment(s, te); k < s.size(); ++k) {
    if (s[k].time_s < te) continue;
    const double d = s[k].heading_rad - psi0;
    if (std::fabs(d) > std::fabs(largest)) largest = d;
  }
  if (largest == 0.0) {
    m.warnings.push_back("the heading does not change after the execute: no turn to measure");
    return m;
  }
  m.direction = largest > 0.0 ? 1 : -1;
  const double sign = m.direction;
  const HeadingChange h{s, psi0, sign};
  const double c0 = std::cos(psi0), s0 = std::sin(psi0);
  auto along = [&](double t) {
    return (cubic_at(s, t, x_of) - x0) * c0 + (cubic_at(s, t, y_of) - y0) * s0;
  };
  // The earth-frame left normal of the original course, flipped to the turn side.
  auto across = [&](double t) {
    return sign * (-(cubic_at(s, t, x_of) - x0) * s0 + (cubic_at(s, t, y_of) - y0) * c0);
  };

  const std::string largest_text = " (largest heading change " + degrees(std::fabs(largest)) + ")";
  const std::optional<double> t90 = first_crossing(h, te, 0.5 * kPi);
  if (t90) {
    m.reached_90 = true;
    m.time_to_90_s = *t90 - te;
    m.advance_m = along(*t90);
    m.transfer_m = across(*t90);
  } else {
    m.warnings.push_back("the heading change never reaches 90°" + largest_text +
                         ": no advance, transfer or time to 90°");
  }
  const std::optional<double> t180 = first_crossing(h, te, kPi);
  if (t180) {
    m.reached_180 = true;
    m.time_to_180_s = *t180 - te;
    m.tactical_diameter_m = across(*t180);
  } else {
    m.warnings.push_back("the heading change never reaches 180°" + largest_text +
                         ": no tactical diameter and no steady turn");
    return m;
  }

  // The steady circle: the last full turn when there is one after the first 180° (the
  // transient of speed loss and drift build-up is then excluded), else what follows 180°.
  const double total = h.at_sample(s.size() - 1);
  double t_start = 0.0;
  if (total >= 3.0 * kPi) {
    const std::optional<double> t = last_crossing(h, te, total - 2.0 * kPi);
    if (!t) {
      m.warnings.push_back("internal: no start found for the last 360° of the turn");
      return m;
    }
    m.steady_fit_basis = SteadyFitBasis::kLast360;
    t_start = *t;
    m.steady_fit_span_rad = 2.0 * kPi;
  } else if (total > kPi) {
    m.steady_fit_basis = SteadyFitBasis::kAfter180;
    t_start = *t180;
    m.steady_fit_span_rad = total - kPi;
    m.warnings.push_back("the run turned " + degrees(total) +
                         " (less than 540°): the steady circle is fitted over the " +
                         degrees(total - kPi) +
                         " after 180°, which may still hold part of the transient");
  } else {
    m.warnings.push_back("the heading change falls back below 180° by the end of the record (" +
                         degrees(total) + "): no steady turn");
    return m;
  }
  m.steady_fit_start_time_s = t_start;
  const double t_end = s.back().time_s;
  if (!(t_end > t_start)) {
    m.warnings.push_back("the steady span is empty: no steady turn");
    return m;
  }

  std::vector<Eigen::Vector2d> points;
  points.emplace_back(cubic_at(s, t_start, x_of), cubic_at(s, t_start, y_of));
  for (std::size_t k = segment(s, t_start) + 1; k < s.size(); ++k) {
    if (s[k].time_s > t_start) points.emplace_back(s[k].x_m, s[k].y_m);
  }
  if (const std::optional<Circle> circle = fit_circle(points)) {
    m.steady_diameter_m = 2.0 * circle->radius;
    m.steady_centre_x_m = circle->centre.x();
    m.steady_centre_y_m = circle->centre.y();
    m.steady_fit_rms_m = circle->rms;
  } else {
    m.warnings.push_back("no circle fits the " + std::to_string(points.size()) +
                         " track points of the steady span (too few, or collinear)");
  }

  // A steady value only where the run is steady over the window (SteadyTolerances, on
  // the swing max - min of the samples in it); otherwise a warning, and the value is left out.
  const double window_s = t_end - t_start;
  auto swing = [&](auto field) {
    double lo = field(s.back()), hi = lo;
    for (std::size_t k = segment(s, t_start); k < s.size(); ++k) {
      if (s[k].time_s < t_start) continue;
      lo = std::min(lo, field(s[k]));
      hi = std::max(hi, field(s[k]));
    }
    return hi - lo;
  };
  auto unsteady = [&](const std::string& what, const std::string& found, const std::string& limit) {
    m.warnings.push_back("not steady: the " + what + " swings by " + found + " over the steady window (" +
                         std::to_string(int(std::lround(window_s))) + " s from " +
                         std::to_string(int(std::lround(t_start))) + " s; at most " + limit +
                         " for a steady value): the steady " + what + " is left out");
  };
  auto percent = [](double x) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(2) << 100.0 * x << " %";
    return o.str();
  };
  if (m.steady_diameter_m && *m.steady_fit_rms_m > steady.circle_rms_ratio * 0.5 * *m.steady_diameter_m) {
    unsteady("turning diameter (rms of the track about the fitted circle)",
             percent(2.0 * *m.steady_fit_rms_m / *m.steady_diameter_m) + " of the radius",
             percent(steady.circle_rms_ratio));
    m.steady_diameter_m.reset();
  }
  const double v_steady = time_mean(s, t_start, speed_of);
  const double v_swing = swing(speed_of);
  if (v_swing <= steady.speed_swing_ratio * std::fabs(v_steady)) {
    m.steady_speed_m_s = v_steady;
    if (m.approach_speed_m_s > 0.0) {
      m.steady_speed_ratio = v_steady / m.approach_speed_m_s;
      m.speed_loss_ratio = 1.0 - *m.steady_speed_ratio;
    } else {
      m.warnings.push_back("the approach speed is zero: no speed ratios");
    }
  } else {
    unsteady("speed", percent(v_swing / std::fabs(v_steady)) + " of its mean", percent(steady.speed_swing_ratio));
  }
  const double r_steady = sign * time_mean(s, t_start, [](const TrackSample& a) { return a.yaw_rate_rad_s; });
  const double r_swing = swing([](const TrackSample& a) { return a.yaw_rate_rad_s; });
  if (r_swing <= steady.yaw_rate_swing_ratio * std::fabs(r_steady)) {
    m.steady_yaw_rate_rad_s = r_steady;
  } else {
    unsteady("yaw rate", percent(r_swing / std::fabs(r_steady)) + " of its mean", percent(steady.yaw_rate_swing_ratio));
  }
  // In a port turn the bow points inside the circle, so v < 0 and β < 0; the normal case is
  // reported positive in either direction. Heel positive outward likewise.
  const double beta_swing = swing([](const TrackSample& a) { return a.drift_rad; });
  if (beta_swing <= steady.angle_swing_rad) {
    m.steady_drift_rad = -sign * time_mean(s, t_start, [](const TrackSample& a) { return a.drift_rad; });
  } else {
    unsteady("drift", degrees(beta_swing), degrees(steady.angle_swing_rad));
  }
  const double phi_swing = swing([](const TrackSample& a) { return a.roll_rad; });
  if (phi_swing <= steady.angle_swing_rad) {
    m.steady_heel_rad = sign * time_mean(s, t_start, [](const TrackSample& a) { return a.roll_rad; });
  } else {
    unsteady("heel", degrees(phi_swing), degrees(steady.angle_swing_rad));
  }
  return m;
}

ZigzagMeasures zigzag_measures(const Samples& s, double execute_time_s, double rudder_rad,
                               double heading_check_rad, const std::string& source) {
  validate(s, source);
  check_time(s, execute_time_s, "execute_time_s", source);
  check_positive_angle(rudder_rad, "rudder_rad", source);
  check_positive_angle(heading_check_rad, "heading_check_rad", source);
  const double te = execute_time_s;
  const double check = heading_check_rad;
  ZigzagMeasures z;
  z.execute_time_s = te;
  z.rudder_rad = rudder_rad;
  z.heading_check_rad = check;
  const double psi0 = cubic_at(s, te, heading_of);

  // The first order is the first deflection past half the commanded angle: a course-keeping
  // rudder of a degree or two before the execute must not set the side. Positive rudder
  // turns to starboard, where the heading decreases.
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s[k].time_s >= te && std::fabs(s[k].rudder_rad) >= 0.5 * rudder_rad) {
      z.first_direction = s[k].rudder_rad > 0.0 ? -1 : 1;
      break;
    }
  }
  if (z.first_direction == 0) {
    for (std::size_t k = 0; k < s.size(); ++k) {
      const double d = s[k].heading_rad - psi0;
      if (s[k].time_s >= te && std::fabs(d) >= check) {
        z.first_direction = d > 0.0 ? 1 : -1;
        break;
      }
    }
    if (z.first_direction == 0) {
      z.warnings.push_back(
          "no rudder deflection of δ/2 and no heading change of ψ after the "
          "execute: no zigzag to measure");
      return z;
    }
    z.warnings.push_back(
        "no rudder deflection of δ/2 after the execute: the first side is taken from the "
        "heading");
  }

  double t = te;
  double side = z.first_direction;
  for (std::size_t guard = 0; guard < s.size(); ++guard) {
    const std::optional<double> tc = first_crossing(HeadingChange{s, psi0, side}, t, check);
    if (!tc) break;
    z.execute_times_s.push_back(*tc);
    t = *tc;
    side = -side;
  }
  const std::size_t executes = z.execute_times_s.size();
  if (executes == 0) {
    z.warnings.push_back("the heading change never reaches the check angle " + degrees(check));
    return z;
  }

  // The extremum after execute n is the peak of the heading change on that side between it
  // and the next execute (the next execute bounds it on a noisy record, where "the first
  // local extremum" could be a ripple). After the last execute it counts only if the heading
  // has turned back before the record ends.
  side = z.first_direction;
  for (std::size_t n = 0; n < executes; ++n, side = -side) {
    const HeadingChange h{s, psi0, side};
    const double ta = z.execute_times_s[n];
    const double tb = n + 1 < executes ? z.execute_times_s[n + 1] : s.back().time_s;
    std::size_t best = s.size();
    for (std::size_t k = segment(s, ta); k < s.size() && s[k].time_s <= tb; ++k) {
      if (s[k].time_s < ta) continue;
      if (best == s.size() || h.at_sample(k) > h.at_sample(best)) best = k;
    }
    if (best == s.size() || best == 0 || best + 1 >= s.size()) {
      z.warnings.push_back("no heading extremum after execute " + std::to_string(n + 1) +
                           " within the record");
      break;
    }
    // Golden-section search of the cubic interpolant about the peak sample: the peak value
    // is then as accurate as the interpolant (h⁴), where the sample maximum is off by
    // (ω h)²/8 of the amplitude.
    double a = s[best - 1].time_s, b = s[best + 1].time_s;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = b - g * (b - a), d = a + g * (b - a);
    double hc = h.at(c), hd = h.at(d);
    for (int it = 0; it < 200 && b - a > 1e-12 * (1.0 + std::fabs(b)); ++it) {
      if (hc > hd) {
        b = d;
        d = c;
        hd = hc;
        c = b - g * (b - a);
        hc = h.at(c);
      } else {
        a = c;
        c = d;
        hc = hd;
        d = a + g * (b - a);
        hd = h.at(d);
      }
    }
    double t_peak = 0.5 * (a + b);
    double h_peak = h.at(t_peak);
    if (h_peak < h.at_sample(best)) {  // the interpolant is not unimodal there (noise)
      t_peak = s[best].time_s;
      h_peak = h.at_sample(best);
    }
    z.extremum_times_s.push_back(t_peak);
    z.extremum_heading_change_rad.push_back(side * h_peak);
    z.overshoots_rad.push_back(h_peak - check);
  }

  z.initial_turning_time_s = z.execute_times_s[0] - te;
  if (executes >= 2) {
    z.time_to_second_execute_s = z.execute_times_s[1] - te;
  } else {
    z.warnings.push_back("only one execute: no second execute time");
  }
  if (executes >= 3) {
    z.first_cycle_period_s = z.execute_times_s[2] - z.execute_times_s[0];
  } else {
    z.warnings.push_back("fewer than three executes: no period of the first full cycle");
  }
  if (!z.overshoots_rad.empty()) z.first_overshoot_rad = z.overshoots_rad[0];
  if (z.overshoots_rad.size() >= 2) {
    z.second_overshoot_rad = z.overshoots_rad[1];
  } else {
    z.warnings.push_back("no second overshoot within the record");
  }
  return z;
}

std::optional<double> initial_turning_distance(const Samples& s, double execute_time_s,
                                               double heading_change_rad,
                                               const std::string& source) {
  validate(s, source);
  check_time(s, execute_time_s, "execute_time_s", source);
  check_positive_angle(heading_change_rad, "heading_change_rad", source);
  const double te = execute_time_s;
  const double psi0 = cubic_at(s, te, heading_of);
  const std::optional<double> to_port =
      first_crossing(HeadingChange{s, psi0, 1.0}, te, heading_change_rad);
  const std::optional<double> to_starboard =
      first_crossing(HeadingChange{s, psi0, -1.0}, te, heading_change_rad);
  if (!to_port && !to_starboard) return std::nullopt;
  const double t_end = to_port && to_starboard ? std::min(*to_port, *to_starboard)
                                               : (to_port ? *to_port : *to_starboard);
  // The speed integral rather than the length of the position polyline: position noise
  // always lengthens a polyline, while speed noise averages out.
  double t_prev = te;
  double v_prev = linear_at(s, te, speed_of);
  double reach = 0.0;
  for (std::size_t k = segment(s, te) + 1; k < s.size() && s[k].time_s < t_end; ++k) {
    if (s[k].time_s <= te) continue;
    const double v = speed_of(s[k]);
    reach += 0.5 * (v + v_prev) * (s[k].time_s - t_prev);
    t_prev = s[k].time_s;
    v_prev = v;
  }
  reach += 0.5 * (v_prev + linear_at(s, t_end, speed_of)) * (t_end - t_prev);
  return reach;
}

ImoCheck imo_check(const ImoInputs& in, const std::string& source) {
  if (!std::isfinite(in.length_pp_m) || in.length_pp_m <= 0.0) {
    throw InputError(source, "length_pp_m", "a positive finite length", number(in.length_pp_m));
  }
  if (!std::isfinite(in.approach_speed_m_s) || in.approach_speed_m_s <= 0.0) {
    throw InputError(source, "approach_speed_m_s", "a positive finite speed",
                     number(in.approach_speed_m_s));
  }
  const double length = in.length_pp_m;
  ImoCheck check;
  const double lv = length / in.approach_speed_m_s;
  check.length_over_speed_s = lv;

  auto add = [&](const char* name, const std::optional<double>& value, double limit,
                 const char* unit, std::string rule) {
    if (!value) return;
    if (!std::isfinite(*value)) {
      throw InputError(source, name, "a finite value", number(*value));
    }
    ImoCriterion c;
    c.name = name;
    c.value = *value;
    c.limit = limit;
    c.unit = unit;
    c.rule = std::move(rule);
    c.pass = *value <= limit;
    check.all_pass = check.all_pass && c.pass;
    check.criteria.push_back(std::move(c));
  };
  // The overshoot bands of MSC.137(76) in L/V; both are continuous at 10 s and 30 s.
  const double first_10_deg = lv < 10.0 ? 10.0 : (lv >= 30.0 ? 20.0 : 5.0 + 0.5 * lv);
  const double second_10_deg = lv < 10.0 ? 25.0 : (lv >= 30.0 ? 40.0 : 17.5 + 0.75 * lv);
  const std::string band =
      lv < 10.0 ? "L/V < 10 s" : (lv >= 30.0 ? "L/V >= 30 s" : "10 s <= L/V < 30 s");

  add("advance", in.advance_m, 4.5 * length, "m", "advance <= 4.5 L");
  add("tactical_diameter", in.tactical_diameter_m, 5.0 * length, "m", "tactical diameter <= 5 L");
  add("zigzag_10_10_first_overshoot", in.zigzag_10_first_overshoot_rad, first_10_deg * kDegree,
      "rad", band + ": " + (lv < 10.0 ? "<= 10°" : (lv >= 30.0 ? "<= 20°" : "<= (5 + L/V / 2)°")));
  add("zigzag_10_10_second_overshoot", in.zigzag_10_second_overshoot_rad, second_10_deg * kDegree,
      "rad",
      band + ": " + (lv < 10.0 ? "<= 25°" : (lv >= 30.0 ? "<= 40°" : "<= (17.5 + 0.75 L/V)°")));
  add("zigzag_20_20_first_overshoot", in.zigzag_20_first_overshoot_rad, 25.0 * kDegree, "rad",
      "<= 25°");
  add("initial_turning_distance", in.initial_turning_distance_m, 2.5 * length, "m",
      "10° heading change with 10° rudder within 2.5 L of track");
  add("stopping_track_reach", in.stopping_track_reach_m, 15.0 * length, "m",
      "stopping track reach <= 15 L");
  return check;
}

}  // namespace dissel
