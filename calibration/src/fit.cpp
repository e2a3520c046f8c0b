#include "dissel/calibration/fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>
#include <random>
#include <sstream>
#include <stdexcept>

#include "dissel/core/error.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/text.h"

namespace dissel::calibration {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
// The objective of a failed evaluation: finite (NLopt's algorithms misbehave on NaN and
// infinity) and far above any objective of a working model.
constexpr double kFailedObjective = 1e30;

std::string join_numbers(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + format_number(v[i]);
  return s;
}

// ---- The evaluation cache, the checkpoint and the progress lines ----------------------

class Evaluator {
 public:
  Evaluator(const Problem& problem, const FitOptions& options)
      : problem_(problem), options_(options), started_(Clock::now()), last_save_(started_),
        last_progress_(started_) {
    // The offsets' columns of the normalised residuals, b_ik = w_i a_ik / sigma_i: constant.
    const std::size_t n = problem.measurements.size(), q = problem.offsets.size();
    offset_columns_.setZero(Eigen::Index(n), Eigen::Index(q));
    for (std::size_t k = 0; k < q; ++k)
      for (std::size_t i = 0; i < n; ++i) {
        const Measurement& m = problem.measurements[i];
        offset_columns_(Eigen::Index(i), Eigen::Index(k)) = m.weight * problem.offsets[k].coefficients[i] / m.uncertainty;
      }
    load();
  }

  const Eigen::MatrixXd& offset_columns() const { return offset_columns_; }

  // The prediction at theta, from the cache or the model.
  Prediction evaluate(const std::vector<double>& theta) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = cache_.find(theta);
      if (it != cache_.end()) {
        ++cached_;
        return it->second;
      }
    }
    Prediction p;
    try {
      p = problem_.predict(theta);
    } catch (const std::exception& e) {
      p = Prediction{std::vector<double>(problem_.measurements.size(), kNan), false, e.what()};
    }
    if (p.values.size() != problem_.measurements.size()) {
      p.ok = false;
      p.message = "the model returned " + std::to_string(p.values.size()) + " predictions for " +
                  std::to_string(problem_.measurements.size()) + " measurements";
      p.values.assign(problem_.measurements.size(), kNan);
    }
    if (p.ok)
      for (std::size_t i = 0; i < p.values.size(); ++i)
        if (!std::isfinite(p.values[i])) {
          p.ok = false;
          const Measurement& m = problem_.measurements[i];
          p.message = "non-finite prediction of " + m.quantity + " in " + m.case_name;
          break;
        }
    std::lock_guard<std::mutex> lock(mutex_);
    ++evaluations_;
    if (!p.ok) {
      ++failed_;
      if (failure_message_.empty())
        failure_message_ = p.message + " (at " + join_numbers(theta) + ")";
    }
    cache_.emplace(theta, p);
    ++unsaved_;
    maybe_save(false);
    return p;
  }

  // The offsets that minimise chi2 over the measurements with mask[i] (all when mask is
  // empty) for these predictions: the weighted linear least-squares solution of
  // min_beta || r0 + B beta ||^2, r0 the normalised residuals without offsets and B the
  // offsets' columns (for offsets on disjoint measurements, as a campaign's are: minus the
  // weighted mean of the residuals they touch). Minimum-norm where the mask leaves an offset
  // nothing to touch. Empty without offsets.
  Eigen::VectorXd offsets(const Prediction& p, const std::vector<char>& mask) const {
    const Eigen::Index n = offset_columns_.rows(), q = offset_columns_.cols();
    if (q == 0 || !p.ok) return Eigen::VectorXd::Zero(q);
    Eigen::VectorXd r0 = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd b = offset_columns_;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!mask.empty() && !mask[std::size_t(i)]) {
        b.row(i).setZero();
        continue;
      }
      r0(i) = residual(std::size_t(i), p.values[std::size_t(i)]);
    }
    if (!r0.allFinite()) return Eigen::VectorXd::Zero(q);
    return Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(b).solve(-r0);
  }

  // Per measurement, the offsets' contribution sum_k a_ik beta_k to the prediction.
  std::vector<double> offset_terms(const Eigen::VectorXd& beta) const {
    std::vector<double> t(problem_.measurements.size(), 0.0);
    for (std::size_t k = 0; k < problem_.offsets.size(); ++k)
      for (std::size_t i = 0; i < t.size(); ++i) t[i] += problem_.offsets[k].coefficients[i] * beta(Eigen::Index(k));
    return t;
  }

  // chi2 over the measurements with mask[i] (all when mask is empty), with the offsets
  // eliminated (variable projection): what the optimisers minimise.
  double objective(const Prediction& p, const std::vector<char>& mask) const {
    if (!p.ok) return kFailedObjective;
    return chi2(p, mask, offset_terms(offsets(p, mask)));
  }

  // chi2 without offsets: the model as declared.
  double objective_without_offsets(const Prediction& p, const std::vector<char>& mask) const {
    if (!p.ok) return kFailedObjective;
    return chi2(p, mask, std::vector<double>(p.values.size(), 0.0));
  }

  double residual(std::size_t i, double value) const {
    const Measurement& m = problem_.measurements[i];
    return m.weight * (value - m.measured) / m.uncertainty;
  }

  void progress(const std::string& stage, int stage_evaluations, double best,
                const std::vector<double>& best_theta, bool force) {
    if (!options_.progress) return;
    const auto now = Clock::now();
    if (!force && std::chrono::duration<double>(now - last_progress_).count() < options_.progress_interval_s)
      return;
    last_progress_ = now;
    const double t = std::chrono::duration<double>(now - started_).count();
    std::ostringstream line;
    line << "calibrate [" << std::fixed;
    line.precision(1);
    line << t << " s] " << stage << ": " << stage_evaluations << " evaluations, best chi2 "
         << format_number(best) << " at (";
    for (std::size_t j = 0; j < best_theta.size(); ++j)
      line << (j ? ", " : "") << problem_.constants[j].name << " " << format_number(best_theta[j]);
    line << "); " << evaluations_ << " model runs, " << cached_ << " from the cache or checkpoint\n";
    *options_.progress << line.str() << std::flush;
  }

  void save() {
    std::lock_guard<std::mutex> lock(mutex_);
    maybe_save(true);
  }

  int evaluations() const { return evaluations_; }
  int cached() const { return cached_; }
  int failed() const { return failed_; }
  const std::string& failure_message() const { return failure_message_; }

 private:
  static nlohmann::json values_json(const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v) a.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
    return a;
  }

  void load() {
    const std::string& path = options_.checkpoint_path;
    if (path.empty()) return;
    std::string text;
    try {
      text = read_file(path);
    } catch (const InputError&) {
      return;  // no checkpoint yet: a fresh start
    }
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const std::exception& e) {
      throw InputError(path, "", "a calibration checkpoint (JSON) written by dissel calibrate",
                       std::string("unreadable JSON: ") + e.what());
    }
    if (!j.is_object() || !j.contains("fingerprint") || !j.contains("evaluations") ||
        !j["evaluations"].is_array())
      throw InputError(path, "", "a calibration checkpoint written by dissel calibrate",
                       "another kind of JSON file");
    if (j["fingerprint"] != problem_.fingerprint)
      throw InputError(path, "/fingerprint",
                       "the checkpoint of this calibration (same campaign, ship and data)",
                       "the checkpoint of another calibration; delete it to start afresh");
    const std::size_t p = problem_.constants.size(), n = problem_.measurements.size();
    for (const auto& e : j["evaluations"]) {
      const auto& th = e.at("theta");
      const auto& v = e.at("values");
      if (th.size() != p || v.size() != n) continue;
      std::vector<double> theta(p);
      for (std::size_t k = 0; k < p; ++k) theta[k] = th[k].get<double>();
      Prediction pr;
      pr.ok = e.at("ok").get<bool>();
      pr.message = e.value("message", "");
      pr.values.resize(n);
      for (std::size_t k = 0; k < n; ++k) pr.values[k] = v[k].is_null() ? kNan : v[k].get<double>();
      cache_.emplace(std::move(theta), std::move(pr));
    }
  }

  // Called with the mutex held.
  void maybe_save(bool force) {
    if (options_.checkpoint_path.empty() || unsaved_ == 0) return;
    const auto now = Clock::now();
    if (!force && std::chrono::duration<double>(now - last_save_).count() < options_.checkpoint_interval_s)
      return;
    nlohmann::json list = nlohmann::json::array();
    for (const auto& [theta, p] : cache_)
      list.push_back({{"theta", theta}, {"ok", p.ok}, {"message", p.message}, {"values", values_json(p.values)}});
    const nlohmann::json j = {{"format", "dissel calibration checkpoint 1"},
                              {"fingerprint", problem_.fingerprint},
                              {"evaluations", std::move(list)}};
    write_file_atomic(options_.checkpoint_path, j.dump());
    last_save_ = now;
    unsaved_ = 0;
  }

  double chi2(const Prediction& p, const std::vector<char>& mask, const std::vector<double>& offset) const {
    double s = 0.0;
    for (std::size_t i = 0; i < p.values.size(); ++i) {
      if (!mask.empty() && !mask[i]) continue;
      const double r = residual(i, p.values[i] + offset[i]);
      s += r * r;
    }
    return std::isfinite(s) ? s : kFailedObjective;
  }

  const Problem& problem_;
  const FitOptions& options_;
  Eigen::MatrixXd offset_columns_;
  std::mutex mutex_;
  std::map<std::vector<double>, Prediction> cache_;
  int evaluations_ = 0, cached_ = 0, failed_ = 0, unsaved_ = 0;
  std::string failure_message_;
  Clock::time_point started_, last_save_, last_progress_;
};

// ---- NLopt -----------------------------------------------------------------------

nlopt::algorithm algorithm_of(const std::string& name) {
  static const std::map<std::string, nlopt::algorithm> names = {
      {"GN_DIRECT_L", nlopt::GN_DIRECT_L},   {"GN_CRS2_LM", nlopt::GN_CRS2_LM},
      {"GN_ISRES", nlopt::GN_ISRES},         {"LN_BOBYQA", nlopt::LN_BOBYQA},
      {"LN_SBPLX", nlopt::LN_SBPLX},         {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD},
      {"LN_COBYLA", nlopt::LN_COBYLA},       {"LD_SLSQP", nlopt::LD_SLSQP},
      {"LD_LBFGS", nlopt::LD_LBFGS}};
  return names.at(name);
}

bool is_gradient_based(const std::string& name) { return name.rfind("LD_", 0) == 0; }

std::string result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "evaluation budget used";
    case nlopt::MAXTIME_REACHED: return "time budget used";
    default: return "code " + std::to_string(int(r));
  }
}

struct StageContext {
  Evaluator* evaluator;
  const Problem* problem;
  const FitOptions* options;
  const std::vector<char>* mask;
  std::string label;
  std::string algorithm;
  int evaluations = 0;
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_theta;
};

std::vector<double> clamp_to_box(const Problem& problem, const std::vector<double>& x) {
  std::vector<double> t(x);
  for (std::size_t j = 0; j < t.size(); ++j)
    t[j] = std::clamp(t[j], problem.constants[j].lower, problem.constants[j].upper);
  return t;
}

double stage_objective(StageContext& c, const std::vector<double>& x) {
  const std::vector<double> theta = clamp_to_box(*c.problem, x);
  const double f = c.evaluator->objective(c.evaluator->evaluate(theta), *c.mask);
  ++c.evaluations;
  if (f < c.best) {
    c.best = f;
    c.best_theta = theta;
  }
  c.evaluator->progress(c.label, c.evaluations, c.best, c.best_theta, false);
  return f;
}

double nlopt_objective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto& c = *static_cast<StageContext*>(data);
  const double f = stage_objective(c, x);
  if (!grad.empty()) {
    // Central differences, one-sided at a bound.
    for (std::size_t j = 0; j < x.size(); ++j) {
      const ConstantSpec& s = c.problem->constants[j];
      const double h = c.options->jacobian_step * (s.upper - s.lower);
      std::vector<double> a(x), b(x);
      a[j] = std::min(x[j] + h, s.upper);
      b[j] = std::max(x[j] - h, s.lower);
      const double fa = stage_objective(c, a), fb = stage_objective(c, b);
      grad[j] = (a[j] > b[j]) ? (fa - fb) / (a[j] - b[j]) : 0.0;
    }
  }
  return f;
}

StageResult run_stage(Evaluator& evaluator, const Problem& problem, const FitOptions& options,
                      const std::vector<char>& mask, const std::string& stage,
                      const std::string& algorithm, const std::vector<double>& start,
                      int max_evaluations, std::uint64_t seed) {
  const std::size_t p = problem.constants.size();
  StageContext c;
  c.evaluator = &evaluator;
  c.problem = &problem;
  c.options = &options;
  c.mask = &mask;
  c.label = stage + " " + algorithm;
  c.algorithm = algorithm;
  nlopt::opt opt(algorithm_of(algorithm), unsigned(p));
  std::vector<double> lo(p), hi(p), step(p);
  for (std::size_t j = 0; j < p; ++j) {
    lo[j] = problem.constants[j].lower;
    hi[j] = problem.constants[j].upper;
    step[j] = 0.1 * (hi[j] - lo[j]);
  }
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_min_objective(nlopt_objective, &c);
  opt.set_maxeval(std::max(1, max_evaluations));
  if (stage != "global") {
    opt.set_xtol_rel(options.xtol_rel);
    opt.set_ftol_rel(options.ftol_rel);
    if (!is_gradient_based(algorithm)) opt.set_initial_step(step);
  }
  nlopt::srand(seed);  // GN_CRS2_LM and GN_ISRES draw from NLopt's generator
  std::vector<double> x = clamp_to_box(problem, start);
  double f = 0.0;
  StageResult r;
  r.stage = stage;
  r.label = stage;
  r.algorithm = algorithm;
  r.start = x;
  try {
    const nlopt::result code = opt.optimize(x, f);
    r.outcome = result_name(code);
    r.converged = stage != "global" && (code == nlopt::SUCCESS || code == nlopt::STOPVAL_REACHED ||
                                        code == nlopt::FTOL_REACHED || code == nlopt::XTOL_REACHED);
  } catch (const nlopt::roundoff_limited&) {
    r.outcome = "roundoff limited";
  } catch (const std::exception& e) {
    r.outcome = std::string("stopped: ") + e.what();
  }
  evaluator.progress(c.label, c.evaluations, c.best, c.best_theta.empty() ? x : c.best_theta, true);
  // The best point seen, which NLopt's x is not always after an exception.
  r.theta = c.best_theta.empty() ? x : c.best_theta;
  r.objective = c.best_theta.empty() ? f : c.best;
  r.evaluations = c.evaluations;
  return r;
}

// ---- Statistics --------------------------------------------------------------------

// Regularised incomplete beta I_x(a, b) by Lentz's continued fraction (Numerical Recipes, 6.4).
double incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log1p(-x));
  auto fraction = [](double a, double b, double x) {
    const double tiny = 1e-300;
    double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
    if (std::abs(d) < tiny) d = tiny;
    d = 1.0 / d;
    double h = d;
    for (int m = 1; m <= 300; ++m) {
      const double m2 = 2.0 * m;
      double aa = m * (b - m) * x / ((a - 1.0 + m2) * (a + m2));
      d = 1.0 + aa * d;
      if (std::abs(d) < tiny) d = tiny;
      c = 1.0 + aa / c;
      if (std::abs(c) < tiny) c = tiny;
      d = 1.0 / d;
      h *= d * c;
      aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1.0 + m2));
      d = 1.0 + aa * d;
      if (std::abs(d) < tiny) d = tiny;
      c = 1.0 + aa / c;
      if (std::abs(c) < tiny) c = tiny;
      d = 1.0 / d;
      const double del = d * c;
      h *= del;
      if (std::abs(del - 1.0) < 1e-15) break;
    }
    return h;
  };
  if (x < (a + 1.0) / (a + b + 2.0)) return front * fraction(a, b, x) / a;
  return 1.0 - front * fraction(b, a, 1.0 - x) / b;
}

// P(T <= t) for Student's t with nu degrees of freedom, t >= 0.
double student_cdf(double t, double nu) {
  const double x = nu / (nu + t * t);
  return 1.0 - 0.5 * incomplete_beta(0.5 * nu, 0.5, x);
}


}  // namespace

double student_t_975(int dof) {
  if (dof <= 0) return 1.959963984540054;
  double lo = 0.0, hi = 1000.0;  // the quantile for dof = 1 is 12.7
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_cdf(mid, double(dof)) < 0.975 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

std::string quoted_name(const std::string& s) { return "\"" + s + "\""; }

void check_problem(const Problem& problem, const FitOptions& o, const std::string& source) {
  const auto& cs = problem.constants;
  if (cs.empty()) throw InputError(source, "/constants", "at least one constant to fit", "none");
  for (std::size_t j = 0; j < cs.size(); ++j) {
    const std::string where = "/constants/" + std::to_string(j);
    const ConstantSpec& c = cs[j];
    if (!std::isfinite(c.lower) || !std::isfinite(c.upper) || !(c.lower < c.upper))
      throw InputError(source, where, "finite bounds with lower < upper for " + c.name,
                       "[" + format_number(c.lower) + ", " + format_number(c.upper) + "]");
    if (!std::isfinite(c.start) || c.start < c.lower || c.start > c.upper)
      throw InputError(source, where + "/start",
                       "a start inside the bounds [" + format_number(c.lower) + ", " +
                           format_number(c.upper) + "] of " + c.name,
                       format_number(c.start));
    for (std::size_t k = 0; k < j; ++k)
      if (cs[k].name == c.name)
        throw InputError(source, where + "/name", "each constant once", "\"" + c.name + "\" twice");
  }
  if (problem.measurements.empty())
    throw InputError(source, "/data", "at least one measurement", "no measurements in any data set");
  for (const Measurement& m : problem.measurements) {
    const std::string where = m.dataset + ", " + m.case_name + ", " + m.quantity;
    if (!std::isfinite(m.measured)) throw InputError(source, where, "a finite measurement", format_number(m.measured));
    if (!(m.uncertainty > 0.0) || !std::isfinite(m.uncertainty))
      throw InputError(source, where, "a positive, finite uncertainty", format_number(m.uncertainty));
    if (!(m.weight > 0.0) || !std::isfinite(m.weight))
      throw InputError(source, where, "a positive, finite weight", format_number(m.weight));
    if (m.group < 0 || std::size_t(m.group) >= problem.groups.size())
      throw std::logic_error("calibration: measurement group out of range");
  }
  if (!problem.predict) throw std::logic_error("calibration: problem without a model");
  // Offsets: each must touch two measurements or more (with one it would absorb that
  // measurement and leave nothing of it to the constants), and the offsets must be
  // separable from one another (full column rank).
  const std::size_t n = problem.measurements.size();
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(Eigen::Index(n), Eigen::Index(problem.offsets.size()));
  for (std::size_t k = 0; k < problem.offsets.size(); ++k) {
    const OffsetSpec& off = problem.offsets[k];
    // Errors name where the input declares the offset (a JSON pointer), or else its name.
    const std::string at = off.where.empty() ? off.name : off.where;
    if (off.coefficients.size() != n) throw std::logic_error("calibration: offset " + off.name + " without one coefficient per measurement");
    std::size_t touched = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(off.coefficients[i]))
        throw InputError(source, at, "finite offset coefficients (" + off.name + ")", format_number(off.coefficients[i]));
      touched += off.coefficients[i] != 0.0;
      b(Eigen::Index(i), Eigen::Index(k)) = off.coefficients[i] * problem.measurements[i].weight / problem.measurements[i].uncertainty;
    }
    if (touched < 2)
      throw InputError(source, at,
                       off.name + ": an offset that touches at least 2 measurements (with one it absorbs that measurement and the data "
                       "cannot determine it apart from the model)",
                       std::to_string(touched) + " measurement" + (touched == 1 ? "" : "s"));
    for (std::size_t j = 0; j < cs.size(); ++j)
      if (cs[j].name == off.name) throw InputError(source, at, "an offset name that no constant has", quoted_name(off.name));
    for (std::size_t j = 0; j < k; ++j)
      if (problem.offsets[j].name == off.name) throw InputError(source, at, "each offset once", quoted_name(off.name) + " twice");
  }
  if (b.cols() > 0) {
    // Unit columns, so that the rank threshold does not depend on the offsets' units.
    for (Eigen::Index k = 0; k < b.cols(); ++k) b.col(k) /= b.col(k).norm();
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(b);
    qr.setThreshold(1e-10);
    if (qr.rank() < b.cols())
      throw InputError(source, "offsets", "offsets that touch different measurements (the data cannot tell them apart)",
                       "offsets with linearly dependent coefficients");
  }
  auto known = [](const std::string& n, std::initializer_list<const char*> list) {
    return std::any_of(list.begin(), list.end(), [&](const char* s) { return n == s; });
  };
  if (!known(o.global_algorithm, {"none", "GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES"}))
    throw InputError(source, "/optimizer/global", "one of none, GN_DIRECT_L, GN_CRS2_LM, GN_ISRES",
                     "\"" + o.global_algorithm + "\"");
  if (!known(o.local_algorithm, {"LN_BOBYQA", "LN_SBPLX", "LN_NELDERMEAD", "LN_COBYLA", "LD_SLSQP", "LD_LBFGS"}))
    throw InputError(source, "/optimizer/local",
                     "one of LN_BOBYQA, LN_SBPLX, LN_NELDERMEAD, LN_COBYLA, LD_SLSQP, LD_LBFGS",
                     "\"" + o.local_algorithm + "\"");
  if (o.local_algorithm == "LN_BOBYQA" && cs.size() < 2) {
    // BOBYQA needs at least two variables; the fit switches to SBPLX for one (documented).
  }
  if (!known(o.interval_basis, {"auto", "stated", "residual"}))
    throw InputError(source, "/statistics/interval_basis", "one of auto, stated, residual",
                     "\"" + o.interval_basis + "\"");
  if (!known(o.cross_validation, {"refit", "linearized", "none"}))
    throw InputError(source, "/statistics/cross_validation", "one of refit, linearized, none",
                     "\"" + o.cross_validation + "\"");
  if (o.multistart < 1 || o.global_evaluations < 1 || o.local_evaluations < 1 || o.cross_validation_evaluations < 1)
    throw InputError(source, "/optimizer", "positive evaluation budgets and multistart >= 1", "a value below 1");
  if (!(o.jacobian_step > 0.0 && o.jacobian_step < 0.1))
    throw InputError(source, "/statistics/jacobian_step", "a step in (0, 0.1) of each box", format_number(o.jacobian_step));
}

// The normalised residual Jacobian at theta by central differences (one-sided at a bound).
// The 2p evaluations run one after the other; each is parallel over the cases.
bool residual_jacobian(Evaluator& ev, const Problem& problem, const FitOptions& o,
                       const std::vector<double>& theta, Eigen::MatrixXd& jac, std::string& message) {
  const std::size_t n = problem.measurements.size(), p = theta.size();
  jac.setZero(Eigen::Index(n), Eigen::Index(p));
  for (std::size_t j = 0; j < p; ++j) {
    const ConstantSpec& s = problem.constants[j];
    const double h = o.jacobian_step * (s.upper - s.lower);
    std::vector<double> a(theta), b(theta);
    a[j] = std::min(theta[j] + h, s.upper);
    b[j] = std::max(theta[j] - h, s.lower);
    const Prediction pa = ev.evaluate(a), pb = ev.evaluate(b);
    if (!pa.ok || !pb.ok) {
      message = "the Jacobian of " + s.name + " could not be formed: " + (pa.ok ? pb.message : pa.message);
      return false;
    }
    for (std::size_t i = 0; i < n; ++i)
      jac(Eigen::Index(i), Eigen::Index(j)) =
          (ev.residual(i, pa.values[i]) - ev.residual(i, pb.values[i])) / (a[j] - b[j]);
  }
  return true;
}

// Over the columns of jac, named by `names` (the constants, then the offsets).
Identifiability diagnose(const Eigen::MatrixXd& jac, const std::vector<std::string>& names, const FitOptions& o) {
  Identifiability id;
  const Eigen::Index p = jac.cols();
  const int n = int(jac.rows());
  const double max_norm = jac.colwise().norm().maxCoeff();
  std::vector<Eigen::Index> active;
  for (Eigen::Index j = 0; j < p; ++j) {
    const double norm = jac.col(j).norm();
    if (!(norm > 1e-12 * max_norm) || norm == 0.0) {
      id.no_effect.push_back(names[std::size_t(j)]);
      id.warnings.push_back(names[std::size_t(j)] +
                            " has no effect on any measurement: these data cannot determine it");
    } else {
      active.push_back(j);
    }
  }
  id.vif.assign(std::size_t(p), std::nullopt);
  if (n < p)
    id.warnings.push_back("fewer measurements (" + std::to_string(n) + ") than fitted parameters (" +
                          std::to_string(p) + ", constants and offsets): the fit is underdetermined");
  if (active.empty()) return id;
  Eigen::MatrixXd a(jac.rows(), Eigen::Index(active.size()));
  for (std::size_t k = 0; k < active.size(); ++k)
    a.col(Eigen::Index(k)) = jac.col(active[k]) / jac.col(active[k]).norm();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  const Eigen::MatrixXd v = svd.matrixV();
  const std::size_t q = active.size();
  // Missing singular values (fewer rows than active columns) are zero.
  std::vector<double> sv(q, 0.0);
  for (Eigen::Index k = 0; k < s.size(); ++k) sv[std::size_t(k)] = s(k);
  id.singular_values = sv;
  const double smax = sv.front();
  const double smin = sv.back();
  const double tiny = 1e-12 * smax;
  if (smin > tiny) id.condition_number = smax / smin;
  for (double x : sv) id.condition_indices.push_back(x > tiny ? smax / x : 1e300);
  // VIF_j = diag((A^T A)^-1) with unit columns, and the variance-decomposition proportions.
  std::vector<double> vif(q, 0.0);
  for (std::size_t j = 0; j < q; ++j)
    for (std::size_t k = 0; k < q; ++k) {
      const double vjk = v(Eigen::Index(j), Eigen::Index(k));
      vif[j] += sv[k] > tiny ? vjk * vjk / (sv[k] * sv[k]) : (std::abs(vjk) > 1e-9 ? 1e300 : 0.0);
    }
  for (std::size_t j = 0; j < q; ++j) {
    if (vif[j] < 1e299) id.vif[std::size_t(active[j])] = vif[j];
    if (vif[j] > o.vif_limit)
      id.warnings.push_back(names[std::size_t(active[j])] + ": variance inflation factor " +
                            (vif[j] < 1e299 ? format_number(vif[j]) : std::string("infinite")) +
                            " (above " + format_number(o.vif_limit) + ")");
  }
  if (id.condition_number && *id.condition_number > o.condition_index_limit)
    id.warnings.push_back("condition number " + format_number(*id.condition_number) + " of the Jacobian (above " +
                          format_number(o.condition_index_limit) + ")");
  if (!id.condition_number)
    id.warnings.push_back("the Jacobian is rank-deficient: some combination of constants has no effect");
  // Belsley, Kuh & Welsch: a singular direction with a high condition index, and the
  // constants whose variance it carries (proportion > 0.5), form a group the data cannot
  // separate. Proportions with an exactly zero singular value count its direction only.
  for (std::size_t k = 0; k < q; ++k) {
    if (id.condition_indices[k] <= o.condition_index_limit) continue;
    std::vector<std::string> group;
    std::vector<double> share;
    for (std::size_t j = 0; j < q; ++j) {
      const double vjk = v(Eigen::Index(j), Eigen::Index(k));
      double pi;
      if (sv[k] > tiny) {
        pi = vif[j] < 1e299 ? (vjk * vjk / (sv[k] * sv[k])) / vif[j] : 0.0;
      } else {
        pi = vjk * vjk > 1e-4 ? 1.0 : 0.0;  // an exact null direction: its members
      }
      if (pi > 0.5) {
        group.push_back(names[std::size_t(active[j])]);
        share.push_back(pi);
      }
    }
    if (group.size() >= 2) {
      std::string names;
      for (std::size_t g = 0; g < group.size(); ++g)
        names += (g ? (g + 1 == group.size() ? " and " : ", ") : "") + group[g];
      std::string shares;
      for (std::size_t g = 0; g < share.size(); ++g) shares += (g ? ", " : "") + format_number(std::round(share[g] * 100) / 100);
      id.warnings.push_back("the data cannot separate " + names + " (condition index " +
                            (id.condition_indices[k] < 1e299 ? format_number(id.condition_indices[k]) : std::string("infinite")) +
                            ", variance proportions " + shares + ")");
      id.inseparable.push_back(std::move(group));
    }
  }
  return id;
}

// Pseudo-inverse of J^T J over the directions with s_k > rcond s_max of the column-scaled
// Jacobian J D^-1 (D the column norms, so that the threshold does not depend on the
// constants' units): (J^T J)^+ = D^-1 ((J D^-1)^T (J D^-1))^+ D^-1. `free_direction` marks each
// constant that takes part in a dropped direction (or has no effect at all: a zero column).
Eigen::MatrixXd normal_pseudo_inverse(const Eigen::MatrixXd& jac, std::vector<bool>& free_direction) {
  const Eigen::Index p = jac.cols();
  free_direction.assign(std::size_t(p), false);
  Eigen::VectorXd d = jac.colwise().norm().transpose();
  const double dmax = p ? d.maxCoeff() : 0.0;
  Eigen::MatrixXd a = jac;
  for (Eigen::Index j = 0; j < p; ++j) {
    if (d(j) > 1e-12 * dmax && d(j) > 0.0) {
      a.col(j) /= d(j);
    } else {
      a.col(j).setZero();  // no effect: outside every kept direction
      d(j) = 1.0;
    }
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  const Eigen::MatrixXd v = svd.matrixV();
  const double smax = s.size() ? s(0) : 0.0;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(p, p);
  for (Eigen::Index k = 0; k < p; ++k) {
    const double sk = k < s.size() ? s(k) : 0.0;
    if (smax > 0.0 && sk > 1e-8 * smax) {
      c += v.col(k) * v.col(k).transpose() / (sk * sk);
    } else {
      for (Eigen::Index j = 0; j < p; ++j)
        if (std::abs(v(j, k)) > 1e-6) free_direction[std::size_t(j)] = true;
    }
  }
  const Eigen::VectorXd dinv = d.cwiseInverse();
  return dinv.asDiagonal() * c * dinv.asDiagonal();
}

}  // namespace

FitResult fit(const Problem& problem, const FitOptions& options, const std::string& source) {
  check_problem(problem, options, source);
  const auto t0 = Clock::now();
  FitOptions o = options;
  const std::size_t p = problem.constants.size(), n = problem.measurements.size(), q = problem.offsets.size();
  // BOBYQA needs two variables or more; Subplex is its derivative-free stand-in for one.
  if (p < 2 && o.local_algorithm == "LN_BOBYQA") o.local_algorithm = "LN_SBPLX";
  Evaluator ev(problem, o);
  FitResult r;
  r.measurements = int(n);
  const std::vector<char> all;

  std::vector<double> start(p);
  for (std::size_t j = 0; j < p; ++j) start[j] = problem.constants[j].start;
  r.start_prediction = ev.evaluate(start);
  r.objective_start = ev.objective_without_offsets(r.start_prediction, all);
  r.objective_start_offsets = ev.objective(r.start_prediction, all);

  // Global stage, then local polishes from the global optimum, the start and random points.
  std::vector<std::vector<double>> starts;
  if (o.global_algorithm != "none") {
    StageResult g = run_stage(ev, problem, o, all, "global", o.global_algorithm, start,
                              o.global_evaluations, o.seed);
    starts.push_back(g.theta);
    r.stages.push_back(std::move(g));
  }
  starts.push_back(start);
  std::mt19937_64 rng(o.seed);
  for (int k = 1; k < o.multistart; ++k) {
    std::vector<double> s(p);
    for (std::size_t j = 0; j < p; ++j) {
      // Uniform in the box from the raw 64-bit draws (portable, unlike the distributions).
      const double u = double(rng() >> 11) * 0x1.0p-53;
      s[j] = problem.constants[j].lower + u * (problem.constants[j].upper - problem.constants[j].lower);
    }
    starts.push_back(std::move(s));
  }
  std::vector<double> best = start;
  double best_f = r.objective_start_offsets;  // what the stages minimise (offsets eliminated)
  std::optional<std::size_t> best_stage;       // index into r.stages of the stage that found it
  for (std::size_t k = 0; k < starts.size(); ++k) {
    StageResult l = run_stage(ev, problem, o, all, "local " + std::to_string(k + 1) + "/" + std::to_string(starts.size()),
                              o.local_algorithm, starts[k], o.local_evaluations, o.seed + k + 1);
    l.stage = "local";
    if (l.objective < best_f) {
      best_f = l.objective;
      best = l.theta;
      best_stage = r.stages.size();
    }
    r.stages.push_back(std::move(l));
  }
  for (std::size_t k = 0; k < r.stages.size(); ++k)
    if (r.stages[k].stage == "global" && r.stages[k].objective < best_f) {
      best_f = r.stages[k].objective;
      best = r.stages[k].theta;
      best_stage = k;
    }
  r.theta = best;
  r.fit_prediction = ev.evaluate(best);
  r.objective_fit = ev.objective(r.fit_prediction, all);
  // Offsets are undefined where the model failed: NaN, written as null, never as 0.
  const Eigen::VectorXd beta = r.fit_prediction.ok
                                   ? ev.offsets(r.fit_prediction, all)
                                   : Eigen::VectorXd::Constant(Eigen::Index(q), std::numeric_limits<double>::quiet_NaN());
  r.fit_offset = ev.offset_terms(beta);

  for (std::size_t j = 0; j < p; ++j) {
    const ConstantSpec& c = problem.constants[j];
    ConstantResult cr;
    cr.name = c.name;
    cr.start = c.start;
    cr.value = best[j];
    cr.lower = c.lower;
    cr.upper = c.upper;
    const double tol = 1e-6 * (c.upper - c.lower);
    cr.at_bound = best[j] - c.lower <= tol || c.upper - best[j] <= tol;
    r.constants.push_back(cr);
  }
  for (std::size_t k = 0; k < q; ++k) {
    ConstantResult cr;
    cr.name = problem.offsets[k].name;
    cr.start = 0.0;
    cr.value = beta(Eigen::Index(k));
    cr.lower = -std::numeric_limits<double>::infinity();
    cr.upper = std::numeric_limits<double>::infinity();
    r.offsets.push_back(cr);
  }
  auto finish = [&]() {
    ev.save();
    r.evaluations = ev.evaluations();
    r.cached_evaluations = ev.cached();
    r.failed_evaluations = ev.failed();
    r.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
  };
  if (!r.fit_prediction.ok) {
    r.status = "failed";
    r.message = "no evaluation of the model succeeded: " +
                (ev.failure_message().empty() ? r.fit_prediction.message : ev.failure_message());
    return finish();
  }

  // Statistics at the optimum, over the constants and the offsets together: the Jacobian
  // of r(theta, beta) has the constants' columns (differences at fixed offsets) and the
  // offsets' exact columns, so that the intervals account for the offsets.
  std::string jac_message;
  Eigen::MatrixXd jac_constants;
  if (!residual_jacobian(ev, problem, o, best, jac_constants, jac_message)) {
    r.status = "failed";
    r.message = jac_message;
    return finish();
  }
  const std::size_t m = p + q;  // fitted parameters
  r.jacobian.resize(Eigen::Index(n), Eigen::Index(m));
  r.jacobian.leftCols(Eigen::Index(p)) = jac_constants;
  r.jacobian.rightCols(Eigen::Index(q)) = ev.offset_columns();
  std::vector<std::string> names;
  for (const ConstantSpec& c : problem.constants) names.push_back(c.name);
  for (const OffsetSpec& off : problem.offsets) names.push_back(off.name);
  r.identifiability = diagnose(r.jacobian, names, o);
  for (ConstantResult& cr : r.constants)
    cr.no_effect = std::find(r.identifiability.no_effect.begin(), r.identifiability.no_effect.end(), cr.name) !=
                   r.identifiability.no_effect.end();
  // A constant with no effect on any measurement is not fitted (it keeps its start,
  // calibrated_theta) and uses no degree of freedom.
  int unfitted = 0;
  for (const ConstantResult& cr : r.constants) unfitted += cr.no_effect ? 1 : 0;
  r.degrees_of_freedom = int(n) - int(m) + unfitted - problem.nuisance_parameters;
  r.reduced_chi2 = r.degrees_of_freedom > 0 ? r.objective_fit / r.degrees_of_freedom : 0.0;
  r.interval_basis = o.interval_basis == "auto" ? (r.degrees_of_freedom > 0 ? "residual" : "stated") : o.interval_basis;
  if (r.interval_basis == "residual" && r.degrees_of_freedom <= 0) r.interval_basis = "stated";
  const double scale = r.interval_basis == "residual" ? r.reduced_chi2 : 1.0;
  r.interval_quantile = r.interval_basis == "residual" ? student_t_975(r.degrees_of_freedom) : student_t_975(0);
  std::vector<bool> free_direction;
  const Eigen::MatrixXd inv = normal_pseudo_inverse(r.jacobian, free_direction);
  r.covariance = scale * inv;
  // Correlated errors within clusters (time-series segments): the cluster-robust sandwich.
  if (std::any_of(problem.measurements.begin(), problem.measurements.end(),
                  [](const Measurement& x) { return x.cluster >= 0; })) {
    std::map<int, Eigen::VectorXd> score;  // g_c = J_c^T r_c
    int singles = 0;
    Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(Eigen::Index(m), Eigen::Index(m));
    for (std::size_t i = 0; i < n; ++i) {
      const double res = ev.residual(i, r.fit_prediction.values[i] + r.fit_offset[i]);
      const Eigen::VectorXd g = r.jacobian.row(Eigen::Index(i)).transpose() * res;
      const int c = problem.measurements[i].cluster;
      if (c < 0) {
        meat += g * g.transpose();
        ++singles;
      } else {
        auto [it, fresh] = score.try_emplace(c, Eigen::VectorXd::Zero(Eigen::Index(m)));
        it->second += g;
      }
    }
    for (const auto& [c, g] : score) meat += g * g.transpose();
    const int clusters = int(score.size()) + singles;
    const int fitted = int(m) - unfitted + problem.nuisance_parameters;
    if (clusters >= 2 && int(n) > fitted) {
      const double factor = double(clusters) / (clusters - 1) * double(n - 1) / double(int(n) - fitted);
      r.covariance = factor * inv * meat * inv;
      r.interval_basis = "clustered";
      r.clusters = clusters;
      r.interval_quantile = student_t_975(clusters - 1);
    }
  }
  for (std::size_t j = 0; j < m; ++j) {
    ConstantResult& cr = j < p ? r.constants[j] : r.offsets[j - p];
    cr.identifiable = !free_direction[j];
    if (!cr.identifiable) {
      r.covariance.row(Eigen::Index(j)).setZero();
      r.covariance.col(Eigen::Index(j)).setZero();
      continue;
    }
    const double se = std::sqrt(std::max(0.0, r.covariance(Eigen::Index(j), Eigen::Index(j))));
    if (!std::isfinite(se)) continue;
    cr.standard_error = se;
    cr.interval_low = cr.value - r.interval_quantile * se;
    cr.interval_high = cr.value + r.interval_quantile * se;
  }
  auto parameter = [&](std::size_t j) -> const ConstantResult& { return j < p ? r.constants[j] : r.offsets[j - p]; };
  r.correlation.assign(m, std::vector<std::optional<double>>(m));
  for (std::size_t j = 0; j < m; ++j)
    for (std::size_t k = 0; k < m; ++k) {
      const double cjj = r.covariance(Eigen::Index(j), Eigen::Index(j)), ckk = r.covariance(Eigen::Index(k), Eigen::Index(k));
      if (cjj > 0 && ckk > 0 && parameter(j).identifiable && parameter(k).identifiable)
        r.correlation[j][k] = r.covariance(Eigen::Index(j), Eigen::Index(k)) / std::sqrt(cjj * ckk);
    }
  for (std::size_t j = 0; j < p; ++j)
    if (r.constants[j].at_bound)
      r.identifiability.warnings.push_back(r.constants[j].name + " ended at a bound (" + format_number(r.constants[j].value) +
                                           "): its interval is that of the unconstrained linearisation");

  // Leave-one-out cross-validation over the groups.
  r.cross_validation_method = o.cross_validation;
  if (o.cross_validation != "none" && problem.groups.size() >= 2) {
    for (std::size_t g = 0; g < problem.groups.size(); ++g) {
      CrossValidationCase cv;
      cv.group = problem.groups[g];
      std::vector<char> mask(n, 1);
      std::size_t kept = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (problem.measurements[i].group == int(g)) {
          mask[i] = 0;
          cv.measurements.push_back(i);
        } else {
          ++kept;
        }
      }
      if (cv.measurements.empty()) continue;
      if (kept == 0) {
        cv.message = "no measurements left without this case";
        r.cross_validation.push_back(std::move(cv));
        continue;
      }
      if (o.cross_validation == "refit") {
        StageResult s = run_stage(ev, problem, o, mask, "leave out " + cv.group, o.local_algorithm, best,
                                  o.cross_validation_evaluations, o.seed);
        s.stage = "cross-validation";
        cv.theta = s.theta;
        const Prediction pr = ev.evaluate(cv.theta);
        cv.ok = pr.ok;
        cv.message = pr.ok ? s.outcome : pr.message;
        // The offsets without the case, from the rows kept; they predict the left-out rows too.
        const Eigen::VectorXd b =
            pr.ok ? ev.offsets(pr, mask)
                  : Eigen::VectorXd::Constant(Eigen::Index(q), std::numeric_limits<double>::quiet_NaN());
        cv.offsets.assign(b.data(), b.data() + b.size());
        const std::vector<double> terms = ev.offset_terms(b);
        for (std::size_t i : cv.measurements) cv.predicted.push_back(pr.values[i] + terms[i]);
        r.stages.push_back(std::move(s));
      } else {
        // One Gauss-Newton step from the optimum for the reduced problem:
        // delta = -(J_-g^T J_-g)^+ J_-g^T r_-g, then the left-out rows linearly.
        Eigen::MatrixXd jr = r.jacobian;
        Eigen::VectorXd res = Eigen::VectorXd::Zero(Eigen::Index(n));
        for (std::size_t i = 0; i < n; ++i)
          res(Eigen::Index(i)) = ev.residual(i, r.fit_prediction.values[i] + r.fit_offset[i]);
        Eigen::VectorXd rr = res;
        for (std::size_t i : cv.measurements) {
          jr.row(Eigen::Index(i)).setZero();
          rr(Eigen::Index(i)) = 0.0;
        }
        std::vector<bool> unused;
        const Eigen::MatrixXd h = normal_pseudo_inverse(jr, unused);
        const Eigen::VectorXd delta = -h * (jr.transpose() * rr);
        cv.theta = best;
        for (std::size_t j = 0; j < p; ++j)
          cv.theta[j] = std::clamp(best[j] + delta(Eigen::Index(j)), problem.constants[j].lower, problem.constants[j].upper);
        Eigen::VectorXd d = Eigen::VectorXd::Zero(Eigen::Index(m));
        for (std::size_t j = 0; j < p; ++j) d(Eigen::Index(j)) = cv.theta[j] - best[j];
        for (std::size_t k = 0; k < q; ++k) {
          d(Eigen::Index(p + k)) = delta(Eigen::Index(p + k));
          cv.offsets.push_back(beta(Eigen::Index(k)) + delta(Eigen::Index(p + k)));
        }
        for (std::size_t i : cv.measurements) {
          const Measurement& m = problem.measurements[i];
          const double ri = res(Eigen::Index(i)) + r.jacobian.row(Eigen::Index(i)).dot(d);
          cv.predicted.push_back(m.measured + ri * m.uncertainty / m.weight);
        }
        cv.ok = true;
        cv.message = "linearized";
      }
      r.cross_validation.push_back(std::move(cv));
    }
  }
  // The status says what the optimiser did (FitResult::status): "converged" only where the
  // stage that found the optimum, and every refit, met its tolerance.
  std::vector<std::string> budget, other;
  auto judge = [&](const StageResult& s, const std::string& what) {
    if (s.converged) return;
    (s.outcome == "evaluation budget used" ? budget : other)
        .push_back(what + " (" + s.label + ", " + s.algorithm + ", " + std::to_string(s.evaluations) + " evaluations: " + s.outcome + ")");
  };
  if (best_stage) {
    const StageResult& s = r.stages[*best_stage];
    judge(s, s.stage == "global" ? "the optimum is the global stage's, which no local stage improved and which has no "
                                   "tolerance"
                                 : "the local stage that found the optimum");
  } else {
    // No stage improved on the start: it is the optimum as far as the stages saw, converged
    // if a local stage met its tolerance about it, and judged by the first local stage if none did.
    const StageResult* judged = nullptr;
    for (const StageResult& s : r.stages)
      if (s.stage == "local" && (judged == nullptr || (s.converged && !judged->converged))) judged = &s;
    if (judged != nullptr) judge(*judged, "no stage improved on the start, and the local stage");
  }
  for (const StageResult& s : r.stages)
    if (s.stage == "cross-validation") judge(s, "the leave-one-out refit");
  r.status = other.empty() ? (budget.empty() ? "converged" : "budget_exhausted") : "not_converged";
  for (const std::string& b : budget)
    r.warnings.push_back(b + ": the evaluation budget ran out before the tolerance (xtol_rel " + format_number(o.xtol_rel) +
                         ") was met; raise it (optimizer.local_evaluations, statistics.cross_validation_evaluations)" +
                         (o.accept_budget_exhausted ? " (the campaign accepts this)" : ""));
  for (const std::string& b : other) r.warnings.push_back(b + ": stopped before its tolerance was met");
  if (ev.failed() > 0)
    r.message = std::to_string(ev.failed()) + " evaluations failed and were penalised; the first: " + ev.failure_message();
  return finish();
}

std::vector<double> calibrated_theta(const FitResult& result) {
  std::vector<double> theta = result.theta;
  for (std::size_t k = 0; k < theta.size() && k < result.constants.size(); ++k)
    if (result.constants[k].no_effect) theta[k] = result.constants[k].start;
  return theta;
}

}  // namespace dissel::calibration
