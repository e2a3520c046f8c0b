// The convergence tables of docs/convergence.md, from one program: every closed-form check of
// the potential-flow hull hydrodynamics (issue 4) over a sequence of meshes, with the value,
// its reference, the relative error, the observed order of convergence between successive
// meshes and the solve time, printed as markdown. The references are computed here from their
// closed forms (methods.md) or by an independent quadrature; none is typed in.
//
// Run (Release; 2.5 to 3 minutes on one core of the development machine):
//   build/bin/convergence_tables                       every case
//   build/bin/convergence_tables sphere wing           only the named cases
// Cases: sphere, spheroid, wing, wigley-hydrostatics, wigley-michell, wigley-panel,
// wigley-double-body, 5514-double-body (not in the default run: about 3 minutes).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "dissel/core/frames.h"
#include "dissel/core/ship.h"
#include "dissel/dynamics/model.h"
#include "dissel/io/ship_file.h"
#include "dissel/geometry/hydrostatics.h"
#include "dissel/geometry/mesh.h"
#include "dissel/geometry/wigley.h"
#include "dissel/hydro/double_body.h"
#include "dissel/hydro/kelvin.h"
#include "dissel/hydro/lifting_surface.h"
#include "dissel/hydro/michell.h"
#include "dissel/hydro/panel_method.h"
#include "support/test_bodies.h"

namespace dissel {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRho = 1025.0;

// ---------------------------------------------------------------------------------------
// Formatting and the observed order

// Numbers as the docs write them: a leading minus sign is U+2212, not a hyphen.
std::string typeset(const char* text) {
  std::string out = text;
  if (!out.empty() && out[0] == '-') out.replace(0, 1, "\u2212");
  return out;
}
std::string format(const char* spec, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, spec, value);
  return typeset(buffer);
}
std::string fixed(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return typeset(buffer);
}
std::string percent(double relative, int digits = 2) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%+.*f %%", digits, 100.0 * relative);
  return typeset(buffer);
}
std::string sci(double value) { return format("%+.1e", value); }
std::string seconds(double s) { return s < 0.1 ? fixed(s, 3) : fixed(s, 2); }

// A markdown table: the first column left-aligned, the others right-aligned.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  void print() const {
    print_row(header_);
    std::string rule = "|";
    for (std::size_t i = 0; i < header_.size(); ++i) rule += i == 0 ? "---|" : "---:|";
    std::printf("%s\n", rule.c_str());
    for (const auto& row : rows_) print_row(row);
    std::printf("\n");
  }

 private:
  static void print_row(const std::vector<std::string>& cells) {
    std::string line = "|";
    for (const auto& c : cells) line += " " + c + " |";
    std::printf("%s\n", line.c_str());
  }
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

// Observed order p between two meshes of spacing h1 > h2 with errors e1, e2 against an exact
// reference (e ~ C h^p). Not defined when the error changes sign: the mesh then crossed the
// reference, and |e| says nothing about the rate.
std::string observed_order(double e1, double e2, double h1, double h2) {
  if (e1 == 0.0 || e2 == 0.0) return "–";
  if ((e1 > 0.0) != (e2 > 0.0)) return "sign change";
  return fixed(std::log(std::abs(e1 / e2)) / std::log(h1 / h2), 2);
}

// The order p and the extrapolated limit from three solutions f1, f2, f3 on spacings
// h1 > h2 > h3 when there is no exact reference: f = f_inf + C h^p gives
// (f2 - f1) / (f3 - f2) = (h1^p - h2^p) / (h2^p - h3^p), solved for p by bisection (the right
// side increases with p). Not valid when the differences change sign (no monotone
// convergence) or p falls outside [0.1, 4]: none of these schemes is better than second order,
// so a larger p means that the three meshes are not yet in the asymptotic range (the change
// between the last two happens to be small), and the extrapolation would mislead.
struct Richardson {
  bool valid = false;
  std::string why;  // when not valid: "not monotone" or "not asymptotic"
  double order = 0.0, limit = 0.0;
  std::string order_text() const { return valid ? fixed(order, 2) : why; }
};
Richardson richardson(double f1, double f2, double f3, double h1, double h2, double h3) {
  Richardson r;
  const double d12 = f2 - f1, d23 = f3 - f2;
  r.why = "not monotone";
  if (d12 == 0.0 || d23 == 0.0 || (d12 > 0.0) != (d23 > 0.0)) return r;
  r.why = "not asymptotic";
  const double ratio = d12 / d23;
  auto g = [&](double p) {
    return (std::pow(h1, p) - std::pow(h2, p)) / (std::pow(h2, p) - std::pow(h3, p));
  };
  double lo = 0.1, hi = 4.0;
  if (ratio < g(lo) || ratio > g(hi)) return r;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) < ratio ? lo : hi) = mid;
  }
  r.valid = true;
  r.order = 0.5 * (lo + hi);
  r.limit = f3 + d23 / (std::pow(h2 / h3, r.order) - 1.0);
  return r;
}

template <class F>
double timed(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Gauss-Legendre nodes and weights on [-1, 1], by Newton's method on P_n.
struct GaussRule {
  std::vector<double> x, w;
};
GaussRule gauss_legendre(int n) {
  GaussRule rule;
  for (int i = 1; i <= n; ++i) {
    double z = std::cos(kPi * (i - 0.25) / (n + 0.5)), dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1.0);
      const double step = p1 / dp;
      z -= step;
      if (std::abs(step) < 1e-16) break;
    }
    rule.x.push_back(z);
    rule.w.push_back(2.0 / ((1.0 - z * z) * dp * dp));
  }
  return rule;
}

// Composite Gauss-Legendre of f on [a, b] with `panels` equal panels.
double integrate(const std::function<double(double)>& f, double a, double b, int panels,
                 const GaussRule& rule) {
  double sum = 0.0;
  const double h = (b - a) / panels;
  for (int p = 0; p < panels; ++p) {
    const double mid = a + (p + 0.5) * h;
    for (std::size_t i = 0; i < rule.x.size(); ++i) sum += rule.w[i] * f(mid + 0.5 * h * rule.x[i]);
  }
  return 0.5 * h * sum;
}

// ---------------------------------------------------------------------------------------
// 1. Sphere in infinite fluid

void sphere_case() {
  std::printf("## Sphere, radius 1 m, infinite fluid: A11 = A22 = A33 against 1/2 rho V\n\n");
  const double radius = 1.0;
  const double volume = 4.0 / 3.0 * kPi * radius * radius * radius;
  std::printf(
      "Reference: A/(rho V) = 0.5 (V = 4/3 pi a^3 = %.6f m^3). Icosphere, h halves per level.\n"
      "Direct: Green's identity (the default); source: Hess & Smith with the curvature correction;\n"
      "plain: Hess & Smith without it.\n\n",
      volume);
  Table table({"panels (level)", "direct A/(ρV) (ref. 0.5)", "direct vs ½ρV", "order", "direct vs ½ρV_mesh",
               "order", "source vs ½ρV", "order", "plain source vs ½ρV", "order", "V_mesh/V − 1",
               "direct solve (s)", "source solve (s)"});
  double e[4] = {0, 0, 0, 0}, h_prev = 0.0;
  for (int level = 1; level <= 4; ++level) {
    const TriangleMesh mesh = test::make_icosphere(radius, level);
    const double v_mesh = signed_volume(mesh);
    PanelSolution direct, corrected, plain;
    PanelOptions source_options, plain_options;
    source_options.formulation = plain_options.formulation = PanelFormulation::kSource;
    plain_options.curvature_correction = false;
    const double t = timed([&] { direct = solve_radiation(mesh, Eigen::Vector3d::Zero()); });
    const double t_source = timed([&] { corrected = solve_radiation(mesh, Eigen::Vector3d::Zero(), source_options); });
    plain = solve_radiation(mesh, Eigen::Vector3d::Zero(), plain_options);
    const double ad = added_mass(mesh, direct, kRho).diagonal().head<3>().mean();
    const double a = added_mass(mesh, corrected, kRho).diagonal().head<3>().mean();
    const double ap = added_mass(mesh, plain, kRho).diagonal().head<3>().mean();
    const double now[4] = {ad / (0.5 * kRho * volume) - 1.0, ad / (0.5 * kRho * v_mesh) - 1.0,
                           a / (0.5 * kRho * volume) - 1.0, ap / (0.5 * kRho * volume) - 1.0};
    const double h = std::pow(0.5, level);
    std::vector<std::string> row = {
        std::to_string(mesh.triangles.size()) + " (" + std::to_string(level) + ")",
        fixed(ad / (kRho * volume), 5)};
    for (int i = 0; i < 4; ++i) {
      row.push_back(percent(now[i], i == 0 ? 3 : 2));
      row.push_back(level == 1 ? "–" : observed_order(e[i], now[i], h_prev, h));
      e[i] = now[i];
    }
    row.push_back(percent(v_mesh / volume - 1.0));
    row.push_back(seconds(t));
    row.push_back(seconds(t_source));
    table.add(row);
    h_prev = h;
    std::fflush(stdout);
  }
  table.print();

  std::printf(
      "### Latitude-longitude sphere (Capytaine's mesh_sphere), direct formulation\n\n"
      "bands x sectors from pole to pole; the coplanar pairs merged into quadrilaterals (the\n"
      "default), and the same facets solved as triangles. h ~ 1/bands.\n\n");
  Table uv({"bands × sectors (facets)", "quad panels", "A/(ρV)", "error vs ½ρV", "order", "V_mesh/V − 1",
            "solve (s)", "as triangles: error", "order", "solve (s)"});
  struct Grid {
    int bands, sectors;
  };
  double eq = 0.0, et = 0.0;
  h_prev = 0.0;
  bool first = true;
  for (const Grid g : {Grid{16, 32}, Grid{23, 45}, Grid{32, 64}, Grid{45, 90}}) {
    const TriangleMesh mesh = test::make_uv_sphere(radius, g.bands, g.sectors);
    PanelSolution quads, triangles;
    PanelOptions unmerged;
    unmerged.merge_coplanar_pairs = false;
    const double tq = timed([&] { quads = solve_radiation(mesh, Eigen::Vector3d::Zero()); });
    const double tt = timed([&] { triangles = solve_radiation(mesh, Eigen::Vector3d::Zero(), unmerged); });
    const double aq = added_mass(mesh, quads, kRho)(0, 0), at = added_mass(mesh, triangles, kRho)(0, 0);
    const double nq = aq / (0.5 * kRho * volume) - 1.0, nt = at / (0.5 * kRho * volume) - 1.0;
    const double h = 1.0 / g.bands;
    uv.add({std::to_string(g.bands) + " × " + std::to_string(g.sectors) + " (" + std::to_string(mesh.triangles.size()) + ")",
            std::to_string(quads.unknowns), fixed(aq / (kRho * volume), 5), percent(nq, 3),
            first ? "–" : observed_order(eq, nq, h_prev, h), percent(signed_volume(mesh) / volume - 1.0), seconds(tq),
            percent(nt, 3), first ? "–" : observed_order(et, nt, h_prev, h), seconds(tt)});
    eq = nq, et = nt, h_prev = h, first = false;
    std::fflush(stdout);
  }
  uv.print();
}

// ---------------------------------------------------------------------------------------
// 2. Prolate spheroid a/b = 6: Lamb's k1, k2, k' and the Munk moment in drift

void spheroid_case() {
  const double a = 6.0, b = 1.0;
  const test::SpheroidCoefficients k = test::lamb_coefficients(a, b);
  const double volume = 4.0 / 3.0 * kPi * a * b * b;
  const double inertia = volume * (a * a + b * b) / 5.0;
  std::printf("## Prolate spheroid a/b = 6 (a = 6 m, b = 1 m), infinite fluid\n\n");
  std::printf("Lamb (methods.md closed forms): k1 = %.6f, k2 = %.6f, k' = %.6f, k2 - k1 = %.6f.\n",
              k.k1, k.k2, k.k_prime, k.k2 - k.k1);
  std::printf(
      "Mesh family: stations x sectors = 5n/3 x n (make_prolate_spheroid), h ~ 1/sectors.\n\n");
  struct Mesh {
    int stations, sectors;
  };
  const std::vector<Mesh> meshes = {{20, 12}, {30, 18}, {40, 24}, {50, 30}, {60, 36}, {70, 42}, {80, 48}};
  Table lamb({"panels (st × sec)", "k1 (ref. " + fixed(k.k1, 6) + ")", "error", "order",
              "k2 (ref. " + fixed(k.k2, 6) + ")", "error", "order",
              "k′ from A66 (ref. " + fixed(k.k_prime, 6) + ")", "error", "order", "V_mesh/V − 1",
              "solve (s)"});
  Table own_volume(
      {"panels (st × sec)", "k1 error", "order", "k2 error", "order", "k′ error", "order"});
  Table source({"facets (st × sec)", "k1 error", "order", "k2 error", "order", "k′ error", "order", "solve (s)"});
  std::vector<double> prev_source(3, 0.0);
  Table munk({"panels (st × sec)",
              "(A22 − A11)/(ρV) (ref. k2 − k1 = " + fixed(k.k2 - k.k1, 6) + ")", "error", "order",
              "N/(−ρV u v) from the pressure (same ref.)", "error", "order", "‖F‖/(½ρU²V^⅔)",
              "double-body solve (s)"});
  // Drift of 10 degrees at 1 m/s: N = -(m22 - m11) u v (methods.md, "Munk moment").
  const double beta = 10.0 * kPi / 180.0, u = std::cos(beta), v = std::sin(beta);
  std::vector<double> prev(8, 0.0);
  double h_prev = 0.0;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const TriangleMesh mesh =
        test::make_prolate_spheroid(a, b, meshes[m].stations, meshes[m].sectors);
    PanelSolution solution, source_solution;
    const double t = timed([&] { solution = solve_radiation(mesh, Eigen::Vector3d::Zero()); });
    PanelOptions source_options;
    source_options.formulation = PanelFormulation::kSource;
    source_options.merge_coplanar_pairs = false;  // on the facets, as the double body
    const double t_source =
        timed([&] { source_solution = solve_radiation(mesh, Eigen::Vector3d::Zero(), source_options); });
    const Eigen::Matrix<double, 6, 6> as = added_mass(mesh, source_solution, kRho);
    const double now_source[3] = {as(0, 0) / (kRho * volume) / k.k1 - 1.0, as(1, 1) / (kRho * volume) / k.k2 - 1.0,
                                  as(5, 5) / (kRho * inertia) / k.k_prime - 1.0};
    const Eigen::Matrix<double, 6, 6> am = added_mass(mesh, solution, kRho);
    const double k1 = am(0, 0) / (kRho * volume), k2 = am(1, 1) / (kRho * volume);
    const double kp = am(5, 5) / (kRho * inertia), dk = (am(1, 1) - am(0, 0)) / (kRho * volume);

    // The Munk moment by pressure integration: the double body of the lower half (axis in
    // the waterplane) is the whole spheroid, mirrored; steady Bernoulli in the body frame,
    // p - p_inf = rho/2 (|U|^2 - |grad phi - U|^2), force -p n dA on the body (n outward).
    DoubleBodyOptions options;
    options.threads = 1;
    DoubleBody body;
    const double t_db = timed([&] {
      body = solve_double_body(mesh, Placement<double>{}, Eigen::Vector3d::Zero(), kRho, options);
    });
    const Eigen::Vector3d U(u, v, 0.0);
    Eigen::Vector3d force = Eigen::Vector3d::Zero();
    double yaw = 0.0;
    for (std::size_t p = 0; p < body.panels.size(); ++p) {
      const Eigen::Vector3d q = u * body.velocity[p].col(0) + v * body.velocity[p].col(1) - U;
      const double pressure = 0.5 * kRho * (U.squaredNorm() - q.squaredNorm());
      force -= pressure * body.areas[p] * body.normals[p];
      yaw -= pressure * body.areas[p] * body.centroids[p].cross(body.normals[p]).z();
    }
    // The upper half mirrors the lower: x and y forces and the yaw moment double.
    const double n_full = 2.0 * yaw, f_full = 2.0 * force.head<2>().norm();
    const double n_coefficient = n_full / (-kRho * volume * u * v);

    // The same coefficients against the mesh's own (inscribed, smaller) volume, k rho V_mesh,
    // which takes the volume deficit out of the comparison (k' with V_mesh (a^2 + b^2) / 5).
    const double volume_ratio = signed_volume(mesh) / volume;
    const double now[8] = {k1 / k.k1 - 1.0,
                           k2 / k.k2 - 1.0,
                           kp / k.k_prime - 1.0,
                           dk / (k.k2 - k.k1) - 1.0,
                           n_coefficient / (k.k2 - k.k1) - 1.0,
                           k1 / (k.k1 * volume_ratio) - 1.0,
                           k2 / (k.k2 * volume_ratio) - 1.0,
                           kp / (k.k_prime * volume_ratio) - 1.0};
    const double h = 1.0 / meshes[m].sectors;
    auto ord = [&](int i) {
      return m == 0 ? std::string("–") : observed_order(prev[i], now[i], h_prev, h);
    };
    const std::string name = std::to_string(solution.unknowns) + " (" +
                             std::to_string(meshes[m].stations) + " × " +
                             std::to_string(meshes[m].sectors) + ")";
    auto ord_source = [&](int i) {
      return m == 0 ? std::string("–") : observed_order(prev_source[i], now_source[i], h_prev, h);
    };
    source.add({std::to_string(mesh.triangles.size()) + " (" + std::to_string(meshes[m].stations) + " × " +
                    std::to_string(meshes[m].sectors) + ")",
                percent(now_source[0]), ord_source(0), percent(now_source[1]), ord_source(1), percent(now_source[2]),
                ord_source(2), seconds(t_source)});
    for (int i = 0; i < 3; ++i) prev_source[i] = now_source[i];
    lamb.add({name, fixed(k1, 5), percent(now[0], 3), ord(0), fixed(k2, 5), percent(now[1], 3), ord(1),
              fixed(kp, 5), percent(now[2], 3), ord(2), percent(volume_ratio - 1.0), seconds(t)});
    own_volume.add(
        {name, percent(now[5]), ord(5), percent(now[6]), ord(6), percent(now[7]), ord(7)});
    munk.add({name, fixed(dk, 5), percent(now[3]), ord(3), fixed(n_coefficient, 5), percent(now[4]),
              ord(4),
              format("%.1e", f_full / (0.5 * kRho * U.squaredNorm() * std::pow(volume, 2.0 / 3.0))),
              seconds(t_db)});
    for (int i = 0; i < 8; ++i) prev[i] = now[i];
    h_prev = h;
    std::fflush(stdout);
  }
  std::printf("### Lamb's coefficients (solve_radiation, added_mass; the direct formulation on quads)\n\n");
  lamb.print();
  std::printf("### The source formulation (Hess & Smith, curvature-corrected) on the same meshes' facets\n\n");
  source.print();
  std::printf("### The same, against the mesh's own volume (k rho V_mesh)\n\n");
  own_volume.print();
  std::printf(
      "### Munk moment in drift (beta = 10 deg): A22 - A11, and the yaw moment integrated\n"
      "### from the double-body pressure, against -(k2 - k1) rho V u v\n\n");
  munk.print();

  // At about 4000 panels, how the panels are shared between rings and sectors, and how the
  // rings crowd at the tips (cosine_weight 1: the cosine spacing of the family above).
  std::printf(
      "### About 4000 panels, direct formulation: stations against sectors, and the ring spacing\n\n"
      "w is make_prolate_spheroid's cosine_weight: x/a = -(w cos(pi s) + (1 - w)(1 - 2s)), w = 1 the\n"
      "cosine spacing of the family above, smaller w fewer rings at the tips.\n\n");
  Table split({"stations × sectors, w", "panels", "k1 error", "k2 error", "k′ error", "V_mesh/V − 1", "solve (s)"});
  struct Split {
    int stations, sectors;
    double weight;
  };
  for (const Split c : {Split{64, 64, 1.0}, Split{56, 72, 1.0}, Split{50, 80, 1.0}, Split{45, 90, 1.0},
                        Split{56, 72, 0.8}, Split{50, 80, 0.8}, Split{56, 72, 0.6}}) {
    const TriangleMesh mesh = test::make_prolate_spheroid(a, b, c.stations, c.sectors, c.weight);
    PanelSolution solution;
    const double t = timed([&] { solution = solve_radiation(mesh, Eigen::Vector3d::Zero()); });
    const Eigen::Matrix<double, 6, 6> am = added_mass(mesh, solution, kRho);
    split.add({std::to_string(c.stations) + " × " + std::to_string(c.sectors) + ", " + fixed(c.weight, 1),
               std::to_string(solution.unknowns), percent(am(0, 0) / (kRho * volume) / k.k1 - 1.0, 3),
               percent(am(1, 1) / (kRho * volume) / k.k2 - 1.0, 3),
               percent(am(5, 5) / (kRho * inertia) / k.k_prime - 1.0, 3),
               percent(signed_volume(mesh) / volume - 1.0, 3), seconds(t)});
    std::fflush(stdout);
  }
  split.print();
}

// ---------------------------------------------------------------------------------------
// 3. Rectangular flat wings, A = 1 and 2, against Helmbold

double helmbold(double aspect) {
  return 2.0 * kPi * aspect / (2.0 + std::sqrt(aspect * aspect + 4.0));
}

void wing_case() {
  std::printf("## Rectangular flat wings with the Kutta wake (vortex lattice, cosine span)\n\n");
  for (const double aspect : {1.0, 2.0}) {
    const double reference = helmbold(aspect);
    std::printf("### A = %g: Helmbold 2 pi A / (2 + sqrt(A^2 + 4)) = %.5f per rad\n\n", aspect,
                reference);
    Table table({"M × N (panels)", "C_Lα (1/rad)", "error vs Helmbold " + fixed(reference, 5),
                 "change from previous", "order (last three)", "C_L at α = 0",
                 "lift(w = s)/lift(w = 1)", "build + solve (s)"});
    std::vector<double> values, spacings;
    for (const int n : {4, 8, 16, 32, 64}) {
      LiftingSurfaceGeometry g;
      g.stations = {{-0.5 * aspect, 0.0, 1.0}, {0.5 * aspect, 0.0, 1.0}};  // chord 1, span A
      LatticeOptions options;
      options.chordwise_panels = n;
      options.spanwise_panels = n;
      double cla = 0.0, zero = 0.0, roll = 0.0;
      const double t = timed([&] {
        const LiftingSurface wing(g, options);
        const SheetSolution uniform = wing.solve_uniform();
        cla = wing.loads(uniform, 1.0, 1.0, Eigen::Vector3d::Zero()).force_coefficient;
        // alpha = 0: w = U sin(0) at every collocation point.
        const Eigen::VectorXd w0 = Eigen::VectorXd::Constant(wing.panel_count(), std::sin(0.0));
        zero = wing.loads(wing.solve(w0), 1.0, 1.0, Eigen::Vector3d::Zero()).force_coefficient;
        // The antisymmetric (rolling) wash w = s: zero net lift only if the lattice and its
        // collocation points are mirror-symmetric.
        roll = wing.loads(wing.solve(wing.lattice().collocation_s_m), 1.0, 1.0,
                          Eigen::Vector3d::Zero())
                   .normal_force_n /
               wing.loads(uniform, 1.0, 1.0, Eigen::Vector3d::Zero()).normal_force_n;
      });
      values.push_back(cla);
      spacings.push_back(1.0 / n);
      const std::size_t i = values.size() - 1;
      std::string order = "–";
      if (i >= 2) {
        const Richardson r = richardson(values[i - 2], values[i - 1], values[i], spacings[i - 2],
                                        spacings[i - 1], spacings[i]);
        order = r.order_text();
      }
      table.add({std::to_string(n) + " × " + std::to_string(n) + " (" + std::to_string(n * n) + ")",
                 fixed(cla, 5), percent(cla / reference - 1.0),
                 i == 0 ? "–" : sci(values[i] / values[i - 1] - 1.0), order, format("%.1e", zero),
                 format("%.1e", roll), seconds(t)});
      std::fflush(stdout);
    }
    table.print();
    const std::size_t last = values.size() - 1;
    const Richardson r = richardson(values[last - 2], values[last - 1], values[last],
                                    spacings[last - 2], spacings[last - 1], spacings[last]);
    if (r.valid)
      std::printf(
          "Richardson limit from the last three lattices: C_La = %.5f (order %.2f), %s against "
          "Helmbold;\n"
          "the finest lattice is %s from that limit.\n\n",
          r.limit, r.order, percent(r.limit / reference - 1.0).c_str(),
          sci(values[last] / r.limit - 1.0).c_str());
    else
      std::printf("The last three lattices give no Richardson limit (%s).\n\n", r.why.c_str());
  }
}

// ---------------------------------------------------------------------------------------
// 4. The Wigley hull (B/L = 0.1, T/L = 0.0625)

constexpr double kL = 100.0, kB = 10.0, kT = 6.25, kG = 9.81, kRhoWigley = 1000.0;
constexpr double kBL = kB / kL, kTL = kT / kL;

TriangleMesh wigley(int stations, int waterlines, double depth = 1.2 * kT) {
  WigleyParameters p;
  p.length_m = kL;
  p.beam_m = kB;
  p.draft_m = kT;
  p.depth_m = depth;
  p.stations = stations;
  p.waterlines = waterlines;
  return make_wigley(p);
}

// Wetted area / L^2 of the exact hull, S = 2 int int sqrt(1 + Y_x^2 + Y_z^2) dz dx, by tensor
// Gauss-Legendre (the integrand is smooth: the square root of a polynomial that is >= 1).
double wigley_wetted_area_over_l2(int panels) {
  const GaussRule rule = gauss_legendre(10);
  // In units of L: xi = 2x in [-1, 1], zeta = z/t in [-1, 0]; dx dz = (1/2) t dxi dzeta.
  auto inner = [&](double xi) {
    return integrate(
        [&](double zeta) {
          const double yx = -2.0 * kBL * xi * (1.0 - zeta * zeta);
          const double yz = -kBL * (1.0 - xi * xi) * zeta / kTL;
          return std::sqrt(1.0 + yx * yx + yz * yz);
        },
        -1.0, 0.0, panels, rule);
  };
  return 2.0 * 0.5 * kTL * integrate(inner, -1.0, 1.0, panels, rule);
}

// J(s) = int_{-1}^{0} (1 - zeta^2) exp(s zeta) dzeta: its series below s = 2 (the closed form
// cancels there), the closed form 1/s - 2/s^3 + exp(-s) (2/s^2 + 2/s^3) above.
double depth_integral(double s) {
  if (s < 2.0) {
    double term = 1.0, sum = 0.0;  // term = (-s)^n / n!
    for (int n = 0; n < 60; ++n) {
      sum += term * 2.0 / ((n + 1.0) * (n + 3.0));
      term *= -s / (n + 1.0);
    }
    return sum;
  }
  return 1.0 / s - 2.0 / (s * s * s) + std::exp(-s) * (2.0 / (s * s) + 2.0 / (s * s * s));
}

// The reference C_w of the Wigley hull, independent of the library: Michell's integral
// (methods.md) with the x and z integrals of A(lambda) in closed form,
//   |A| = 8 B T |sin p - p cos p| J(k0 lambda^2 T) / (k0 lambda L)^2,  p = k0 lambda L / 2,
// so C_w = (8 (k0 L)^2 / (pi S/L^2)) int_1^inf 64 b^2 (sin p - p cos p)^2 t^2 J^2 lambda^2
//          / ((k0 lambda L)^4 sqrt(lambda^2 - 1)) dlambda,
// and the lambda integral by composite Gauss-Legendre: lambda = cosh(tau) on [1, 2] (removes
// the end singularity), then lambda itself on [2, lambda_max] with `per_period` panels per
// period 2 pi Fn^2 of the (sin p - p cos p)^2 oscillation. The tail beyond lambda_max falls
// like lambda_max^-4.
double michell_wigley_reference(double fn, double s_over_l2, double lambda_max = 400.0,
                                int per_period = 8, int gauss_points = 10) {
  const GaussRule rule = gauss_legendre(gauss_points);
  const double k0l = 1.0 / (fn * fn);
  auto core = [&](double lambda) {  // the integrand times sqrt(lambda^2 - 1)
    const double kl = k0l * lambda, p = 0.5 * kl;
    const double ax = std::sin(p) - p * std::cos(p);
    const double j = depth_integral(k0l * lambda * lambda * kTL);
    return 64.0 * kBL * kBL * ax * ax * kTL * kTL * j * j * lambda * lambda / (kl * kl * kl * kl);
  };
  const double near =
      integrate([&](double tau) { return core(std::cosh(tau)); }, 0.0, std::acosh(2.0), 64, rule);
  const int panels = int(std::ceil((lambda_max - 2.0) / (2.0 * kPi * fn * fn) * per_period));
  const double far =
      integrate([&](double lambda) { return core(lambda) / std::sqrt(lambda * lambda - 1.0); }, 2.0,
                lambda_max, panels, rule);
  return 8.0 * k0l * k0l / (kPi * s_over_l2) * (near + far);
}

double wigley_cw(double rw, double fn, double s_over_l2) {
  const double speed = fn * std::sqrt(kG * kL);
  return rw / (0.5 * kRhoWigley * speed * speed * s_over_l2 * kL * kL);
}

KelvinFlow wigley_flow(double fn) { return {fn * std::sqrt(kG * kL), kG, kRhoWigley}; }

std::vector<double> froude_range(double step) {
  std::vector<double> out;
  for (int i = 0; 0.2 + step * i <= 0.5 + 1e-9; ++i) out.push_back(0.2 + step * i);
  return out;
}

void wigley_hydrostatics_case() {
  std::printf(
      "## Wigley hull, hydrostatics at the design draft (L = 100 m, B = 10 m, T = 6.25 m)\n\n");
  const double s_exact = wigley_wetted_area_over_l2(32) * kL * kL;
  std::printf(
      "References (methods.md): V = 4/9 LBT = %.4f m^3, A_wp = 2/3 LB = %.4f m^2, KB = 5T/8 = %.6f "
      "m,\n"
      "BM = 3 B^2/(35 T) = %.6f m; S by Gauss-Legendre quadrature of the exact surface = %.4f m^2\n"
      "(S/L^2 = %.6f, the 16 x 16-panel quadrature within %.0e of the 32 x 32; methods.md quotes "
      "0.14879).\n"
      "Mesh family: stations - 1 = 10n, waterlines = 4n below T (make_wigley), h ~ 1/n.\n\n",
      4.0 / 9.0 * kL * kB * kT, 2.0 / 3.0 * kL * kB, 5.0 * kT / 8.0, 3.0 * kB * kB / (35.0 * kT),
      s_exact, s_exact / (kL * kL),
      std::abs(wigley_wetted_area_over_l2(16) / wigley_wetted_area_over_l2(32) - 1.0));
  const double reference[5] = {4.0 / 9.0 * kL * kB * kT, 2.0 / 3.0 * kL * kB, s_exact,
                               5.0 * kT / 8.0, 3.0 * kB * kB / (35.0 * kT)};
  Table table({"stations × waterlines (wetted facets)", "V error", "order", "A_wp error", "order",
               "S error", "order", "KB error", "order", "BM error", "order", "time (s)"});
  Water water;
  water.density_kg_m3 = kRhoWigley;
  water.gravity_m_s2 = kG;
  std::vector<double> prev(5, 0.0);
  double h_prev = 0.0;
  for (const int n : {1, 2, 4, 8, 16}) {
    const TriangleMesh mesh = wigley(10 * n + 1, 4 * n);
    Hydrostatics hs;
    const double t = timed([&] {
      hs = compute_hydrostatics(mesh, water, {kT, 0.0, 0.0, 0.5 * kL}, kL);
    });
    const double value[5] = {hs.volume_m3, hs.waterplane_area_m2, hs.wetted_area_m2,
                             hs.centre_of_buoyancy_m.z(), hs.bm_transverse_m};
    const double h = 1.0 / n;
    std::vector<std::string> row = {std::to_string(10 * n + 1) + " × " + std::to_string(4 * n) +
                                    " (" + std::to_string(2 * 10 * n * 4 * n * 2) + ")"};
    for (int i = 0; i < 5; ++i) {
      const double e = value[i] / reference[i] - 1.0;
      row.push_back(sci(e));
      row.push_back(n == 1 ? "–" : observed_order(prev[i], e, h_prev, h));
      prev[i] = e;
    }
    row.push_back(seconds(t));
    table.add(row);
    h_prev = h;
  }
  table.print();
}

void wigley_michell_case() {
  std::printf(
      "## Wigley hull, wave resistance: the thin-ship (Michell) mode against Michell's "
      "integral\n\n");
  const double s = wigley_wetted_area_over_l2(32);
  const std::vector<double> fns = froude_range(0.025);
  // The reference and its own convergence: half the lambda panels, fewer Gauss points and a
  // shorter range must not move it.
  std::vector<double> reference;
  double quadrature_change = 0.0;
  for (const double fn : fns) {
    reference.push_back(michell_wigley_reference(fn, s));
    quadrature_change =
        std::max(quadrature_change,
                 std::abs(michell_wigley_reference(fn, s, 200.0, 4, 6) / reference.back() - 1.0));
  }
  std::printf(
      "Reference: Michell's integral for the exact Wigley hull, x and z integrals in closed form,\n"
      "lambda by composite Gauss-Legendre to lambda = 400 (this program); halving the lambda "
      "panels,\n"
      "6 instead of 10 Gauss points and lambda_max = 200 move it by at most %.1e. C_w = R_w/(rho "
      "U^2 S/2)\n"
      "with the exact S/L^2 = %.6f for every row. Mesh family: stations - 1 = 10n, waterlines = "
      "4n.\n\n",
      quadrature_change, s);

  // The reference against the library's two Michell paths.
  Table check({"Fn", "10³ C_w reference", "michell_wigley_cw",
               "michell_wave_resistance_n (201 × 81)", "thin-ship 41 × 17 (wigley.json)",
               "thin-ship 161 × 64"});
  const TriangleMesh cli_mesh = wigley(41, 17, 10.0);
  const TriangleMesh finest = wigley(161, 64);
  auto half_breadth = [](double x, double z) {
    const double xi = 2.0 * x / kL, zeta = z / kT;
    return 0.5 * kB * (1.0 - xi * xi) * (1.0 - zeta * zeta);
  };

  const std::size_t at_035 = std::size_t(
      std::find_if(fns.begin(), fns.end(), [](double fn) { return std::abs(fn - 0.35) < 1e-9; }) -
      fns.begin());
  Table table({"stations × waterlines (sources)",
               "10³ C_w at Fn 0.35 (ref. " + fixed(1e3 * reference[at_035], 5) + ")",
               "err. Fn 0.20", "err. Fn 0.25", "err. Fn 0.30", "err. Fn 0.35", "err. Fn 0.40",
               "err. Fn 0.45", "err. Fn 0.50", "max. abs. error, 13 Fn", "order of max",
               "sources + 13 R_w (s)"});
  double prev_max = 0.0, h_prev = 0.0;
  std::vector<double> finest_error(fns.size(), 0.0);
  for (const int n : {1, 2, 4, 8, 16}) {
    const TriangleMesh mesh = n == 16 ? finest : wigley(10 * n + 1, 4 * n);
    std::vector<double> error(fns.size());
    std::size_t sources = 0;
    double cw35 = 0.0;
    const double t = timed([&] {
      for (std::size_t i = 0; i < fns.size(); ++i) {
        const KelvinFlow flow = wigley_flow(fns[i]);
        const SourceDistribution src = thin_ship_sources(mesh, kT, flow.speed_m_s);
        sources = src.points_m.size();
        const double cw = wigley_cw(wave_resistance_direct_n(src, flow), fns[i], s);
        error[i] = cw / reference[i] - 1.0;
        if (i == at_035) cw35 = cw;
      }
    });
    double max_error = 0.0;
    for (const double e : error) max_error = std::max(max_error, std::abs(e));
    std::vector<std::string> row = {std::to_string(10 * n + 1) + " × " + std::to_string(4 * n) +
                                        " (" + std::to_string(sources) + ")",
                                    fixed(1e3 * cw35, 5)};
    for (std::size_t i = 0; i < fns.size(); i += 2) row.push_back(sci(error[i]));
    const double h = 1.0 / n;
    row.push_back(format("%.1e", max_error));
    row.push_back(n == 1 ? "–" : observed_order(prev_max, max_error, h_prev, h));
    row.push_back(seconds(t));
    table.add(row);
    prev_max = max_error;
    h_prev = h;
    if (n == 16) finest_error = error;
    std::fflush(stdout);
  }
  table.print();

  for (std::size_t i = 0; i < fns.size(); ++i) {
    const double fn = fns[i];
    const KelvinFlow flow = wigley_flow(fn);
    const double library_closed = michell_wigley_cw(fn, kBL, kTL, s);
    const double library_quadrature = wigley_cw(
        michell_wave_resistance_n(half_breadth, kL, kT, flow.speed_m_s, kG, kRhoWigley), fn, s);
    const double cli = wigley_cw(
        wave_resistance_direct_n(thin_ship_sources(cli_mesh, kT, flow.speed_m_s), flow), fn, s);
    check.add({fixed(fn, 3), fixed(1e3 * reference[i], 5), sci(library_closed / reference[i] - 1.0),
               sci(library_quadrature / reference[i] - 1.0), sci(cli / reference[i] - 1.0),
               sci(finest_error[i])});
  }
  std::printf("### Per Froude number: relative difference of each route from the reference\n\n");
  check.print();
}

void wigley_panel_case() {
  std::printf(
      "## Wigley hull, wave resistance: the panel-source mode (double-body sources in the Kochin "
      "function)\n\n");
  const double s = wigley_wetted_area_over_l2(32);
  const std::vector<double> fns = froude_range(0.05);
  std::vector<double> michell;
  for (const double fn : fns) michell.push_back(michell_wigley_reference(fn, s));
  std::printf(
      "No closed form: the reference beside it is Michell's C_w of the exact hull (previous "
      "section).\n"
      "Same meshes as `dissel wave-resistance --method panel` builds (solve_double_body at the "
      "level draft,\n"
      "double_body_wave_sources, wave_resistance_direct_n), one thread. C_w with the exact S/L^2 = "
      "%.6f.\n"
      "Mesh family: stations - 1 = 10n, waterlines = 4n, n = 1..6; h ~ 1/n.\n\n",
      s);
  std::vector<std::string> header = {"stations × waterlines (panels)"};
  for (const double fn : fns) header.push_back("Fn " + fixed(fn, 2));
  header.push_back("double-body solve (s)");
  Table values(header), changes(header);
  std::vector<std::vector<double>> cw;  // [mesh][fn]
  std::vector<double> spacing;
  auto run = [&](const TriangleMesh& mesh, double& t) {
    DoubleBodyOptions options;
    options.threads = 1;
    DoubleBody body;
    t = timed([&] {
      body = solve_double_body(mesh, placement_at_draft<double>(kT, 0.0, 0.0, 0.5 * kL),
                               Eigen::Vector3d(0.5 * kL, 0.0, kT), kRhoWigley, options);
    });
    std::vector<double> out;
    for (const double fn : fns) {
      const KelvinFlow flow = wigley_flow(fn);
      out.push_back(wigley_cw(
          wave_resistance_direct_n(double_body_wave_sources(body, flow.speed_m_s), flow), fn, s));
    }
    return std::make_pair(out, body.panels.size());
  };
  for (int n = 1; n <= 6; ++n) {
    double t = 0.0;
    const auto [row_cw, panels] = run(wigley(10 * n + 1, 4 * n), t);
    const std::string name = std::to_string(10 * n + 1) + " × " + std::to_string(4 * n) + " (" +
                             std::to_string(panels) + ")";
    std::vector<std::string> row = {name}, change = {name};
    for (std::size_t i = 0; i < fns.size(); ++i) {
      row.push_back(fixed(1e3 * row_cw[i], 4));
      change.push_back(cw.empty() ? "–" : sci(row_cw[i] / cw.back()[i] - 1.0));
    }
    row.push_back(seconds(t));
    change.push_back(seconds(t));
    values.add(row);
    changes.add(change);
    cw.push_back(row_cw);
    spacing.push_back(1.0 / n);
    std::fflush(stdout);
  }
  const std::size_t last = cw.size() - 1;
  std::vector<std::string> order = {"observed order (last three)"},
                           limit = {"extrapolated 10³ C_w"}, ratio = {"finest / Michell"},
                           ratio_limit = {"extrapolated / Michell"},
                           reference_row = {"10³ C_w Michell (reference)"};
  for (std::size_t i = 0; i < fns.size(); ++i) {
    const Richardson r = richardson(cw[last - 2][i], cw[last - 1][i], cw[last][i],
                                    spacing[last - 2], spacing[last - 1], spacing[last]);
    order.push_back(r.order_text());
    limit.push_back(r.valid ? fixed(1e3 * r.limit, 4) : "–");
    ratio.push_back(fixed(cw[last][i] / michell[i], 3));
    ratio_limit.push_back(r.valid ? fixed(r.limit / michell[i], 3) : "–");
    reference_row.push_back(fixed(1e3 * michell[i], 4));
  }
  for (auto* row : {&order, &limit, &reference_row, &ratio, &ratio_limit}) {
    row->push_back("");
    values.add(*row);
  }
  // The mesh of data/ships/wigley.json, which the CLI uses (not part of the sequence).
  double t_cli = 0.0;
  const auto [cli_cw, cli_panels] = run(wigley(41, 17, 10.0), t_cli);
  std::vector<std::string> cli_row = {"41 × 17 (" + std::to_string(cli_panels) +
                                      "), data/ships/wigley.json"};
  for (const double c : cli_cw) cli_row.push_back(fixed(1e3 * c, 4));
  cli_row.push_back(seconds(t_cli));
  values.add(cli_row);
  std::printf("### 10^3 C_w\n\n");
  values.print();
  std::printf("### Relative change from the previous mesh\n\n");
  changes.print();

  // Diagnostic: the panel mode puts one source at each panel centroid. The thin-ship mode with
  // one point per facet on the same meshes isolates what that sampling of the Kochin function
  // costs, against the exact Michell reference.
  std::vector<std::string> diag_header = {"stations × waterlines"};
  for (const double fn : fns) diag_header.push_back("err. Fn " + fixed(fn, 2));
  Table diagnostic(diag_header);
  ThinShipOptions centroid;
  centroid.quadrature_points = 1;
  for (int n = 1; n <= 6; ++n) {
    const TriangleMesh mesh = wigley(10 * n + 1, 4 * n);
    std::vector<std::string> row = {std::to_string(10 * n + 1) + " × " + std::to_string(4 * n)};
    for (std::size_t i = 0; i < fns.size(); ++i) {
      const KelvinFlow flow = wigley_flow(fns[i]);
      const double c = wigley_cw(
          wave_resistance_direct_n(thin_ship_sources(mesh, kT, flow.speed_m_s, centroid), flow),
          fns[i], s);
      row.push_back(sci(c / michell[i] - 1.0));
    }
    diagnostic.add(row);
  }
  std::printf(
      "### Diagnostic: thin-ship mode with one source per facet (the panel mode's sampling), error "
      "vs Michell\n\n");
  diagnostic.print();
}

// ---------------------------------------------------------------------------------------
// The Wigley double body: the wetted hull and its image in the rigid free surface, whose
// in-plane added masses (surge, sway, yaw) the hull model uses. No closed form: each
// formulation against its own Richardson limit, and against each other.

// A11, A22 and A66 of the double body of `mesh` at `rest`, about `reference` (hull frame), by
// the three formulations of the tables below: per mode, source (the hull model's,
// curvature-corrected), plain source, direct (solve_radiation on the closed double body,
// halved: the in-plane modes of a body symmetric about the waterplane are the rigid-lid flow).
constexpr std::array<int, 3> kDoubleBodyModes = {0, 1, 5};
struct ThreeFormulations {
  std::array<double, 9> added_mass{};  // [3 m + k]: mode kDoubleBodyModes[m], formulation k
  std::size_t wetted_panels = 0;
  int direct_unknowns = 0;
  double direct_seconds = 0;
};

ThreeFormulations three_formulations(const TriangleMesh& mesh, const Placement<double>& rest,
                                     const Eigen::Vector3d& reference, double rho) {
  DoubleBodyOptions corrected, plain;
  plain.panel.curvature_correction = false;
  const DoubleBody a = solve_double_body(mesh, rest, reference, rho, corrected);
  const DoubleBody b = solve_double_body(mesh, rest, reference, rho, plain);
  const TriangleMesh closed = double_body_mesh(a);
  PanelSolution direct;
  ThreeFormulations out;
  out.direct_seconds = timed([&] { direct = solve_radiation(closed, reference); });
  const Eigen::Matrix<double, 6, 6> ad = 0.5 * added_mass(closed, direct, rho);
  for (int m = 0; m < 3; ++m) {
    const int i = kDoubleBodyModes[m];
    out.added_mass[3 * m] = a.added_mass(i, i), out.added_mass[3 * m + 1] = b.added_mass(i, i);
    out.added_mass[3 * m + 2] = ad(i, i);
  }
  out.wetted_panels = a.panels.size();
  out.direct_unknowns = direct.unknowns;
  return out;
}

// The tables' header: the first column, then A11, A22, A66 by each formulation.
std::vector<std::string> three_formulations_header(const std::string& first) {
  std::vector<std::string> header = {first};
  for (const char* mode : {"A11", "A22", "A66"})
    for (const char* method : {"source", "plain source", "direct"}) header.push_back(std::string(mode) + " " + method);
  return header;
}

void wigley_double_body_case() {
  std::printf(
      "## Wigley hull, double body at the design draft: A11, A22, A66 of the wetted hull\n\n"
      "L = %.0f m, B = %.0f m, T = %.2f m, rho = %.0f kg/m^3, about (L/2, 0, T). Mesh family:\n"
      "stations - 1 = 10n, waterlines = 4n, n = 1..5; h ~ 1/n. Three solutions of the same problem:\n"
      "- source: solve_double_body (Hess & Smith with the images, curvature-corrected): the hull model's;\n"
      "- plain source: the same without the correction;\n"
      "- direct: solve_radiation (Green's identity) on the closed double body (double_body_mesh),\n"
      "  halved: the in-plane modes of a body symmetric about the waterplane are the rigid-lid flow.\n\n",
      kL, kB, kT, kRhoWigley);
  std::vector<std::string> header = three_formulations_header("stations × waterlines (wetted panels)");
  header.push_back("direct solve (s)");
  Table values(header);
  std::vector<std::array<double, 9>> f;
  std::vector<double> spacing;
  for (int n = 1; n <= 5; ++n) {
    const TriangleMesh mesh = wigley(10 * n + 1, 4 * n);
    const Placement<double> rest = placement_at_draft<double>(kT, 0.0, 0.0, 0.5 * kL);
    const ThreeFormulations r = three_formulations(mesh, rest, Eigen::Vector3d(0.5 * kL, 0.0, kT), kRhoWigley);
    std::vector<std::string> cells = {std::to_string(10 * n + 1) + " × " + std::to_string(4 * n) + " (" +
                                      std::to_string(r.wetted_panels) + ")"};
    for (int m = 0; m < 3; ++m) {
      const double scale = kDoubleBodyModes[m] == 5 ? 1e9 : 1e6;
      for (int k = 0; k < 3; ++k) cells.push_back(fixed(r.added_mass[3 * m + k] / scale, 5));
    }
    cells.push_back(seconds(r.direct_seconds));
    values.add(cells);
    f.push_back(r.added_mass);
    spacing.push_back(1.0 / n);
    std::fflush(stdout);
  }
  const std::size_t last = f.size() - 1;
  std::vector<std::string> order = {"observed order (last three)"}, limit = {"extrapolated"},
                           gap = {"finest / direct extrapolated − 1"};
  std::array<double, 3> direct_limit{};
  for (int m = 0; m < 3; ++m) {
    const Richardson r = richardson(f[last - 2][3 * m + 2], f[last - 1][3 * m + 2], f[last][3 * m + 2],
                                    spacing[last - 2], spacing[last - 1], spacing[last]);
    direct_limit[m] = r.valid ? r.limit : f[last][3 * m + 2];
  }
  for (int m = 0; m < 3; ++m) {
    const double scale = kDoubleBodyModes[m] == 5 ? 1e9 : 1e6;
    for (int k = 0; k < 3; ++k) {
      const Richardson r = richardson(f[last - 2][3 * m + k], f[last - 1][3 * m + k], f[last][3 * m + k],
                                      spacing[last - 2], spacing[last - 1], spacing[last]);
      order.push_back(r.order_text());
      limit.push_back(r.valid ? fixed(r.limit / scale, 5) : "–");
      gap.push_back(percent(f[last][3 * m + k] / direct_limit[m] - 1.0));
    }
  }
  for (auto* row : {&order, &limit, &gap}) {
    row->push_back("");
    values.add(*row);
  }
  std::printf("### A11, A22 in 10^6 kg, A66 in 10^9 kg m^2\n\n");
  values.print();
}

// ---------------------------------------------------------------------------------------
// The 5514's double body: source and direct formulations on the hull of data/ships/5514.json
// lofted with 13 girth points, and on the same polyhedron with every facet split in four (its
// edge midpoints, no new geometry), so that the refinement converges to one body's added mass.

TriangleMesh split_in_four(const TriangleMesh& m) {
  TriangleMesh out;
  out.vertices = m.vertices;
  std::map<std::pair<int, int>, int> midpoint;
  auto mid = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    if (const auto it = midpoint.find(key); it != midpoint.end()) return it->second;
    out.vertices.push_back(0.5 * (m.vertices[a] + m.vertices[b]));
    midpoint.emplace(key, int(out.vertices.size()) - 1);
    return int(out.vertices.size()) - 1;
  };
  for (const auto& t : m.triangles) {
    const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    out.triangles.push_back({t[0], ab, ca});
    out.triangles.push_back({t[1], bc, ab});
    out.triangles.push_back({t[2], ca, bc});
    out.triangles.push_back({ab, bc, ca});
  }
  return out;
}

void double_body_5514_case() {
  std::printf(
      "## The 5514's double body: A11, A22, A66 of the wetted hull, three formulations\n\n"
      "data/ships/5514.json with \"girth_points\": 13 (1660 wetted panels; the ship file's 25 give 3134),\n"
      "at its free-floating rest, about the hull-frame origin; then every hull facet split in four at its\n"
      "edge midpoints (the same polyhedron). source: solve_double_body, curvature-corrected (the hull\n"
      "model's); plain: without the correction; direct: solve_radiation on the closed double body, halved.\n\n");
  std::string text;
  {
    std::FILE* f = std::fopen(DISSEL_SOURCE_DIR "/data/ships/5514.json", "rb");
    if (!f) {
      std::printf("cannot read data/ships/5514.json\n\n");
      return;
    }
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) text.append(buffer, n);
    std::fclose(f);
  }
  const std::string key = "\"girth_points\": 25";
  const std::size_t at = text.find(key);
  if (at == std::string::npos) {
    std::printf("data/ships/5514.json no longer has \"girth_points\": 25; case skipped\n\n");
    return;
  }
  text.replace(at, key.size(), "\"girth_points\": 13");
  const Ship ship = parse_ship_text(text, "5514.json (13 girth points)", DISSEL_SOURCE_DIR "/data/ships");
  Ship plain_ship = ship;
  plain_ship.forces.hull.model = "none";
  const Placement<double> rest = rest_placement(build_simulation_model(plain_ship));
  std::vector<std::string> header = three_formulations_header("hull facets (wetted panels)");
  header.push_back("direct unknowns");
  header.push_back("direct solve (s)");
  Table values(header);
  std::vector<std::array<double, 9>> f;
  TriangleMesh hull = ship.hull;
  for (int level = 0; level <= 1; ++level) {
    if (level == 1) hull = split_in_four(hull);
    const ThreeFormulations r = three_formulations(hull, rest, Eigen::Vector3d::Zero(), 1025.0);
    std::vector<std::string> cells = {std::to_string(hull.triangles.size()) + " (" + std::to_string(r.wetted_panels) + ")"};
    for (int m = 0; m < 3; ++m) {
      const double scale = kDoubleBodyModes[m] == 5 ? 1e10 : 1e6;
      for (int k = 0; k < 3; ++k) cells.push_back(fixed(r.added_mass[3 * m + k] / scale, 4));
    }
    cells.push_back(std::to_string(r.direct_unknowns));
    cells.push_back(seconds(r.direct_seconds));
    values.add(cells);
    f.push_back(r.added_mass);
    std::fflush(stdout);
  }
  std::vector<std::string> change = {"change on splitting"}, gap = {"split: / direct − 1"};
  for (int m = 0; m < 3; ++m)
    for (int k = 0; k < 3; ++k) {
      change.push_back(percent(f[1][3 * m + k] / f[0][3 * m + k] - 1.0));
      gap.push_back(percent(f[1][3 * m + k] / f[1][3 * m + 2] - 1.0));
    }
  for (auto* row : {&change, &gap}) {
    row->push_back("");
    row->push_back("");
    values.add(*row);
  }
  std::printf("### A11, A22 in 10^6 kg, A66 in 10^10 kg m^2\n\n");
  values.print();
}

}  // namespace
}  // namespace dissel

int main(int argc, char** argv) {
  const std::vector<std::pair<std::string, void (*)()>> cases = {
      {"sphere", dissel::sphere_case},
      {"spheroid", dissel::spheroid_case},
      {"wing", dissel::wing_case},
      {"wigley-hydrostatics", dissel::wigley_hydrostatics_case},
      {"wigley-michell", dissel::wigley_michell_case},
      {"wigley-panel", dissel::wigley_panel_case},
      {"wigley-double-body", dissel::wigley_double_body_case},
      {"5514-double-body", dissel::double_body_5514_case}};
  for (int i = 1; i < argc; ++i) {
    const bool known =
        std::any_of(cases.begin(), cases.end(), [&](const auto& c) { return c.first == argv[i]; });
    if (!known) {
      std::fprintf(stderr, "unknown case '%s'; cases:", argv[i]);
      for (const auto& c : cases) std::fprintf(stderr, " %s", c.first.c_str());
      std::fprintf(stderr, "\n");
      return 2;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  for (const auto& [name, run] : cases) {
    const bool selected =
        (argc == 1 && name != "5514-double-body") || std::any_of(argv + 1, argv + argc, [&](const char* a) { return name == a; });
    if (!selected) continue;
    const auto case_start = std::chrono::steady_clock::now();
    run();
    std::printf(
        "(%s: %.1f s)\n\n", name.c_str(),
        std::chrono::duration<double>(std::chrono::steady_clock::now() - case_start).count());
    std::fflush(stdout);
  }
  std::printf("Total run time %.1f s.\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}
