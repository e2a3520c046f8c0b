// The inverse: least squares over the whole rudder history (multiple shooting) and the
// quasi-steady shortcut [23], [24]. docs/inverse.md explains the choices.
#include "dissel/inverse/inverse.h"
#include "dissel/core/units.h"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <type_traits>

#include "dissel/core/error.h"
#include "dissel/core/interpolation.h"
#include "dissel/core/local_fit.h"
#include "dissel/dynamics/rhs.h"
#include "dissel/dynamics/simulation.h"
#include "dissel/io/text.h"

namespace dissel {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kNs = 12;  // fitted states kX..kR; kRudder is prescribed, not a state here
using Jet = ceres::Jet<double, kNs + 1>;  // 12 states and the rudder angle
// The right-hand side for it is compiled once, in the library (dynamics/rhs.h).
static_assert(std::is_same_v<Jet, Jet13>);
using Vec12 = Eigen::Matrix<double, kNs, 1>;
using Mat12 = Eigen::Matrix<double, kNs, kNs>;

// The right-hand side under a prescribed rudder angle, optionally with its Jacobian with
// respect to kX..kR (A) and the angle (b), exact through ceres::Jet.
struct Rhs {
  const SimulationModel& model;
  const ModelParameters<double>& params;
  ModelParameters<Jet> params_jet;
  double rps;
  RhsWorkspace<double> ws;
  RhsWorkspace<Jet> ws_jet;

  Rhs(const SimulationModel& m, const ModelParameters<double>& p, double n)
      : model(m), params(p), params_jet(parameters_as<Jet>(p)), rps(n) {}

  Vec12 value(const StateVector<double>& x, double delta) {
    Commands<double> c;
    c.rudder_order_rad = delta;
    c.propeller_rps = rps;
    c.rudder_angle_prescribed = true;
    return state_derivative(model, params, x, c, ws).head<kNs>();
  }
  Vec12 jacobian(const StateVector<double>& x, double delta, Mat12& a, Vec12& b) {
    StateVector<Jet> xj;
    for (int i = 0; i < kNs; ++i) xj(i) = Jet(x(i), i);
    xj(kRudder) = Jet(delta);
    Commands<Jet> c;
    c.rudder_order_rad = Jet(delta, kNs);
    c.propeller_rps = Jet(rps);
    c.rudder_angle_prescribed = true;
    const StateVector<Jet> f = state_derivative(model, params_jet, xj, c, ws_jet);
    Vec12 out;
    for (int i = 0; i < kNs; ++i) {
      out(i) = f(i).a;
      a.row(i) = f(i).v.head<kNs>().transpose();
      b(i) = f(i).v(kNs);
    }
    return out;
  }
};

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Huber's loss applied inside a residual: r -> sqrt(rho(|r|^2)) r / |r|, so that half the
// squared norm is Huber's cost while one residual block holds many fixes. G = d(out)/d(r).
void huber2(double a, const double r[2], double out[2], Eigen::Matrix2d& g) {
  const double n = std::hypot(r[0], r[1]);
  if (n <= a) {
    out[0] = r[0], out[1] = r[1];
    g.setIdentity();
    return;
  }
  const double phi = std::sqrt(2 * a * n - a * a);
  const Eigen::Vector2d u(r[0] / n, r[1] / n);
  out[0] = phi * u(0), out[1] = phi * u(1);
  g = (a / phi) * u * u.transpose() + (phi / n) * (Eigen::Matrix2d::Identity() - u * u.transpose());
}
double huber1(double a, double r, double& g) {
  if (std::abs(r) <= a) {
    g = 1.0;
    return r;
  }
  const double phi = std::sqrt(2 * a * std::abs(r) - a * a);
  g = a / phi;
  return r > 0 ? phi : -phi;
}

// ---- The least-squares problem.

// Fixes further than this many sigma from the fit are left out of the discrepancy (outliers).
constexpr double kDiscrepancyCut = 4.0;
// The steady start's sigma, in degrees of rudder: the sway and yaw accelerations that this
// much rudder gives at the approach.
constexpr double kSteadyStartDeg = 1.0;
// The sigma of a given rudder angle at the first fix (InverseOptions::initial_rudder_rad).
constexpr double kInitialRudderSigma = 0.5 * 3.14159265358979323846 / 180.0;
// The Huber corner of the total-variation prior (RudderPrior::kHeld): knot steps below it
// are penalised quadratically [rad].
constexpr double kVariationEps = 0.25 * 3.14159265358979323846 / 180.0;

struct Segment {
  int first_fix = 0, last_fix = 0;  // inclusive; last_fix is the next segment's first
  int first_knot = 0, knots = 0;
  bool last = false;
};

struct ProblemData {
  const SimulationModel* model = nullptr;
  const ModelParameters<double>* params = nullptr;
  const Track* track = nullptr;
  double rps = 0, max_step = 0, sigma = 1, sigma_heading = 1, sigma_speed = 1, huber = 3;
  double t0 = 0, spacing = 1;
  std::vector<Segment> segments;
  Vec12 continuity_weight;
  // Work counters (SegmentCost::Evaluate may run on several threads).
  mutable std::atomic<long long> evaluations{0}, jacobian_evaluations{0}, rhs{0}, rhs_jet{0};
};

// The number of RK4 steps propagate_segment takes over `fix_times`.
int rk4_steps(const std::vector<double>& fix_times, double max_step_s) {
  int steps = 0;
  for (std::size_t j = 1; j < fix_times.size(); ++j)
    steps += std::max(1, int(std::ceil((fix_times[j] - fix_times[j - 1]) / max_step_s - 1e-9)));
  return steps;
}

int residuals_per_fix(const Track& t) { return 2 + (t.has_heading() ? 1 : 0) + (t.has_speed() ? 1 : 0); }

class SegmentCost : public ceres::CostFunction {
 public:
  SegmentCost(const ProblemData& d, int s) : d_(d), s_(s) {
    const Segment& seg = d.segments[std::size_t(s)];
    const int fixes = seg.last_fix - seg.first_fix + (seg.last ? 1 : 0);
    set_num_residuals(fixes * residuals_per_fix(*d.track) + (seg.last ? 0 : kNs));
    mutable_parameter_block_sizes()->push_back(kNs);
    for (int k = 0; k < seg.knots; ++k) mutable_parameter_block_sizes()->push_back(1);
    if (!seg.last) mutable_parameter_block_sizes()->push_back(kNs);
    for (int i = seg.first_fix; i <= seg.last_fix; ++i) times_.push_back(d.track->time_s[std::size_t(i)]);
    steps_ = rk4_steps(times_, d.max_step);
  }

  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const Segment& seg = d_.segments[std::size_t(s_)];
    const Track& t = *d_.track;
    StateVector<double> x0 = StateVector<double>::Zero();
    for (int i = 0; i < kNs; ++i) x0(i) = p[0][i];
    RudderKnots r;
    r.t0 = d_.t0 + seg.first_knot * d_.spacing;
    r.spacing = d_.spacing;
    for (int k = 0; k < seg.knots; ++k) r.angle_rad.push_back(p[1 + k][0]);
    const bool sens = jacobians != nullptr;
    // The propagation depends on the initial state and the knots only. Ceres asks for the
    // same point more than once: with bounds on the knots its trust-region step ends in a
    // projected line search that evaluates the Jacobian at the candidate, and then the
    // candidate's residuals and, once accepted, its Jacobian again; a solve may also end on
    // the point before its last trial, where the next solve starts. The last two
    // propagations are kept and reused when the point is the same to the bit (a Jacobian
    // pass also serves a residuals-only request), so each point is propagated once.
    std::vector<double> key(p[0], p[0] + kNs);
    for (int k = 0; k < seg.knots; ++k) key.push_back(p[1 + k][0]);
    SegmentPropagation prop;
    bool finite = false, hit = false;
    {
      std::lock_guard<std::mutex> lock(cache_mutex_);
      for (int e = 0; e < 2 && !hit; ++e) {
        const CacheEntry& c = cache_[(cache_next_ + 1 + e) % 2];  // the newest first
        if (c.valid && (c.with_sensitivity || !sens) && c.key == key) {
          prop = c.prop;
          finite = c.finite;
          hit = true;
        }
      }
    }
    if (!hit) {
      finite = propagate_segment(*d_.model, *d_.params, d_.rps, times_, d_.max_step, x0, r, 0, seg.knots, sens, prop);
      (sens ? d_.jacobian_evaluations : d_.evaluations) += 1;
      (sens ? d_.rhs_jet : d_.rhs) += 4 * steps_;
      std::lock_guard<std::mutex> lock(cache_mutex_);
      CacheEntry& c = cache_[cache_next_];
      cache_next_ = (cache_next_ + 1) % 2;
      c.key = key;
      c.prop = prop;
      c.finite = finite;
      c.with_sensitivity = sens;
      c.valid = true;
    }
    if (!finite) return false;
    const int n = kNs + seg.knots;
    const int rows = num_residuals();
    Eigen::MatrixXd jac;
    if (sens) jac = Eigen::MatrixXd::Zero(rows, n);
    int row = 0;
    const int fixes = seg.last_fix - seg.first_fix + (seg.last ? 1 : 0);
    for (int j = 0; j < fixes; ++j) {
      const std::size_t i = std::size_t(seg.first_fix + j);
      const StateVector<double>& x = prop.states[std::size_t(j)];
      const double e[2] = {(x(kX) - t.x_m[i]) / d_.sigma, (x(kY) - t.y_m[i]) / d_.sigma};
      Eigen::Matrix2d g;
      huber2(d_.huber, e, residuals + row, g);
      if (sens) {
        const Eigen::MatrixXd& S = prop.sensitivity[std::size_t(j)];
        jac.middleRows(row, 2) = (g / d_.sigma) * S.topRows(2);
      }
      row += 2;
      if (t.has_heading()) {
        double g1 = 1;
        residuals[row] = huber1(d_.huber, (x(kYaw) - t.heading_rad[i]) / d_.sigma_heading, g1);
        if (sens) jac.row(row) = (g1 / d_.sigma_heading) * prop.sensitivity[std::size_t(j)].row(kYaw);
        ++row;
      }
      if (t.has_speed()) {
        const double v = std::sqrt(x(kU) * x(kU) + x(kV) * x(kV) + 1e-12);
        double g1 = 1;
        residuals[row] = huber1(d_.huber, (v - t.speed_m_s[i]) / d_.sigma_speed, g1);
        if (sens) {
          const Eigen::MatrixXd& S = prop.sensitivity[std::size_t(j)];
          jac.row(row) = (g1 / d_.sigma_speed) * (x(kU) / v * S.row(kU) + x(kV) / v * S.row(kV));
        }
        ++row;
      }
    }
    if (!seg.last) {
      const StateVector<double>& xe = prop.states.back();
      for (int k = 0; k < kNs; ++k) residuals[row + k] = d_.continuity_weight(k) * (xe(k) - p[1 + seg.knots][k]);
      if (sens) jac.middleRows(row, kNs) = d_.continuity_weight.asDiagonal() * prop.sensitivity.back();
    }
    if (!sens) return true;
    // Scatter into Ceres' row-major blocks.
    if (jacobians[0])
      for (int a = 0; a < rows; ++a)
        for (int b = 0; b < kNs; ++b) jacobians[0][a * kNs + b] = jac(a, b);
    for (int k = 0; k < seg.knots; ++k)
      if (jacobians[1 + k])
        for (int a = 0; a < rows; ++a) jacobians[1 + k][a] = jac(a, kNs + k);
    if (!seg.last && jacobians[1 + seg.knots]) {
      double* jn = jacobians[1 + seg.knots];
      std::fill(jn, jn + rows * kNs, 0.0);
      for (int k = 0; k < kNs; ++k) jn[(row + k) * kNs + k] = -d_.continuity_weight(k);
    }
    return true;
  }

 private:
  const ProblemData& d_;
  int s_;
  std::vector<double> times_;
  long long steps_ = 0;
  struct CacheEntry {
    std::vector<double> key;  // the initial state and the knots
    SegmentPropagation prop;
    bool finite = false, with_sensitivity = false, valid = false;
  };
  mutable std::mutex cache_mutex_;
  mutable CacheEntry cache_[2];
  mutable int cache_next_ = 0;  // the entry the next propagation replaces (the older one)
};

struct SmoothnessCost {
  const double* weight;
  template <typename T>
  bool operator()(const T* a, const T* b, const T* c, T* r) const {
    r[0] = T(*weight) * (a[0] - T(2.0) * b[0] + c[0]);
    return true;
  }
};

// The total variation of the angle, Huber-smoothed: r^2 = w^2 H(d) for the knot step d, with
// H(d) = d^2 for |d| <= eps and 2 eps |d| - eps^2 beyond (an L1 penalty on the moves, so that
// holds stay flat and a move costs its size, whatever its shape). r scales with w, as the
// second differences do, so the discrepancy search's linearisation holds for both.
struct VariationCost {
  const double* weight;
  double eps;
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    const T d = b[0] - a[0];
    if (std::abs(value_of(d)) <= eps) {
      r[0] = T(*weight) * d;
    } else {
      const T m = sqrt(T(2.0 * eps) * (value_of(d) > 0 ? d : -d) - T(eps * eps));
      r[0] = T(*weight) * (value_of(d) > 0 ? m : -m);
    }
    return true;
  }
};

// The steering gear's rate limit as a one-sided penalty on each knot interval.
struct RateCost {
  double limit, weight;
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    const T d = b[0] - a[0];
    const double excess = std::abs(value_of(d)) - limit;
    if (excess <= 0.0) {
      r[0] = T(0.0);
    } else {
      r[0] = T(weight) * (value_of(d) > 0 ? d - T(limit) : -d - T(limit));
    }
    return true;
  }
};

// A steady start: the sway and yaw accelerations at the first fix, from the right-hand side
// at the first segment's initial state and the first knot's angle, are zero within sigma
// (InverseOptions::steady_start). Without it the first knots and the initial sway and yaw
// rate trade against each other: a rudder held from the start, with an initial state that
// hides its effect, fits a straight approach as well as the true amidships rudder does.
class SteadyStartCost : public ceres::SizedCostFunction<2, kNs, 1> {
 public:
  SteadyStartCost(const SimulationModel& m, const ModelParameters<double>& p, double rps, double sigma_v_dot,
                  double sigma_r_dot)
      : rhs_(m, p, rps), inv_{1.0 / sigma_v_dot, 1.0 / sigma_r_dot} {}
  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    StateVector<double> x = StateVector<double>::Zero();
    for (int i = 0; i < kNs; ++i) x(i) = p[0][i];
    const double delta = p[1][0];
    x(kRudder) = delta;
    std::lock_guard<std::mutex> lock(mutex_);
    const int rows[2] = {kV, kR};
    if (!jacobians) {
      const Vec12 f = rhs_.value(x, delta);
      for (int k = 0; k < 2; ++k) residuals[k] = f(rows[k]) * inv_[k];
    } else {
      Mat12 a;
      Vec12 b;
      const Vec12 f = rhs_.jacobian(x, delta, a, b);
      for (int k = 0; k < 2; ++k) {
        residuals[k] = f(rows[k]) * inv_[k];
        if (jacobians[0])
          for (int i = 0; i < kNs; ++i) jacobians[0][k * kNs + i] = a(rows[k], i) * inv_[k];
        if (jacobians[1]) jacobians[1][k] = b(rows[k]) * inv_[k];
      }
    }
    for (int k = 0; k < 2; ++k)
      if (!std::isfinite(residuals[k])) return false;
    return true;
  }

 private:
  mutable Rhs rhs_;
  double inv_[2];
  mutable std::mutex mutex_;
};

struct KnotPriorCost {
  double mean, inv_sigma;
  template <typename T>
  bool operator()(const T* a, T* r) const {
    r[0] = (a[0] - T(mean)) * T(inv_sigma);
    return true;
  }
};

struct PriorCost {
  Vec12 mean, inv_sigma;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    for (int i = 0; i < kNs; ++i) r[i] = (x[i] - T(mean(i))) * T(inv_sigma(i));
    return true;
  }
};

// A statistical stopping rule: a solve ends when its last three successful iterations together
// lowered chi^2 (twice Ceres' cost) by less than `chi2` (InverseOptions::stall_chi2, default
// 1). LM creeps in this problem's tail (gains of 0.01-0.5 in chi^2 per iteration over tens of
// iterations, with trust-region ratios of 0.1-0.9, docs/inverse.md): what is left is of the
// order of chi2, so the fit is within about one standard deviation of the optimum in the
// posterior metric, along the poorly determined directions the creep follows.
class StallCallback : public ceres::IterationCallback {
 public:
  explicit StallCallback(double chi2) : chi2_(chi2) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (chi2_ <= 0 || it.iteration == 0 || !it.step_is_successful) return ceres::SOLVER_CONTINUE;
    gains_[n_++ % 3] = 2.0 * it.cost_change;
    return n_ >= 3 && gains_[0] + gains_[1] + gains_[2] < chi2_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                                                 : ceres::SOLVER_CONTINUE;
  }
  void reset() { n_ = 0; }

 private:
  double chi2_;
  double gains_[3] = {0, 0, 0};
  int n_ = 0;
};

// The fit linearised at a solution, for the discrepancy principle's weight: the rows of the
// segments (fixes and continuity) and of the other terms (rate penalty, prior) as Gauss-Newton
// normal equations, the smoothness rows at the weight of that solution separately (they scale
// with the weight), and the position rows of the fixes used for the discrepancy.
struct LinearisedFit {
  Eigen::SparseMatrix<double> h_fixed, h_smooth;  // J^T J
  Eigen::VectorXd g_fixed, g_smooth;              // J^T r
  Eigen::SparseMatrix<double, Eigen::RowMajor> j_pos;
  Eigen::VectorXd r_pos;
  double weight = 0;  // of the smoothness rows above
  double chi2_fixed = 0, chi2_smooth = 0;  // |r|^2 of the two groups at the linearisation point
  int smooth_rank = 0;                     // rows of the smoothness prior (its rank)
};

Eigen::SparseMatrix<double, Eigen::RowMajor> to_eigen(const ceres::CRSMatrix& m) {
  Eigen::SparseMatrix<double, Eigen::RowMajor> out(m.num_rows, m.num_cols);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(m.values.size());
  for (int r = 0; r < m.num_rows; ++r)
    for (int k = m.rows[std::size_t(r)]; k < m.rows[std::size_t(r) + 1]; ++k)
      t.emplace_back(r, m.cols[std::size_t(k)], m.values[std::size_t(k)]);
  out.setFromTriplets(t.begin(), t.end());
  return out;
}

// The RMS per axis of the position residuals [in units of sigma] predicted after the
// linearised fit's Gauss-Newton step at smoothing weight w (bounds left out).
struct LinearisedPrediction {
  double rms = 0;
  bool ok = false;
};
// The linearised fit's Gauss-Newton normal equations at smoothing weight w, factorised
// (sparse LDL^T): H(w) = H_fixed + (w / w0)^2 H_smooth and g(w) likewise, bounds left out.
// What predict(), log_evidence() and the band's bias probe share.
struct NormalEquations {
  double c2 = 0;  // (w / w0)^2
  Eigen::VectorXd g;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool ok = false;
  NormalEquations(const LinearisedFit& f, double w) : c2((w / f.weight) * (w / f.weight)) {
    Eigen::SparseMatrix<double> h = f.h_fixed + c2 * f.h_smooth;
    // A whisper of Levenberg damping keeps the factorisation defined where a direction is flat.
    for (int i = 0; i < h.rows(); ++i) h.coeffRef(i, i) += 1e-9 * (1.0 + h.coeff(i, i));
    ldlt.compute(h);
    g = f.g_fixed + c2 * f.g_smooth;
    ok = ldlt.info() == Eigen::Success;
  }
  // H^-1 g (the step is its negative); empty where it cannot be formed.
  std::optional<Eigen::VectorXd> solve_g() const {
    if (!ok) return std::nullopt;
    Eigen::VectorXd x = ldlt.solve(g);
    if (ldlt.info() != Eigen::Success || !x.allFinite()) return std::nullopt;
    return x;
  }
};

LinearisedPrediction predict(const LinearisedFit& f, double w) {
  LinearisedPrediction out;
  const std::optional<Eigen::VectorXd> hg = NormalEquations(f, w).solve_g();
  if (!hg) return out;
  const Eigen::VectorXd r = f.r_pos - f.j_pos * *hg;
  out.rms = r.size() > 0 ? std::sqrt(r.squaredNorm() / double(r.size())) : 0.0;
  out.ok = true;
  return out;
}

// The smoothing-bias probe: the band's bias term is the linearised fit at this fraction of the
// smoothing weight minus the fit (docs/inverse.md, The band).
constexpr double kBiasProbe = 0.25;

// The log marginal likelihood of the smoothing weight w (the evidence; Laplace's
// approximation about the linearised fit's Gauss-Newton optimum at w, up to a constant):
// log p(data | w) = -chi2_min(w) / 2 - log det H(w) / 2 + rank(D) log w, with H(w) = J^T J of
// the data and the other priors plus w^2 D^T D. The smoothness prior on the knots is
// N(0, (w^2 D^T D)^-1) on the range of D^T (improper along its null space: a constant
// angle and a constant rate, whatever w), whence its normalisation w^rank.
std::optional<double> log_evidence(const LinearisedFit& f, double w) {
  const NormalEquations ne(f, w);
  const std::optional<Eigen::VectorXd> hg = ne.solve_g();
  if (!hg) return std::nullopt;
  const double chi2 = f.chi2_fixed + ne.c2 * f.chi2_smooth - ne.g.dot(*hg);
  const Eigen::VectorXd dd = ne.ldlt.vectorD();
  double logdet = 0;
  for (int i = 0; i < dd.size(); ++i) {
    if (!(dd(i) > 0)) return std::nullopt;
    logdet += std::log(dd(i));
  }
  return -0.5 * chi2 - 0.5 * logdet + f.smooth_rank * std::log(w);
}

// ---- Local polynomial fits for the quasi-steady method.

struct QuasiSteadyTrack {
  std::vector<double> x, y, heading, speed, yaw_rate, yaw_accel;
};

QuasiSteadyTrack smooth_track(const Track& track, const std::vector<double>& xs,
                              const std::vector<double>& ys, double window) {
  const std::size_t n = track.size();
  QuasiSteadyTrack q;
  std::vector<double> theta(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d fx = local_fit(track.time_s, xs, i, window);
    const Eigen::Vector3d fy = local_fit(track.time_s, ys, i, window);
    q.x.push_back(fx(0));
    q.y.push_back(fy(0));
    q.speed.push_back(track.has_speed() ? track.speed_m_s[i] : std::hypot(fx(1), fy(1)));
    double th = track.has_heading() ? track.heading_rad[i] : std::atan2(fy(1), fx(1));  // [23]
    if (i > 0) th += 2 * kPi * std::round((theta[i - 1] - th) / (2 * kPi));
    theta[i] = th;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d f = local_fit(track.time_s, theta, i, window);
    q.heading.push_back(f(0));
    q.yaw_rate.push_back(f(1));
    q.yaw_accel.push_back(f(2));
  }
  return q;
}

// [24] generalised: the rudder angle at which the yaw equation [19] gives the track's yaw
// acceleration, with theta3 = theta* (drift neglected) and the ship's own force models.
double quasi_steady_angle(Rhs& rhs, double speed, double heading, double yaw_rate, double yaw_accel,
                          double max_angle, bool& saturated) {
  StateVector<double> x = rest_state(rhs.model, std::max(speed, 1e-3), heading);
  x(kR) = yaw_rate;
  auto g = [&](double d) { return rhs.value(x, d)(kR) - yaw_accel; };
  double lo = -max_angle, hi = max_angle, glo = g(lo), ghi = g(hi);
  saturated = false;
  if (!(glo * ghi < 0.0)) {
    saturated = true;
    return std::abs(glo) < std::abs(ghi) ? lo : hi;
  }
  for (int it = 0; it < 60 && hi - lo > 1e-7; ++it) {
    double m = (lo * ghi - hi * glo) / (ghi - glo);
    if (!(m > lo && m < hi) || it % 3 == 2) m = 0.5 * (lo + hi);
    const double gm = g(m);
    if (gm == 0.0) return m;
    if ((gm < 0) == (glo < 0)) {
      lo = m, glo = gm;
    } else {
      hi = m, ghi = gm;
    }
  }
  return 0.5 * (lo + hi);
}

std::vector<double> quasi_steady_history(Rhs& rhs, const Track& track, const QuasiSteadyTrack& q,
                                         double max_angle, std::vector<bool>* saturated) {
  std::vector<double> out(track.size());
  if (saturated) saturated->assign(track.size(), false);
  for (std::size_t i = 0; i < track.size(); ++i) {
    bool sat = false;
    out[i] = quasi_steady_angle(rhs, q.speed[i], q.heading[i], q.yaw_rate[i], q.yaw_accel[i], max_angle, sat);
    if (saturated) (*saturated)[i] = sat;
  }
  return out;
}

// Rate-limits a knot sequence in place (forward then backward pass) after clamping.
void enforce_limits(std::vector<double>& a, double max_angle, double max_step) {
  for (double& v : a) v = std::clamp(v, -max_angle, max_angle);
  if (!(max_step > 0)) return;
  for (std::size_t k = 1; k < a.size(); ++k) a[k] = std::clamp(a[k], a[k - 1] - max_step, a[k - 1] + max_step);
  for (std::size_t k = a.size() - 1; k-- > 0;) a[k] = std::clamp(a[k], a[k + 1] - max_step, a[k + 1] + max_step);
}

std::vector<ActiveLimit> find_active_limits(const RudderKnots& r, double max_angle, double max_rate) {
  std::vector<ActiveLimit> out;
  const auto& a = r.angle_rad;
  auto add = [&](const std::string& kind, double t0, double t1, double v) {
    if (!out.empty() && out.back().kind == kind && t0 <= out.back().end_s + 1e-9) {
      out.back().end_s = t1;
      if (std::abs(v) > std::abs(out.back().value)) out.back().value = v;
      return;
    }
    out.push_back({kind, t0, t1, v});
  };
  const double angle_tol = 0.05 * kDeg;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::abs(a[k]) >= max_angle - angle_tol) {
      const double t = r.t0 + double(k) * r.spacing;
      add("max_angle", t, t, a[k]);
    }
  std::vector<ActiveLimit> rate;
  if (max_rate > 0)
    for (std::size_t k = 0; k + 1 < a.size(); ++k) {
      const double rt = (a[k + 1] - a[k]) / r.spacing;
      if (std::abs(rt) >= 0.97 * max_rate) {
        const double t = r.t0 + double(k) * r.spacing;
        if (!rate.empty() && t <= rate.back().end_s + 1e-9 && (rate.back().value > 0) == (rt > 0)) {
          rate.back().end_s = t + r.spacing;
        } else {
          rate.push_back({"max_rate", t, t + r.spacing, rt});
        }
      }
    }
  out.insert(out.end(), rate.begin(), rate.end());
  return out;
}

std::string fmt(double v) { return format_number(v); }

int threads_of(const InverseOptions& o) {
  return o.num_threads > 0 ? o.num_threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

struct Setup {
  double rps = 0;
  bool rps_solved = false;
  double sigma = 0;
  bool sigma_estimated = false;
  double spacing = 0, segment = 0, step = 0, yaw_tc = 0, fast_tc = 0, unstable_rate = 0;
  double max_angle = 0, max_rate = 0;
  double dt_median = 0;
};

Setup make_setup(const SimulationModel& model, const ModelParameters<double>& params, const Track& track,
                 const InverseOptions& o) {
  check_track(track);
  Setup s;
  if (model.ship.rudders.empty())
    throw InputError(model.ship.source_file, "/rudders", "a ship with a rudder to invert for", "none");
  if (!(o.approach_speed_m_s > 0.0 && std::isfinite(o.approach_speed_m_s)))
    throw InputError("command line", "--speed-m-s", "a positive approach speed", fmt(o.approach_speed_m_s));
  if (!(o.stall_chi2 >= 0.0 && std::isfinite(o.stall_chi2)))
    throw InputError("inverse options", "stall_chi2", "a chi-square gain >= 0 (0 turns the rule off)",
                     fmt(o.stall_chi2));
  if (o.num_threads < 0)
    throw InputError("inverse options", "num_threads", "0 (all cores) or a positive count",
                     std::to_string(o.num_threads));
  if (!(o.function_tolerance > 0.0 && o.function_tolerance < 1.0))
    throw InputError("inverse options", "function_tolerance", "a relative tolerance in (0, 1)",
                     fmt(o.function_tolerance));
  const Rudder& gear = model.ship.rudders.front();
  s.max_angle = gear.max_angle_rad > 0 ? gear.max_angle_rad : 35 * kDeg;
  s.max_rate = gear.max_rate_rad_s;
  if (o.propeller_rps) {
    s.rps = *o.propeller_rps;
  } else if (!model.ship.propellers.empty()) {
    s.rps = self_propulsion_rps(model, params, o.approach_speed_m_s);
    s.rps_solved = true;
  }
  std::vector<double> dts;
  for (std::size_t i = 1; i < track.size(); ++i) dts.push_back(track.time_s[i] - track.time_s[i - 1]);
  s.dt_median = median_of(dts);
  if (o.noise_m) {
    if (!(*o.noise_m > 0.0 && std::isfinite(*o.noise_m)))
      throw InputError("command line", "--noise-m", "a positive position noise [m]", fmt(*o.noise_m));
    s.sigma = *o.noise_m;
  } else {
    s.sigma = estimate_position_noise(track);
    s.sigma_estimated = true;
    // A noise-free track (a planned path) still needs a scale: 1 mm per m of ship length.
    s.sigma = std::max(s.sigma, 1e-3 * model.ship.particulars.length_pp_m);
  }
  // Speed consistency: the chord speed over the first tenth of the track (at least five
  // fixes) against the approach speed, and no stretch faster than 1.5 times it.
  const std::size_t n = track.size();
  std::size_t k = std::max<std::size_t>(5, n / 10);
  k = std::min(k, n - 1);
  const double chord = std::hypot(track.x_m[k] - track.x_m[0], track.y_m[k] - track.y_m[0]) /
                       (track.time_s[k] - track.time_s[0]);
  const double v = o.approach_speed_m_s;
  const double slack = 4 * s.sigma / (track.time_s[k] - track.time_s[0]);
  if (std::abs(chord - v) > 0.3 * v + slack)
    throw InputError(track.source, "fixes 1 to " + std::to_string(k + 1),
                     "a ground speed within 30 % of the approach speed " + fmt(v) +
                         " m/s at the start of the track",
                     fmt(chord) + " m/s (check the units of x_m, y_m and time_s, and the speed flag)");
  const std::size_t w = std::max<std::size_t>(5, n / 20);
  for (std::size_t i = 0; i + w < n; i += std::max<std::size_t>(1, w / 2)) {
    const double c = std::hypot(track.x_m[i + w] - track.x_m[i], track.y_m[i + w] - track.y_m[i]) /
                     (track.time_s[i + w] - track.time_s[i]);
    const double sl = 4 * s.sigma / (track.time_s[i + w] - track.time_s[i]);
    if (c > 1.5 * v + sl)
      throw InputError(track.source,
                       "fixes " + std::to_string(i + 1) + " to " + std::to_string(i + w + 1),
                       "a ground speed at most 1.5 times the approach speed " + fmt(v) + " m/s",
                       fmt(c) + " m/s");
  }
  const LinearisedScales ls = linearised_scales(model, params, v, s.rps);
  s.yaw_tc = ls.yaw_time_constant_s;
  s.unstable_rate = ls.unstable_rate_1_s;
  s.fast_tc = ls.fast_time_constant_s;
  if (o.time_step_s) {
    if (!(*o.time_step_s > 0)) throw InputError("command line", "--time-step-s", "a positive step", fmt(*o.time_step_s));
    s.step = *o.time_step_s;
  } else {
    // RK4 with h |lambda|max <= 1: the fastest mode's amplitude per step is within 0.7 % of
    // exp(lambda h) for the 30 %-damped heave-pitch mode that sets it on the 5514 and the
    // KVLCC2 (a horizontal track barely excites it), 1.9 % at worst (a real root); the
    // sway-yaw modes to 1e-6.
    s.step = std::min(s.dt_median, 1.0 / std::max(ls.fastest_rate_1_s, 1e-6));
  }
  if (o.knot_spacing_s) {
    if (!(*o.knot_spacing_s > 0))
      throw InputError("command line", "--knot-spacing-s", "a positive spacing", fmt(*o.knot_spacing_s));
    s.spacing = *o.knot_spacing_s;
  } else {
    // Twice the data interval at least (each knot sees several fixes), and no finer than a
    // quarter of the faster sway-yaw time constant (the track cannot resolve faster motion).
    s.spacing = std::max(2.0 * s.dt_median, 0.25 * s.fast_tc);
  }
  const double duration = track.time_s.back() - track.time_s.front();
  if (duration < 3 * s.spacing)
    throw InputError(track.source, "", "a track at least three knot spacings long (" + fmt(3 * s.spacing) + " s)",
                     fmt(duration) + " s");
  if (o.segment_s) {
    if (!(*o.segment_s > 0)) throw InputError("command line", "--segment-s", "a positive length", fmt(*o.segment_s));
    s.segment = *o.segment_s;
  } else {
    s.segment = 10.0 * s.spacing;
  }
  return s;
}

// A restart of the re-simulation: from this fix on, the track is propagated from this state.
struct Restart {
  int fix = 0;
  StateVector<double> state;
};

// The model's track at the fixes under the rudder history r, propagated from each restart to
// the next one (one restart: a single shooting over the whole track).
bool resimulate(const SimulationModel& model, const ModelParameters<double>& params, const Track& track,
                const Setup& s, const std::vector<Restart>& restarts, const RudderKnots& r,
                std::vector<StateVector<double>>& states) {
  const std::size_t n = track.size();
  states.assign(n, StateVector<double>::Zero());
  for (std::size_t g = 0; g < restarts.size(); ++g) {
    const std::size_t a = std::size_t(restarts[g].fix);
    const std::size_t b = g + 1 < restarts.size() ? std::size_t(restarts[g + 1].fix) : n - 1;
    std::vector<double> times(track.time_s.begin() + long(a), track.time_s.begin() + long(b) + 1);
    SegmentPropagation prop;
    if (!propagate_segment(model, params, s.rps, times, s.step, restarts[g].state, r, 0, int(r.angle_rad.size()),
                           false, prop))
      return false;
    const std::size_t last = g + 1 < restarts.size() ? b : b + 1;  // the next restart owns fix b
    for (std::size_t i = a; i < last; ++i) states[i] = prop.states[i - a];
  }
  return true;
}

// RMS 2-D miss of the states against the fixes, over the fixes not flagged as outliers.
double rms_without(const Track& track, const std::vector<StateVector<double>>& states, const std::vector<bool>& outlier) {
  double sum = 0;
  int in = 0;
  for (std::size_t i = 0; i < track.size(); ++i) {
    if (outlier[i]) continue;
    const double ex = states[i](kX) - track.x_m[i], ey = states[i](kY) - track.y_m[i];
    sum += ex * ex + ey * ey, ++in;
  }
  return in > 0 ? std::sqrt(sum / in) : 0.0;
}

// Fills the re-simulated track, the residuals and the outliers from the restarts. Returns the
// RMS 2-D miss over the fixes that are not outliers (infinity if the propagation diverged).
double fill_resimulation(const SimulationModel& model, const ModelParameters<double>& params, const Track& track,
                         const Setup& s, const std::vector<Restart>& restarts, const RudderKnots& r,
                         InverseResult& out) {
  std::vector<StateVector<double>> states;
  const bool ok = resimulate(model, params, track, s, restarts, r, states);
  const std::size_t n = track.size();
  out.sim_x_m.assign(n, 0.0);
  out.sim_y_m = out.sim_heading_rad = out.sim_u_m_s = out.sim_v_m_s = out.sim_r_rad_s = out.sim_roll_rad =
      out.sim_rudder_rad = out.residual_x_m = out.residual_y_m = out.sim_x_m;
  out.outlier.assign(n, false);
  if (!ok) {
    out.warnings.push_back("the re-simulation under the fitted rudder history diverged; the track files hold "
                           "the given fixes and zero residuals are not a fit");
    out.status = "poor_fit";
    for (std::size_t i = 0; i < n; ++i) out.sim_x_m[i] = track.x_m[i], out.sim_y_m[i] = track.y_m[i];
    out.rms_track_error_m = out.rms_all_fixes_m = out.max_track_error_m = 0;
    return std::numeric_limits<double>::infinity();
  }
  double sum = 0, sum_all = 0;
  int in = 0;
  out.max_track_error_m = 0;
  out.outliers = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const StateVector<double>& x = states[i];
    out.sim_x_m[i] = x(kX), out.sim_y_m[i] = x(kY), out.sim_heading_rad[i] = x(kYaw);
    out.sim_u_m_s[i] = x(kU), out.sim_v_m_s[i] = x(kV), out.sim_r_rad_s[i] = x(kR), out.sim_roll_rad[i] = x(kRoll);
    out.sim_rudder_rad[i] = r.at(track.time_s[i]);
    out.residual_x_m[i] = x(kX) - track.x_m[i];
    out.residual_y_m[i] = x(kY) - track.y_m[i];
    const double e2 = out.residual_x_m[i] * out.residual_x_m[i] + out.residual_y_m[i] * out.residual_y_m[i];
    sum_all += e2;
    out.max_track_error_m = std::max(out.max_track_error_m, std::sqrt(e2));
    if (std::sqrt(e2) > 5 * s.sigma) {
      out.outlier[i] = true;
      ++out.outliers;
    } else {
      sum += e2;
      ++in;
    }
  }
  // Outliers are left out of the headline figure, unless they are most of the track (then the
  // track is not followed, and leaving them out would hide it).
  out.rms_track_error_m = 2 * in >= int(n) ? std::sqrt(sum / in) : std::sqrt(sum_all / double(n));
  out.rms_all_fixes_m = std::sqrt(sum_all / double(n));
  return in > 0 ? std::sqrt(sum / in) : 0.0;
}

void judge_fit(const Setup& s, InverseResult& out) {
  // RMS of a 2-D error with sigma per axis is sigma sqrt(2) for a fit at the noise level.
  const double expected = s.sigma * std::sqrt(2.0);
  if (out.status.empty() && out.rms_track_error_m > 2.0 * expected) {
    out.status = "poor_fit";
    std::string why = "the re-simulated track departs from the given one by " + fmt(out.rms_track_error_m) +
                      " m RMS, " + fmt(out.rms_track_error_m / expected) + " times the noise";
    bool at_limit = false;
    for (const auto& l : out.active_limits) at_limit = at_limit || l.kind == "max_angle" || l.kind == "max_rate";
    why += at_limit ? ", with the steering gear at its limits: the ship cannot follow this track within them"
                    : ": the model does not follow this track (model error, or more noise than stated)";
    out.warnings.push_back(why);
  }
  if (out.outliers > int(out.sim_x_m.size() / 10))
    out.warnings.push_back(std::to_string(out.outliers) + " fixes lie more than 5 sigma from the re-simulated track");
}

}  // namespace

double RudderKnots::at(double t, int* k_out, double* w_out) const {
  const int last = int(angle_rad.size()) - 1;
  if (last <= 0) {
    if (k_out) *k_out = 0;
    if (w_out) *w_out = 0;
    return angle_rad.empty() ? 0.0 : angle_rad[0];
  }
  const double s = (t - t0) / spacing;
  int k = int(std::floor(s));
  k = std::clamp(k, 0, last - 1);
  const double w = std::clamp(s - double(k), 0.0, 1.0);
  if (k_out) *k_out = k;
  if (w_out) *w_out = w;
  return (1 - w) * angle_rad[std::size_t(k)] + w * angle_rad[std::size_t(k) + 1];
}

LinearisedScales linearised_scales(const SimulationModel& model, const ModelParameters<double>& params,
                                   double speed_m_s, double propeller_rps) {
  Rhs rhs(model, params, propeller_rps);
  const StateVector<double> x = rest_state(model, speed_m_s, 0.0);
  Mat12 a;
  Vec12 b;
  rhs.jacobian(x, 0.0, a, b);
  LinearisedScales out;
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Mat12>(a, false).eigenvalues();
  for (int i = 0; i < ev.size(); ++i) out.fastest_rate_1_s = std::max(out.fastest_rate_1_s, std::abs(ev(i)));
  // A root right of zero: the ship is unstable at this condition. x, y and the heading feed
  // back into nothing, so the matrix is block-triangular and the other nine states' block
  // holds exactly the non-zero roots (the three zeros, a Jordan block in (y, heading), would
  // split by round-off into a spurious pair).
  {
    const int keep[9] = {kZ, kRoll, kPitch, kU, kV, kW, kP, kQ, kR};
    Eigen::Matrix<double, 9, 9> a9;
    for (int i = 0; i < 9; ++i)
      for (int j = 0; j < 9; ++j) a9(i, j) = a(keep[i], keep[j]);
    const Eigen::VectorXcd e9 = Eigen::EigenSolver<Eigen::Matrix<double, 9, 9>>(a9, false).eigenvalues();
    for (int i = 0; i < e9.size(); ++i) out.unstable_rate_1_s = std::max(out.unstable_rate_1_s, e9(i).real());
  }
  Eigen::Matrix2d sy;
  sy << a(kV, kV), a(kV, kR), a(kR, kV), a(kR, kR);
  const Eigen::Vector2cd e2 = Eigen::EigenSolver<Eigen::Matrix2d>(sy, false).eigenvalues();
  // The slower of the two sway-yaw time constants; a course-unstable ship (a root near or
  // right of zero) gets the faster one's ten times, and a ship without sway-yaw damping L/V.
  const double r1 = std::abs(e2(0).real()), r2 = std::abs(e2(1).real());
  const double slow = std::min(r1, r2), fast = std::max(r1, r2);
  const double lv = model.ship.particulars.length_pp_m / speed_m_s;
  if (fast <= 1e-9) {
    out.yaw_time_constant_s = out.fast_time_constant_s = lv;
  } else {
    out.fast_time_constant_s = 1.0 / fast;
    out.yaw_time_constant_s = std::min(1.0 / std::max(slow, 1e-12), 10.0 / fast);
  }
  return out;
}

bool propagate_segment(const SimulationModel& model, const ModelParameters<double>& params,
                       double propeller_rps, const std::vector<double>& fix_times, double max_step_s,
                       const StateVector<double>& x0, const RudderKnots& rudder, int first_knot, int knots,
                       bool with_sensitivity, SegmentPropagation& out) {
  Rhs rhs(model, params, propeller_rps);
  const int n = kNs + knots;
  out.states.assign(fix_times.size(), StateVector<double>::Zero());
  out.sensitivity.clear();
  StateVector<double> x = x0;
  x(kRudder) = rudder.at(fix_times.front());
  Eigen::MatrixXd S;
  if (with_sensitivity) {
    S = Eigen::MatrixXd::Zero(kNs, n);
    S.leftCols(kNs).setIdentity();
    out.sensitivity.assign(fix_times.size(), Eigen::MatrixXd());
    out.sensitivity[0] = S;
  }
  out.states[0] = x;
  Mat12 a;
  Vec12 b;
  Eigen::MatrixXd K[4];
  Vec12 kv[4];
  auto stage = [&](double t, const StateVector<double>& xs, const Eigen::MatrixXd* Ss, int i) {
    int k = 0;
    double w = 0;
    const double delta = rudder.at(t, &k, &w);
    if (!with_sensitivity) {
      kv[i] = rhs.value(xs, delta);
      return;
    }
    kv[i] = rhs.jacobian(xs, delta, a, b);
    K[i].noalias() = a * (*Ss);
    const int local = k - first_knot;
    if (local < 0 || local + 1 >= knots)
      throw std::logic_error("propagate_segment: a rudder interval outside the segment's knots");
    K[i].col(kNs + local) += (1 - w) * b;
    K[i].col(kNs + local + 1) += w * b;
  };
  for (std::size_t j = 1; j < fix_times.size(); ++j) {
    const double ta = fix_times[j - 1], tb = fix_times[j];
    const int steps = std::max(1, int(std::ceil((tb - ta) / max_step_s - 1e-9)));
    const double h = (tb - ta) / steps;
    for (int st = 0; st < steps; ++st) {
      const double t = ta + st * h;
      StateVector<double> xs = x;
      Eigen::MatrixXd Ss;
      stage(t, x, &S, 0);
      xs.head<kNs>() = x.head<kNs>() + 0.5 * h * kv[0];
      if (with_sensitivity) Ss = S + (0.5 * h) * K[0];
      stage(t + 0.5 * h, xs, &Ss, 1);
      xs.head<kNs>() = x.head<kNs>() + 0.5 * h * kv[1];
      if (with_sensitivity) Ss = S + (0.5 * h) * K[1];
      stage(t + 0.5 * h, xs, &Ss, 2);
      xs.head<kNs>() = x.head<kNs>() + h * kv[2];
      if (with_sensitivity) Ss = S + h * K[2];
      stage(t + h, xs, &Ss, 3);
      x.head<kNs>() += (h / 6.0) * (kv[0] + 2.0 * kv[1] + 2.0 * kv[2] + kv[3]);
      if (with_sensitivity) S += (h / 6.0) * (K[0] + 2.0 * K[1] + 2.0 * K[2] + K[3]);
      if (!x.allFinite()) return false;
    }
    x(kRudder) = rudder.at(tb);
    out.states[j] = x;
    if (with_sensitivity) {
      if (!S.allFinite()) return false;
      out.sensitivity[j] = S;
    }
  }
  return true;
}

InverseResult invert_track(const SimulationModel& model, const ModelParameters<double>& params, const Track& track,
                           const InverseOptions& o) {
  const Setup s = make_setup(model, params, track, o);
  InverseResult out;
  out.method = o.method == InverseOptions::Method::kLeastSquares ? "least-squares" : "quasi-steady";
  out.propeller_rps = s.rps;
  out.propeller_rps_solved = s.rps_solved;
  out.noise_m = s.sigma;
  out.noise_estimated = s.sigma_estimated;
  out.knot_spacing_s = s.spacing;
  out.time_step_s = s.step;
  out.yaw_time_constant_s = s.yaw_tc;
  const std::size_t n = track.size();
  const double t0 = track.time_s.front(), t_end = track.time_s.back();

  RudderKnots knots;
  knots.t0 = t0;
  // Knots from the first fix to the last, the spacing shrunk to fit a whole number.
  const int nk = int(std::ceil((t_end - t0) / s.spacing - 1e-9)) + 1;
  knots.spacing = (t_end - t0) / double(nk - 1);
  out.knot_spacing_s = knots.spacing;
  const double spacing = knots.spacing;

  // The quasi-steady shortcut: method of its own and the initial guess.
  Rhs rhs(model, params, s.rps);
  const double window = std::max({3.0 * s.dt_median, 0.5 * spacing, 2.0 * s.fast_tc});
  const QuasiSteadyTrack q = smooth_track(track, track.x_m, track.y_m, window);
  std::vector<bool> qs_saturated;
  const std::vector<double> qs = quasi_steady_history(rhs, track, q, s.max_angle, &qs_saturated);
  knots.angle_rad.resize(std::size_t(nk));
  for (int k = 0; k < nk; ++k) knots.angle_rad[std::size_t(k)] = interpolate_held(track.time_s, qs, t0 + k * spacing);
  enforce_limits(knots.angle_rad, s.max_angle, s.max_rate * spacing);

  auto state_from_track = [&](std::size_t i) {
    StateVector<double> x = rest_state(model, q.speed[i], q.heading[i]);
    x(kX) = q.x[i];
    x(kY) = q.y[i];
    x(kR) = q.yaw_rate[i];
    return x;
  };

  if (o.method == InverseOptions::Method::kQuasiSteady) {
    out.segment_s = 0;
    out.segments = 0;
    out.smoothing_choice = "none (local cubic fits over +-" + fmt(window) + " s)";
    out.converged = false;  // no iterative solve: nothing to converge
    out.stopping = "closed_form";
    out.termination = "closed form at each fix";
    // Band: a parametric bootstrap, the fits repeated on the smoothed track plus noise.
    std::mt19937 gen(12345);
    std::normal_distribution<double> noise(0.0, s.sigma);
    constexpr int kReplicates = 30;
    std::vector<double> sum(std::size_t(nk), 0.0), sum2(std::size_t(nk), 0.0);
    for (int rep = 0; rep < kReplicates; ++rep) {
      std::vector<double> xs(n), ys(n);
      for (std::size_t i = 0; i < n; ++i) xs[i] = q.x[i] + noise(gen), ys[i] = q.y[i] + noise(gen);
      const QuasiSteadyTrack qr = smooth_track(track, xs, ys, window);
      const std::vector<double> d = quasi_steady_history(rhs, track, qr, s.max_angle, nullptr);
      for (int k = 0; k < nk; ++k) {
        const double v = interpolate_held(track.time_s, d, t0 + k * spacing);
        sum[std::size_t(k)] += v, sum2[std::size_t(k)] += v * v;
      }
    }
    out.covariance_ok = true;
    out.well_determined = true;
    for (int k = 0; k < nk; ++k) {
      const double m = sum[std::size_t(k)] / kReplicates;
      const double var = std::max(0.0, sum2[std::size_t(k)] / kReplicates - m * m);
      out.rudder_sigma_rad.push_back(std::sqrt(var));
    }
    // The quasi-steady answer is not rate-limited by construction; report, do not alter,
    // except for the bound that the solve already respects.
    for (int k = 0; k < nk; ++k)
      knots.angle_rad[std::size_t(k)] =
          std::clamp(interpolate_held(track.time_s, qs, t0 + k * spacing), -s.max_angle, s.max_angle);
    // One shooting is this method's re-simulation itself.
    out.rms_single_shooting_m = fill_resimulation(model, params, track, s, {Restart{0, state_from_track(0)}}, knots, out);
  } else {
    // ---- Least squares with multiple shooting.
    ProblemData d;
    d.model = &model;
    d.params = &params;
    d.track = &track;
    d.rps = s.rps;
    d.max_step = s.step;
    d.sigma = s.sigma;
    d.sigma_heading = o.heading_noise_rad;
    d.sigma_speed = o.speed_noise_m_s;
    d.huber = o.huber_threshold;
    d.t0 = t0;
    d.spacing = spacing;
    const double lpp = model.ship.particulars.length_pp_m, v = o.approach_speed_m_s;
    const double draft = std::max(model.ship.particulars.draft_m, 1e-3);
    {
      Vec12 eps;
      eps << 5e-2 * s.sigma, 5e-2 * s.sigma, 1e-3 * draft, 1e-4, 1e-4, 1e-4, 1e-3 * v, 1e-3 * v, 1e-3 * v,
          1e-3 * v / lpp, 1e-3 * v / lpp, 1e-3 * v / lpp;
      d.continuity_weight = eps.cwiseInverse();
    }
    // Segments: boundaries at fixes, about segment_s long.
    int a = 0;
    while (a < int(n) - 1) {
      int b = a + 1;
      while (b < int(n) - 1 && track.time_s[std::size_t(b)] - track.time_s[std::size_t(a)] < s.segment) ++b;
      // Avoid a last sliver shorter than a third of a segment.
      if (b < int(n) - 1 && track.time_s.back() - track.time_s[std::size_t(b)] < s.segment / 3) b = int(n) - 1;
      Segment seg;
      seg.first_fix = a;
      seg.last_fix = b;
      seg.last = b == int(n) - 1;
      int k0 = 0, k1 = 0;
      double w = 0;
      knots.at(track.time_s[std::size_t(a)], &k0, &w);
      knots.at(track.time_s[std::size_t(b)], &k1, &w);
      seg.first_knot = k0;
      seg.knots = std::min(k1 + 2, nk) - k0;
      d.segments.push_back(seg);
      a = b;
    }
    out.segments = int(d.segments.size());
    out.segment_s = s.segment;

    std::vector<Vec12> states(d.segments.size());
    for (std::size_t g = 0; g < d.segments.size(); ++g)
      states[g] = state_from_track(std::size_t(d.segments[g].first_fix)).head<kNs>();
    // A given first angle is also the first knot's initial guess.
    if (o.initial_rudder_rad) knots.angle_rad[0] = std::clamp(*o.initial_rudder_rad, -s.max_angle, s.max_angle);
    if (o.steady_start) {
      // Start the first state where the steady-start prior wants it: v and r that make the sway
      // and yaw accelerations zero under the first knot's angle (Newton on the 2 x 2 block, a
      // few steps; kept only if it converges to a modest state).
      Rhs at(model, params, s.rps);
      StateVector<double> x = StateVector<double>::Zero();
      x.head<kNs>() = states[0];
      const double delta0 = knots.angle_rad[0];
      x(kRudder) = delta0;
      Mat12 a;
      Vec12 b;
      bool ok = true;
      for (int it = 0; it < 8 && ok; ++it) {
        const Vec12 f = at.jacobian(x, delta0, a, b);
        Eigen::Matrix2d j;
        j << a(kV, kV), a(kV, kR), a(kR, kV), a(kR, kR);
        const Eigen::Vector2d step = j.fullPivLu().solve(Eigen::Vector2d(-f(kV), -f(kR)));
        if (!step.allFinite()) ok = false;
        else x(kV) += step(0), x(kR) += step(1);
      }
      const double v0 = o.approach_speed_m_s, l0 = model.ship.particulars.length_pp_m;
      if (ok && std::abs(x(kV)) < 0.3 * v0 && std::abs(x(kR)) < 2.0 * v0 / l0) states[0] = x.head<kNs>();
    }

    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    std::vector<ceres::ResidualBlockId> seg_ids, smooth_ids, other_ids;
    double weight = o.smoothing_weight.value_or(100.0);
    for (std::size_t g = 0; g < d.segments.size(); ++g) {
      const Segment& seg = d.segments[g];
      std::vector<double*> blocks{states[g].data()};
      for (int k = 0; k < seg.knots; ++k) blocks.push_back(&knots.angle_rad[std::size_t(seg.first_knot + k)]);
      if (!seg.last) blocks.push_back(states[g + 1].data());
      seg_ids.push_back(problem.AddResidualBlock(new SegmentCost(d, int(g)), nullptr, blocks));
    }
    if (o.rudder_prior == InverseOptions::RudderPrior::kSmooth) {
      for (int k = 1; k + 1 < nk; ++k)
        smooth_ids.push_back(problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<SmoothnessCost, 1, 1, 1, 1>(new SmoothnessCost{&weight}), nullptr,
            &knots.angle_rad[std::size_t(k - 1)], &knots.angle_rad[std::size_t(k)], &knots.angle_rad[std::size_t(k + 1)]));
    } else {
      for (int k = 0; k + 1 < nk; ++k)
        smooth_ids.push_back(problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<VariationCost, 1, 1, 1>(new VariationCost{&weight, kVariationEps}), nullptr,
            &knots.angle_rad[std::size_t(k)], &knots.angle_rad[std::size_t(k + 1)]));
    }
    if (s.max_rate > 0) {
      const double step_limit = s.max_rate * spacing;
      for (int k = 0; k + 1 < nk; ++k)
        other_ids.push_back(problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<RateCost, 1, 1, 1>(new RateCost{step_limit, 1.0 / (2e-2 * step_limit)}),
            nullptr, &knots.angle_rad[std::size_t(k)], &knots.angle_rad[std::size_t(k + 1)]));
    }
    for (int k = 0; k < nk; ++k) {
      problem.SetParameterLowerBound(&knots.angle_rad[std::size_t(k)], 0, -s.max_angle);
      problem.SetParameterUpperBound(&knots.angle_rad[std::size_t(k)], 0, s.max_angle);
    }
    {
      // Prior on the first state: the calm-water rest condition for heave, roll, pitch and
      // their rates (a track says little about them), weak on u, v, r.
      const StateVector<double> rest = rest_state(model, v, 0.0);
      auto* prior = new PriorCost;
      prior->mean = states[0];
      prior->inv_sigma.setZero();
      prior->mean(kZ) = rest(kZ), prior->mean(kRoll) = rest(kRoll), prior->mean(kPitch) = rest(kPitch);
      prior->mean(kW) = 0, prior->mean(kP) = 0, prior->mean(kQ) = 0;
      prior->inv_sigma(kZ) = 1.0 / (0.05 * draft);
      prior->inv_sigma(kRoll) = 1.0 / (3 * kDeg);
      prior->inv_sigma(kPitch) = 1.0 / (1 * kDeg);
      prior->inv_sigma(kW) = 1.0 / (0.01 * v);
      prior->inv_sigma(kP) = 1.0 / (0.5 * kDeg);
      prior->inv_sigma(kQ) = 1.0 / (0.5 * kDeg);
      prior->mean(kU) = v, prior->inv_sigma(kU) = 1.0 / (0.2 * v);
      prior->mean(kV) = 0, prior->inv_sigma(kV) = 1.0 / (0.2 * v);
      prior->inv_sigma(kR) = 1.0 / (0.5 * v / lpp);
      other_ids.push_back(problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, kNs, kNs>(prior),
                                                   nullptr, states[0].data()));
    }
    if (o.initial_rudder_rad) {
      // The rudder at the first fix, when the user knows it (a standard manoeuvre's approach
      // with the rudder amidships): a prior of kInitialRudderSigma on the first knot.
      auto* first = new KnotPriorCost{*o.initial_rudder_rad, 1.0 / kInitialRudderSigma};
      other_ids.push_back(problem.AddResidualBlock(new ceres::AutoDiffCostFunction<KnotPriorCost, 1, 1>(first), nullptr,
                                                   &knots.angle_rad[0]));
    }
    if (o.steady_start) {
      // Sigmas: the sway and yaw accelerations that kSteadyStartDeg of rudder gives at the
      // approach, straight ahead (the ship's own scale: on the KVLCC2 a held 20 deg from the
      // start with a compensating initial state is about 20 of them).
      Rhs at_rest(model, params, s.rps);
      StateVector<double> x = rest_state(model, v, 0.0);
      x(kRudder) = 0.0;
      Mat12 a;
      Vec12 b;
      at_rest.jacobian(x, 0.0, a, b);
      const double per = kSteadyStartDeg * kDeg;
      const double sv = std::max(std::abs(b(kV)) * per, 1e-3 * v * v / lpp);
      const double sr = std::max(std::abs(b(kR)) * per, 1e-3 * v * v / (lpp * lpp));
      other_ids.push_back(problem.AddResidualBlock(new SteadyStartCost(model, params, s.rps, sv, sr), nullptr,
                                                   states[0].data(), &knots.angle_rad[0]));
    }

    ceres::Solver::Options so;
    so.minimizer_type = ceres::TRUST_REGION;
    so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.max_num_iterations = o.max_iterations;
    so.num_threads = threads_of(o);
    so.function_tolerance = o.function_tolerance;
    so.gradient_tolerance = 1e-12;
    so.parameter_tolerance = 1e-8;
    so.logging_type = ceres::SILENT;

    // The discrepancy: RMS per axis of the multiple-shooting position residuals, over the
    // fixes within 4 sigma (outliers left out), against the stated noise.
    auto discrepancy = [&]() {
      double sum = 0;
      int count = 0;
      for (std::size_t g = 0; g < d.segments.size(); ++g) {
        const Segment& seg = d.segments[g];
        std::vector<double> times(track.time_s.begin() + seg.first_fix, track.time_s.begin() + seg.last_fix + 1);
        RudderKnots r;
        r.t0 = t0 + seg.first_knot * spacing;
        r.spacing = spacing;
        r.angle_rad.assign(knots.angle_rad.begin() + seg.first_knot,
                           knots.angle_rad.begin() + seg.first_knot + seg.knots);
        StateVector<double> x0 = StateVector<double>::Zero();
        x0.head<kNs>() = states[g];
        SegmentPropagation p;
        if (!propagate_segment(model, params, s.rps, times, s.step, x0, r, 0, seg.knots, false, p)) return 1e300;
        const int fixes = seg.last_fix - seg.first_fix + (seg.last ? 1 : 0);
        for (int j = 0; j < fixes; ++j) {
          const std::size_t i = std::size_t(seg.first_fix + j);
          const double ex = p.states[std::size_t(j)](kX) - track.x_m[i], ey = p.states[std::size_t(j)](kY) - track.y_m[i];
          if (std::hypot(ex, ey) > kDiscrepancyCut * s.sigma) continue;
          sum += ex * ex + ey * ey;
          ++count;
        }
      }
      return count > 0 ? std::sqrt(sum / (2.0 * count)) : 1e300;
    };
    auto snapshot = [&]() {
      std::vector<double> v2(knots.angle_rad);
      for (auto& st : states) v2.insert(v2.end(), st.data(), st.data() + kNs);
      return v2;
    };
    auto restore = [&](const std::vector<double>& v2) {
      std::copy(v2.begin(), v2.begin() + nk, knots.angle_rad.begin());
      for (std::size_t g = 0; g < states.size(); ++g)
        std::copy(v2.begin() + nk + long(g * kNs), v2.begin() + nk + long((g + 1) * kNs), states[g].data());
    };
    StallCallback stall(o.stall_chi2);
    so.callbacks.push_back(&stall);
    ceres::Solver::Summary last_summary;
    auto solve = [&](double w) {
      weight = w;
      ceres::Solver::Summary summary;
      stall.reset();
      ceres::Solve(so, &problem, &summary);
      ++out.solves;
      out.iterations += int(summary.iterations.size()) - 1;
      last_summary = summary;
      return discrepancy();
    };
    struct Trial {
      double w, dis;
      std::vector<double> params;
      ceres::Solver::Summary summary;
    };
    std::vector<Trial> trials;
    auto run = [&](double w) {
      const double dis = solve(w);
      trials.push_back({w, dis, snapshot(), last_summary});
      return dis;
    };

    // The fit linearised at the current parameters (one Jacobian pass, usually answered by
    // the segments' cache: the solve has just evaluated this point).
    const int threads = threads_of(o);
    std::vector<double*> parameter_order;
    for (int k = 0; k < nk; ++k) parameter_order.push_back(&knots.angle_rad[std::size_t(k)]);
    for (auto& st : states) parameter_order.push_back(st.data());
    auto evaluate = [&](const std::vector<ceres::ResidualBlockId>& ids, std::vector<double>* r,
                        Eigen::SparseMatrix<double, Eigen::RowMajor>* j) {
      ceres::Problem::EvaluateOptions eo;
      eo.parameter_blocks = parameter_order;
      eo.residual_blocks = ids;
      eo.num_threads = threads;
      double cost = 0;
      ceres::CRSMatrix m;
      if (!problem.Evaluate(eo, &cost, r, nullptr, j ? &m : nullptr)) return false;
      if (j) *j = to_eigen(m);
      return true;
    };
    const int rpf = residuals_per_fix(track);
    // Empty when the model cannot be evaluated at the current point.
    auto linearise = [&](double w) -> std::optional<LinearisedFit> {
      LinearisedFit f;
      f.weight = w;
      std::vector<double> r_seg, r_other, r_smooth;
      Eigen::SparseMatrix<double, Eigen::RowMajor> j_seg, j_other, j_smooth;
      if (!evaluate(seg_ids, &r_seg, &j_seg) || !evaluate(smooth_ids, &r_smooth, &j_smooth) ||
          !evaluate(other_ids, &r_other, &j_other))
        return std::nullopt;
      const Eigen::Map<const Eigen::VectorXd> rs(r_seg.data(), long(r_seg.size()));
      const Eigen::Map<const Eigen::VectorXd> rm(r_smooth.data(), long(r_smooth.size()));
      const Eigen::Map<const Eigen::VectorXd> ro(r_other.data(), long(r_other.size()));
      f.h_fixed = Eigen::SparseMatrix<double>(j_seg.transpose()) * j_seg +
                  Eigen::SparseMatrix<double>(j_other.transpose()) * j_other;
      f.g_fixed = j_seg.transpose() * rs + j_other.transpose() * ro;
      f.h_smooth = Eigen::SparseMatrix<double>(j_smooth.transpose()) * j_smooth;
      f.g_smooth = j_smooth.transpose() * rm;
      f.chi2_fixed = rs.squaredNorm() + ro.squaredNorm();
      f.chi2_smooth = rm.squaredNorm();
      f.smooth_rank = int(rm.size());
      // The position rows of the fixes inside Huber's quadratic zone (there the residual is
      // the plain e / sigma) and within the discrepancy's 4 sigma: the outliers stay out.
      std::vector<int> rows;
      int row = 0;
      for (const Segment& seg : d.segments) {
        const int fixes = seg.last_fix - seg.first_fix + (seg.last ? 1 : 0);
        for (int j = 0; j < fixes; ++j, row += rpf)
          if (std::hypot(r_seg[std::size_t(row)], r_seg[std::size_t(row) + 1]) < std::min(d.huber, kDiscrepancyCut))
            rows.push_back(row), rows.push_back(row + 1);
        if (!seg.last) row += kNs;
      }
      f.r_pos.resize(long(rows.size()));
      std::vector<Eigen::Triplet<double>> t;
      for (std::size_t i = 0; i < rows.size(); ++i) {
        f.r_pos(long(i)) = r_seg[std::size_t(rows[i])];
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(j_seg, rows[i]); it; ++it)
          t.emplace_back(int(i), int(it.col()), it.value());
      }
      f.j_pos.resize(long(rows.size()), j_seg.cols());
      f.j_pos.setFromTriplets(t.begin(), t.end());
      return f;
    };
    std::size_t chosen = 0;
    const bool evidence_rule = o.rudder_prior == InverseOptions::RudderPrior::kSmooth &&
                               o.smoothing_rule == InverseOptions::SmoothingRule::kEvidence;
    if (o.smoothing_weight) {
      run(weight);
      out.smoothing_choice = "given";
    } else if (evidence_rule) {
      // Empirical Bayes: the weight of the largest log marginal likelihood (log_evidence),
      // found on the fit linearised at the last solve's solution (a grid of 0.05 decades
      // over [1e-2, 1e6] /rad, then golden section), the next solve at that weight, until
      // the weight moves by less than 5 % (at most 5 solves). No model runs between solves.
      constexpr double kWMin = 1e-2, kWMax = 1e6;
      constexpr int kMaxSolves = 5;
      double w = weight;
      run(w);
      bool settled = false;
      while (out.solves < kMaxSolves) {
        if (last_summary.termination_type == ceres::FAILURE) break;
        const std::optional<LinearisedFit> lin = linearise(w);
        if (!lin) break;
        auto le = [&](double lw) {
          const std::optional<double> e = log_evidence(*lin, std::pow(10.0, lw));
          return e ? *e : -std::numeric_limits<double>::infinity();
        };
        double best_lw = std::log10(w), best_e = le(best_lw);
        for (double lw = std::log10(kWMin); lw <= std::log10(kWMax) + 1e-9; lw += 0.05)
          if (const double e = le(lw); e > best_e) best_e = e, best_lw = lw;
        if (!std::isfinite(best_e)) break;
        double a = best_lw - 0.05, b = best_lw + 0.05;
        const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
        double c = b - gr * (b - a), dd = a + gr * (b - a), fc = le(c), fd = le(dd);
        for (int it = 0; it < 30; ++it) {
          if (fc > fd) b = dd, dd = c, fd = fc, c = b - gr * (b - a), fc = le(c);
          else a = c, c = dd, fc = fd, dd = a + gr * (b - a), fd = le(dd);
        }
        const double w_next = std::clamp(std::pow(10.0, 0.5 * (a + b)), kWMin, kWMax);
        if (std::abs(std::log(w_next / w)) < std::log(1.05)) {
          settled = true;
          break;
        }
        w = w_next;
        run(w);
      }
      chosen = trials.size() - 1;
      out.smoothing_choice = settled ? "marginal likelihood"
                                     : "marginal likelihood: the weight had not settled within 5 % after " +
                                           std::to_string(out.solves) + " solves";
      if (!settled)
        out.warnings.push_back("the smoothing weight of the largest marginal likelihood had not settled after " +
                               std::to_string(out.solves) + " solves (last " + fmt(w) + " /rad)");
    } else {
      // Discrepancy principle (Morozov): a weight at which the RMS per axis of the fit's
      // position residuals is within 5 % of the stated noise, reached from the first weight
      // (100 /rad) by the least change (so the least smoothing bias when the first fit is
      // below the noise). After each solve the fit is linearised at its solution
      // (Gauss-Newton normal equations, bounds left out) and the weight that brings the
      // linearised discrepancy to the near half of the 5 % band (0.975 sigma from below,
      // 1.025 sigma from above) is found by bisection in log w, without model runs; the next
      // solve runs at that weight. The prediction lands within a few tenths of a percent
      // (docs/inverse.md), so one more solve usually ends the search. Where it finds no such
      // weight, the weight steps by a decade; once solves bracket the noise, the prediction
      // is kept inside the bracket (its geometric middle otherwise).
      constexpr double kWMin = 1e-2, kWMax = 1e6;
      constexpr int kMaxSolves = 6;
      auto f = [&](double dd) { return std::log(std::max(dd, 1e-300) / s.sigma); };
      double w = weight;
      double dis = run(w);
      while (out.solves < kMaxSolves && std::abs(dis / s.sigma - 1) > 0.05) {
        // A solve that could not evaluate its start (the model diverges there) ends the
        // search: another weight from the same point cannot help.
        if (last_summary.termination_type == ceres::FAILURE || !(dis < 1e300)) break;
        double lo = kWMin, hi = kWMax;  // the largest weight below the noise, the smallest above
        bool have_lo = false, have_hi = false;
        for (std::size_t i = 0; i < trials.size(); ++i) {
          const Trial& tr = trials[i];
          if (tr.dis < s.sigma && tr.w >= lo) lo = tr.w, have_lo = true;
          if (tr.dis >= s.sigma && tr.w <= hi) hi = tr.w, have_hi = true;
        }
        if (!(lo < hi)) break;  // not monotone: keep the closest trial
        const std::optional<LinearisedFit> lin = linearise(w);
        // The linearised discrepancy at this weight: the reference of the predicted ratio (it
        // includes what is left of the step when the solve stopped early or at a bound).
        const LinearisedPrediction here = lin ? predict(*lin, w) : LinearisedPrediction{};
        const double rms_ref = here.ok ? here.rms : 0.0;
        double w_next = 0;
        const double aim = dis < s.sigma ? 0.975 : 1.025;
        // D(w) predicted as this solve's discrepancy times the linearised ratio.
        auto fp = [&](double ww) {
          if (!lin || !(rms_ref > 0)) return std::nan("");
          const LinearisedPrediction p = predict(*lin, ww);
          return p.ok ? f(dis * p.rms / rms_ref / aim) : std::nan("");
        };
        double la = std::log(lo), lb = std::log(hi);
        const double fa = fp(lo), fb = fp(hi);
        if (std::isfinite(fa) && std::isfinite(fb) && fa < 0 && fb > 0) {
          for (int it = 0; it < 40 && lb - la > 1e-3; ++it) {
            const double lm = 0.5 * (la + lb);
            const double fm = fp(std::exp(lm));
            if (!std::isfinite(fm)) break;
            (fm < 0 ? la : lb) = lm;
          }
          w_next = std::exp(0.5 * (la + lb));
        }
        if (!(w_next > 0)) {
          if (have_lo && have_hi) {
            w_next = std::sqrt(lo * hi);
          } else {
            w_next = std::clamp(dis < s.sigma ? w * 10 : w / 10, kWMin, kWMax);
            if (w_next == w) break;
          }
        }
        w = w_next;
        dis = run(w);
      }
      // The last trial when it is within the band, the one closest to the noise otherwise.
      double best = 1e300;
      for (std::size_t i = 0; i < trials.size(); ++i) {
        const double e = std::abs(f(trials[i].dis));
        if (e < best) best = e, chosen = i;
      }
      if (std::abs(trials.back().dis / s.sigma - 1) <= 0.05) chosen = trials.size() - 1;
      bool all_below = true, all_above = true;
      for (const Trial& tr : trials) (tr.dis < s.sigma ? all_above : all_below) = false;
      if (std::abs(trials[chosen].dis / s.sigma - 1) <= 0.05) {
        out.smoothing_choice = "discrepancy principle";
      } else if (all_below && trials.back().w >= kWMax) {
        out.smoothing_choice = "discrepancy principle: the fit stays below the noise up to the largest weight";
      } else if (all_above) {
        out.smoothing_choice = trials.back().w <= kWMin
                                   ? "discrepancy principle: the fit stays above the noise down to the smallest weight"
                                   : "discrepancy principle: the fit stays above the noise at every weight tried";
        out.warnings.push_back("even with the least smoothing tried (" + fmt(trials.back().w) +
                               " /rad) the fit's residual (" + fmt(trials.back().dis) +
                               " m per axis) exceeds the stated noise (" + fmt(s.sigma) + " m)");
      } else {
        out.smoothing_choice = "discrepancy principle: the closest of " + std::to_string(trials.size()) +
                               " solves (residual " + fmt(trials[chosen].dis) + " m per axis)";
      }
    }
    restore(trials[chosen].params);
    weight = trials[chosen].w;
    out.smoothing_weight = weight;
    const ceres::Solver::Summary& summary = trials[chosen].summary;
    out.termination = ceres::TerminationTypeToString(summary.termination_type);
    // "Converged" only where Ceres met its tolerance. The stall rule (StallCallback) is a
    // stopping rule of ours, declared and on by default: its solve is not converged, and says
    // so, but its answer is used (it is what the options asked for).
    out.converged = summary.termination_type == ceres::CONVERGENCE;
    if (out.converged) {
      out.stopping = "tolerance";
    } else if (summary.termination_type == ceres::USER_SUCCESS) {
      out.stopping = "stall_rule";
      out.termination = "stall rule (the last three iterations lowered chi^2 by less than " + fmt(o.stall_chi2) +
                        "; not Ceres' tolerance: --stall-chi2 0 runs to it)";
    } else {
      out.stopping = summary.termination_type == ceres::NO_CONVERGENCE ? "iteration_limit" : "failed";
      out.status = "not_converged";
      out.warnings.push_back("Ceres stopped without convergence: " + summary.message);
    }

    // Continuity at the solution.
    for (std::size_t g = 0; g + 1 < d.segments.size(); ++g) {
      const Segment& seg = d.segments[g];
      std::vector<double> times(track.time_s.begin() + seg.first_fix, track.time_s.begin() + seg.last_fix + 1);
      RudderKnots r;
      r.t0 = t0 + seg.first_knot * spacing;
      r.spacing = spacing;
      r.angle_rad.assign(knots.angle_rad.begin() + seg.first_knot, knots.angle_rad.begin() + seg.first_knot + seg.knots);
      StateVector<double> x0 = StateVector<double>::Zero();
      x0.head<kNs>() = states[g];
      SegmentPropagation p;
      if (propagate_segment(model, params, s.rps, times, s.step, x0, r, 0, seg.knots, false, p))
        out.max_continuity_defect_m =
            std::max(out.max_continuity_defect_m, std::hypot(p.states.back()(kX) - states[g + 1](kX),
                                                             p.states.back()(kY) - states[g + 1](kY)));
    }

    // Uncertainty of the knots (the Gauss-Newton posterior with the smoothness prior).
    out.rudder_sigma_rad.assign(std::size_t(nk), s.max_angle);
    if (o.compute_covariance) {
      ceres::Covariance::Options co;
      co.algorithm_type = ceres::SPARSE_QR;
      co.num_threads = threads_of(o);
      ceres::Covariance cov(co);
      std::vector<std::pair<const double*, const double*>> pairs;
      for (int k = 0; k < nk; ++k) pairs.emplace_back(&knots.angle_rad[std::size_t(k)], &knots.angle_rad[std::size_t(k)]);
      out.covariance_ok = cov.Compute(pairs, &problem);
      if (out.covariance_ok) {
        for (int k = 0; k < nk; ++k) {
          double c = 0;
          cov.GetCovarianceBlock(&knots.angle_rad[std::size_t(k)], &knots.angle_rad[std::size_t(k)], &c);
          out.rudder_sigma_rad[std::size_t(k)] = std::isfinite(c) && c >= 0 ? std::sqrt(c) : s.max_angle;
        }
        // The smoothing bias (docs/inverse.md, The band): the posterior leaves out the pull of
        // the prior, which dominates where the track barely determines the rudder. Estimated
        // as the linearised fit at a quarter of the weight minus the fit: the prior's
        // precision is then a sixteenth, and for a smooth history the bias, which scales
        // with it, mostly gone. The band adds it to the posterior variance.
        out.rudder_bias_rad.assign(std::size_t(nk), 0.0);
        if (const std::optional<LinearisedFit> lin = linearise(weight))
          if (const std::optional<Eigen::VectorXd> b = NormalEquations(*lin, kBiasProbe * weight).solve_g())
            for (int k = 0; k < nk; ++k) out.rudder_bias_rad[std::size_t(k)] = std::min(std::abs((*b)(k)), 2 * s.max_angle);
      } else {
        out.warnings.push_back("the covariance could not be computed (the Jacobian is rank deficient): the rudder "
                               "history is not determined by this track; the band spans the whole rudder range");
      }
    }
    out.segment_evaluations = d.evaluations;
    out.segment_jacobian_evaluations = d.jacobian_evaluations;
    out.rhs_evaluations = d.rhs;
    out.rhs_jet_evaluations = d.rhs_jet;
    // The fitted track: each segment from its fitted initial state (the joins are within
    // max_continuity_defect_m). One shooting over the whole track is reported beside it: on a
    // course-unstable ship its miss grows with the track's length whatever the rudder, since
    // an open-loop rudder history cannot hold such a ship on a long track.
    std::vector<Restart> restarts;
    for (std::size_t g = 0; g < d.segments.size(); ++g) {
      Restart rs{d.segments[g].first_fix, StateVector<double>::Zero()};
      rs.state.head<kNs>() = states[g];
      restarts.push_back(rs);
    }
    fill_resimulation(model, params, track, s, restarts, knots, out);
    std::vector<StateVector<double>> single;
    if (resimulate(model, params, track, s, {restarts.front()}, knots, single)) {
      out.rms_single_shooting_m = rms_without(track, single, out.outlier);
      if (out.rms_single_shooting_m > 2.0 * std::sqrt(2.0) * s.sigma && out.rms_track_error_m <= 2.0 * std::sqrt(2.0) * s.sigma)
        out.warnings.push_back(
            "one shooting over the whole track from the fitted initial state misses it by " +
            fmt(out.rms_single_shooting_m) + " m RMS" +
            (s.unstable_rate > 0 ? ": the ship is course-unstable here (a root of the linearised motion at +" + fmt(s.unstable_rate) +
                                       " 1/s, doubling in " + fmt(std::log(2.0) / s.unstable_rate) +
                                       " s), so small differences grow"
                                 : ", so small differences grow over this track") +
            "; the fit is judged on the multiple-shooting segments, joined within " +
            fmt(out.max_continuity_defect_m) + " m");
    } else {
      out.rms_single_shooting_m = std::numeric_limits<double>::infinity();
      out.warnings.push_back("one shooting over the whole track from the fitted initial state diverges");
    }
  }

  // Band and limits.
  out.knot_time_s.clear();
  out.well_determined = out.covariance_ok;
  double worst = 0, worst_t = 0;
  for (int k = 0; k < nk; ++k) {
    const double t = t0 + k * spacing, a = knots.angle_rad[std::size_t(k)], sg = out.rudder_sigma_rad[std::size_t(k)];
    const double bias = k < int(out.rudder_bias_rad.size()) ? out.rudder_bias_rad[std::size_t(k)] : 0.0;
    const double half = 1.96 * std::sqrt(sg * sg + bias * bias);
    out.knot_time_s.push_back(t);
    out.rudder_rad.push_back(a);
    out.rudder_lo_rad.push_back(std::max(-s.max_angle, a - half));
    out.rudder_hi_rad.push_back(std::min(s.max_angle, a + half));
    // The rudder in the last moments before the final fix barely acts on any fix; its band
    // is wide by nature and does not make the whole history poorly determined.
    if (t <= t_end - std::max(s.fast_tc, 2 * spacing) && sg > worst) worst = sg, worst_t = t;
  }
  if (out.covariance_ok && worst > 5 * kDeg) {
    out.well_determined = false;
    out.warnings.push_back("the rudder angle is poorly determined: its standard deviation reaches " +
                           fmt(worst / kDeg) + " deg at t = " + fmt(worst_t) + " s");
  }
  out.active_limits = find_active_limits(knots, s.max_angle, s.max_rate);
  if (o.method == InverseOptions::Method::kQuasiSteady) {
    for (std::size_t i = 0; i < n; ++i)
      if (qs_saturated[i]) {
        out.warnings.push_back("the quasi-steady yaw balance needs more than the maximum rudder angle at t = " +
                               fmt(track.time_s[i]) + " s (and maybe later)");
        break;
      }
  }
  // A given first angle that the fit moved away from: the prior weight outweighed it (an
  // overstated noise lets the discrepancy principle flatten the history, with the held prior
  // down to a constant angle and a crabbing start, docs/inverse.md).
  bool first_angle_moved = false;
  if (o.method == InverseOptions::Method::kLeastSquares && o.initial_rudder_rad && !knots.angle_rad.empty() &&
      std::abs(knots.angle_rad[0] - *o.initial_rudder_rad) > 3.0 * kInitialRudderSigma) {
    first_angle_moved = true;
    out.warnings.push_back("the fitted rudder at the first fix is " + fmt(knots.angle_rad[0] / kDeg) + " deg, " +
                           fmt(std::abs(knots.angle_rad[0] - *o.initial_rudder_rad) / kDeg) +
                           " deg from the given initial angle: the smoothing weight " + fmt(out.smoothing_weight) +
                           " /rad outweighs it (is the noise overstated?); give the noise (--noise-m) or the weight "
                           "(--smoothing-weight)");
  }
  judge_fit(s, out);
  if (out.status.empty()) out.status = out.well_determined && !first_angle_moved ? "ok" : "poorly_determined";
  return out;
}

InverseOptions::RudderPrior rudder_prior_from_name(const std::string& name) {
  if (name == kRudderPriorNames[0]) return InverseOptions::RudderPrior::kSmooth;
  if (name == kRudderPriorNames[1]) return InverseOptions::RudderPrior::kHeld;
  throw std::invalid_argument("unknown rudder prior \"" + name + "\" (expected \"smooth\" or \"held\")");
}

}  // namespace dissel
