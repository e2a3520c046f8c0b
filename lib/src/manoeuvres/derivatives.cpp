#include "dissel/manoeuvres/derivatives.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "dissel/manoeuvres/manoeuvres.h"

namespace dissel {
namespace {

constexpr double kDegree = M_PI / 180.0;

// Least squares A c = b with the standard errors sqrt(diag((A'A)^-1) s^2), s^2 the residual
// variance with n - p degrees of freedom.
void fit(const Eigen::MatrixXd& a, const Eigen::VectorXd& b, const std::vector<std::string>& names,
         std::vector<Derivative>& out, double& rms) {
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < a.cols()) throw std::invalid_argument("the drift and yaw-rate grid cannot separate the derivatives");
  const Eigen::VectorXd c = qr.solve(b);
  const Eigen::VectorXd res = a * c - b;
  rms = std::sqrt(res.squaredNorm() / double(res.size()));
  const double dof = double(a.rows() - a.cols());
  const double s2 = dof > 0 ? res.squaredNorm() / dof : 0.0;
  const Eigen::MatrixXd cov = (a.transpose() * a).inverse() * s2;
  for (Eigen::Index i = 0; i < c.size(); ++i)
    out.push_back({names[std::size_t(i)], c(i), std::sqrt(std::max(0.0, cov(i, i)))});
}

}  // namespace

DerivativeTestResult virtual_captive_derivatives(const SimulationModel& model,
                                                 const ModelParameters<double>& params,
                                                 const DerivativeTestOptions& o) {
  if (!(o.speed_m_s > 0.0)) throw std::invalid_argument("the towing speed must be positive");
  const double rho = model.ship.water.density_kg_m3;
  const double lpp = model.ship.particulars.length_pp_m;
  const double draft = model.ship.particulars.draft_m;
  const double x_mid = 0.5 * lpp;
  const double x_g = model.cog_hull_m.x();
  const double u_ref = o.speed_m_s;
  const double q_force = 0.5 * rho * lpp * draft * u_ref * u_ref;

  DerivativeTestResult out;
  out.m_x_nd = model.added_mass(0, 0) / (0.5 * rho * lpp * lpp * draft);
  out.m_y_nd = model.added_mass(1, 1) / (0.5 * rho * lpp * lpp * draft);
  // J_z at midships: with v_G = v_m - d r (d = x_m - x_G), A66_m = A66_G - 2 d A26_G + d^2 A22.
  const double d = x_mid - x_g;
  const Matrix6d& a = model.added_mass;
  out.j_z_nd = (a(5, 5) - 2.0 * d * a(1, 5) + d * d * a(1, 1)) / (0.5 * rho * std::pow(lpp, 4) * draft);

  // Both signs of each drift and yaw rate; (0, 0) once.
  std::vector<std::pair<double, double>> grid;  // (v', r') in dissel's signs
  for (double b : o.drift_deg)
    for (double r : o.yaw_rate_nd)
      for (int sb : {1, -1})
        for (int sr : {1, -1}) {
          if ((b == 0.0 && sb < 0) || (r == 0.0 && sr < 0)) continue;
          grid.emplace_back(sb * b * kDegree, sr * r);
        }
  const Eigen::Index n = Eigen::Index(grid.size());
  Eigen::MatrixXd ay(n, 6), ax(n, 5);
  Eigen::VectorXd by(n), bn(n), bx(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double beta = grid[std::size_t(i)].first, r_nd = grid[std::size_t(i)].second;
    // Midships moves at U with drift beta (dissel: v to port, beta = atan2(v, u)).
    const double u = u_ref * std::cos(beta), v_mid = u_ref * std::sin(beta);
    const double r = r_nd * u_ref / lpp;
    const double v_g = v_mid + r * (x_g - x_mid);  // v_G = v_m + r (x_G - x_m)
    CaptiveCondition c;
    c.speed_m_s = std::hypot(u, v_g);
    c.drift_rad = std::atan2(v_g, u);
    c.yaw_rate_rad_s = r;
    c.rudder_rad = o.rudder_rad;
    c.propeller_rps = o.propeller_rps;
    if (o.hull_only && !c.propeller_rps) c.propeller_rps = 0.0;  // the hull's force has none of it
    const CaptiveForces f = captive_forces(model, params, c);
    out.propeller_rps = f.propeller_rps;
    Wrench<double> w = f.hull;
    if (!o.hull_only) {
      w += f.rudders;
      w += f.propellers;
    }
    const double fx = w.force.x(), fy = w.force.y();
    const double n_mid = w.moment.z() + (x_g - x_mid) * fy;  // N_m = N_G + (x_G - x_m) Y
    const double vp = v_mid / u_ref, up = u / u_ref;
    // MMG's hull forces leave out the steady inertia terms of the added mass.
    by(i) = fy / q_force + out.m_x_nd * up * r_nd;
    bn(i) = n_mid / (q_force * lpp);
    bx(i) = fx / q_force - out.m_y_nd * vp * r_nd;
    ay.row(i) << vp, r_nd, vp * vp * vp, vp * vp * r_nd, vp * r_nd * r_nd, r_nd * r_nd * r_nd;
    ax.row(i) << -1.0, vp * vp, vp * r_nd, r_nd * r_nd, vp * vp * vp * vp;
  }
  out.runs = int(n);
  fit(ay, by, {"Y'v", "Y'r", "Y'vvv", "Y'vvr", "Y'vrr", "Y'rrr"}, out.derivatives, out.rms_y);
  fit(ay, bn, {"N'v", "N'r", "N'vvv", "N'vvr", "N'vrr", "N'rrr"}, out.derivatives, out.rms_n);
  fit(ax, bx, {"R'0", "X'vv", "X'vr", "X'rr", "X'vvvv"}, out.derivatives, out.rms_x);
  return out;
}

}  // namespace dissel
