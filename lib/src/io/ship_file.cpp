#include "dissel/io/ship_file.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <set>
#include <span>
#include <system_error>
#include <utility>
#include <vector>

#include "dissel/core/error.h"
#include "dissel/io/text.h"
#include "dissel/geometry/wigley.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/json_reader.h"
#include "dissel/io/offsets.h"
#include "dissel/io/stl.h"

namespace dissel {
namespace {

// The strict reading layer (dissel/io/json_reader.h), under the names the schema code uses.
using Value = JsonValue;
using Object = JsonObject;
using Keys = std::span<const char* const>;

constexpr double kDegree = std::numbers::pi / 180.0;
// Deeper nesting than any ship file needs; the cap keeps printing a value in a message
// (which recurses) safe on hostile input.
constexpr int kMaxDepth = 64;
constexpr int kMaxCount = 100'000;  // stations, waterlines, girth points

// A position [x, y, z] in the hull frame.
Eigen::Vector3d position(const Value& v) {
  const std::string what = "a position [x, y, z] in m (hull frame: x from AP, y to port, z up)";
  const std::vector<Value> items = v.array(what);
  if (items.size() != 3) v.fail(what);
  return {items[0].number("a finite x in m"), items[1].number("a finite y in m"),
          items[2].number("a finite z in m")};
}

// ---------------------------------------------------------------------------------------
// Sections of the schema, one function each (docs/ship-file.md follows the same order).

Water read_water(const Object& o) {
  Water w;
  if (auto v = o.optional("density_kg_m3"))
    w.density_kg_m3 = v->positive("a positive density in kg/m^3");
  if (auto v = o.optional("kinematic_viscosity_m2_s")) {
    w.kinematic_viscosity_m2_s = v->positive("a positive kinematic viscosity in m^2/s");
  }
  if (auto v = o.optional("gravity_m_s2"))
    w.gravity_m_s2 = v->positive("a positive gravity in m/s^2");
  return w;
}

std::string resolve_path(const Value& v, const std::filesystem::path& base_dir) {
  const std::string text = v.non_empty_string("a file path (relative to the ship file's folder)");
  std::filesystem::path p(text);
  if (p.is_relative()) p = base_dir / p;
  std::error_code ec;
  std::filesystem::path absolute = std::filesystem::absolute(p, ec);
  if (ec) absolute = p;
  return absolute.lexically_normal().string();
}

HullSource read_hull(const Object& o, const std::filesystem::path& base_dir) {
  HullSource h;
  const std::string kind = o.exactly_one_of({"stl", "offsets", "wigley"});
  if (o.has("girth_points") && kind != "offsets") {
    o["girth_points"].fail("no girth_points: it belongs with \"offsets\"");
  }
  if (auto v = o.optional("scale")) {
    if (kind == "wigley") v->fail("no scale: it belongs with \"stl\" or \"offsets\"");
    h.scale = v->positive("a positive scale factor (model length / length in the file)");
  }
  if (kind == "stl") {
    h.kind = HullSource::Kind::kStl;
    h.path = resolve_path(o["stl"], base_dir);
  } else if (kind == "offsets") {
    h.kind = HullSource::Kind::kOffsets;
    h.path = resolve_path(o["offsets"], base_dir);
    if (auto v = o.optional("girth_points")) {
      h.girth_points = v->integer(2, kMaxCount, "the number of points per half-section");
    }
  } else {
    h.kind = HullSource::Kind::kWigley;
    const Object w =
        o["wigley"].object({"length_m", "beam_m", "draft_m", "depth_m", "stations", "waterlines"});
    h.wigley_length_m = w["length_m"].positive("a positive length in m");
    h.wigley_beam_m = w["beam_m"].positive("a positive beam in m");
    h.wigley_draft_m = w["draft_m"].positive("a positive draft in m");
    h.wigley_depth_m = w["depth_m"].positive("a positive depth in m");
    if (h.wigley_depth_m < h.wigley_draft_m) {
      w["depth_m"].fail("a depth at least the draft (" + format_number(h.wigley_draft_m) + " m)");
    }
    if (auto v = w.optional("stations"))
      h.wigley_stations = v->integer(3, kMaxCount, "the number of stations");
    if (auto v = w.optional("waterlines")) {
      h.wigley_waterlines = v->integer(1, kMaxCount, "the number of levels below the waterline");
    }
  }
  return h;
}

Particulars read_particulars(const Object& o) {
  Particulars p;
  p.length_pp_m = o["length_pp_m"].positive("a positive length between perpendiculars in m");
  p.beam_m = o["beam_m"].positive("a positive beam in m");
  p.draft_m = o["draft_m"].positive("a positive draft in m");
  p.depth_m = o["depth_m"].positive("a positive depth in m");
  if (p.draft_m > p.depth_m) {
    o["draft_m"].fail("a draft at most the depth (" + format_number(p.depth_m) + " m)");
  }
  return p;
}

double read_mass(const Object& o) {
  const std::string kind = o.exactly_one_of({"displacement_t", "mass_kg"});
  if (kind == "mass_kg") return o["mass_kg"].positive("a positive mass in kg");
  const Value t = o["displacement_t"];
  const double kg = 1000.0 * t.positive("a positive displacement in tonnes (1000 kg)");
  if (!std::isfinite(kg)) t.fail("a displacement in tonnes whose mass in kg is a finite number");
  return kg;
}

Eigen::Vector3d read_centre_of_gravity(const Object& o) {
  return {o["lcg_m"].number("a finite LCG in m forward of the aft perpendicular"),
          o["tcg_m"].number("a finite TCG in m to port of the centre plane"),
          o["kg_m"].number("a finite KG in m above the baseline")};
}

Eigen::Vector3d read_radii_of_gyration(const Object& o, const Particulars& particulars) {
  struct Axis {
    const char* metres;
    const char* fraction;
    double reference_m;
    const char* reference;
  };
  const Axis axes[3] = {{"roll_m", "roll_of_beam", particulars.beam_m, "beam"},
                        {"pitch_m", "pitch_of_lpp", particulars.length_pp_m, "Lpp"},
                        {"yaw_m", "yaw_of_lpp", particulars.length_pp_m, "Lpp"}};
  Eigen::Vector3d k;
  for (int i = 0; i < 3; ++i) {
    const Axis& a = axes[i];
    const std::string kind = o.exactly_one_of({a.metres, a.fraction});
    if (kind == a.metres) {
      k[i] = o[a.metres].positive("a positive radius of gyration in m");
    } else {
      const Value f = o[a.fraction];
      const std::string what = std::string("a fraction of the ") + a.reference + " in (0, 1]";
      k[i] = a.reference_m * f.in_range(0.0, 1.0, what);
      if (!(k[i] > 0.0)) f.fail(what + ", giving a radius above zero");
    }
  }
  return k;
}

void require_unique_name(const Value& v, const std::string& name, std::set<std::string>& names,
                         const char* what) {
  if (!names.insert(name).second) v.fail(std::string("a name not used by another ") + what);
}

// Degrees to radians, refusing a value so small that it would vanish on the way.
double radians(const Value& v, double degrees) {
  const double r = kDegree * degrees;
  if (!(r > 0.0)) v.fail("an angle large enough to be represented in radians");
  return r;
}

std::vector<Rudder> read_rudders(const Value& list) {
  std::vector<Rudder> rudders;
  std::set<std::string> names;
  for (const Value& item : list.array("an array of rudders")) {
    const Object o = item.object({"name", "area_m2", "position_m", "span_m", "root_chord_m",
                                  "tip_chord_m", "max_angle_deg", "max_rate_deg_s"});
    Rudder r;
    r.name = o["name"].non_empty_string("a non-empty name");
    require_unique_name(o["name"], r.name, names, "rudder");
    r.area_m2 = o["area_m2"].positive("a positive movable area in m^2");
    r.position_m = position(o["position_m"]);
    r.span_m = o["span_m"].positive("a positive span in m");
    r.root_chord_m = o["root_chord_m"].positive("a positive root chord in m");
    r.tip_chord_m = o["tip_chord_m"].positive("a positive tip chord in m");
    const Value angle = o["max_angle_deg"], rate = o["max_rate_deg_s"];
    r.max_angle_rad = radians(angle, angle.in_range(0.0, 90.0, "a maximum angle in (0, 90] deg"));
    // Steering gears turn at 2 to 10 deg/s at full scale, some 50 at model scale; the cap
    // only keeps the value far from overflow when written back in degrees.
    r.max_rate_rad_s =
        radians(rate, rate.in_range(0.0, 1000.0, "a maximum rate in (0, 1000] deg/s"));
    rudders.push_back(std::move(r));
  }
  return rudders;
}

OpenWaterCurve read_open_water(const Object& o) {
  OpenWaterCurve c;
  const Value j = o["advance_ratio"];
  c.advance_ratio = j.numbers("a finite advance ratio J");
  if (c.advance_ratio.size() < 2) j.fail("at least two advance ratios");
  for (std::size_t i = 1; i < c.advance_ratio.size(); ++i) {
    if (!(c.advance_ratio[i] > c.advance_ratio[i - 1])) {
      j.array("")[i].fail("an advance ratio greater than the previous one (" +
                          format_number(c.advance_ratio[i - 1]) + "): J strictly increasing");
    }
  }
  const std::size_t n = c.advance_ratio.size();
  const std::string same = std::to_string(n) + " values, one per advance ratio";
  const Value kt = o["thrust_coefficient"];
  c.thrust_coefficient = kt.numbers("a finite thrust coefficient K_T");
  if (c.thrust_coefficient.size() != n) kt.fail(same);
  if (auto kq = o.optional("torque_coefficient")) {
    c.torque_coefficient = kq->numbers("a finite torque coefficient K_Q");
    if (c.torque_coefficient.size() != n) kq->fail(same);
  }
  return c;
}

std::vector<Propeller> read_propellers(const Value& list) {
  std::vector<Propeller> propellers;
  std::set<std::string> names;
  for (const Value& item : list.array("an array of propellers")) {
    const Object o =
        item.object({"name", "diameter_m", "position_m", "thrust_coefficient", "open_water"});
    Propeller p;
    p.name = o["name"].non_empty_string("a non-empty name");
    require_unique_name(o["name"], p.name, names, "propeller");
    p.diameter_m = o["diameter_m"].positive("a positive diameter in m");
    p.position_m = position(o["position_m"]);
    if (o.exactly_one_of({"thrust_coefficient", "open_water"}) == "thrust_coefficient") {
      p.thrust_coefficient = o["thrust_coefficient"].non_negative("a thrust coefficient K_T >= 0");
    } else {
      p.open_water = read_open_water(
          o["open_water"].object({"advance_ratio", "thrust_coefficient", "torque_coefficient"}));
    }
    propellers.push_back(std::move(p));
  }
  return propellers;
}

BlockingConstants read_blocking(const Object& o) {
  return {o["c"].numbers("a finite coefficient (c1, c3, c5, ...)")};
}

ModelConstants read_model_constants(const Object& o) {
  ModelConstants m;
  if (auto v = o.optional("hull_blocking")) m.hull_blocking = read_blocking(v->object({"c"}));
  if (auto v = o.optional("rudder_blocking")) m.rudder_blocking = read_blocking(v->object({"c"}));
  if (auto v = o.optional("slipstream_factor")) {
    m.slipstream_factor = v->positive("a positive slipstream factor k_s");
  }
  return m;
}

std::vector<std::string> read_notes(const Value& v) {
  const char* what = "a string or an array of strings";
  if (v.json().is_string()) return {v.string(what)};
  std::vector<std::string> lines;
  for (const Value& line : v.array(what)) lines.push_back(line.string(what));
  return lines;
}

// ---------------------------------------------------------------------------------------
// The "forces" section. The MMG coefficient sets are tables, so that the reader and the
// writer cannot disagree about a key.

enum class Limit { kFinite, kNonNegative, kPositive, kFraction };

template <typename Struct>
struct Coefficient {
  const char* key;
  double Struct::*field;
  Limit limit;
  const char* what;  // what is expected, for the message
};

double read_limited(const Value& v, Limit limit, const std::string& what) {
  switch (limit) {
    case Limit::kFinite:
      return v.number(what);
    case Limit::kNonNegative:
      return v.non_negative(what);
    case Limit::kPositive:
      return v.positive(what);
    case Limit::kFraction:
      return v.from_up_to(0.0, 1.0, false, what);
  }
  return 0.0;
}

using HullCoefficient = Coefficient<MmgHullCoefficients>;
constexpr HullCoefficient kMmgHull[] = {
    {"r0", &MmgHullCoefficients::r0, Limit::kNonNegative, "a resistance coefficient R'_0 >= 0"},
    {"x_vv", &MmgHullCoefficients::x_vv, Limit::kFinite, "a finite derivative X'_vv"},
    {"x_vr", &MmgHullCoefficients::x_vr, Limit::kFinite, "a finite derivative X'_vr"},
    {"x_rr", &MmgHullCoefficients::x_rr, Limit::kFinite, "a finite derivative X'_rr"},
    {"x_vvvv", &MmgHullCoefficients::x_vvvv, Limit::kFinite, "a finite derivative X'_vvvv"},
    {"y_v", &MmgHullCoefficients::y_v, Limit::kFinite, "a finite derivative Y'_v"},
    {"y_r", &MmgHullCoefficients::y_r, Limit::kFinite, "a finite derivative Y'_r"},
    {"y_vvv", &MmgHullCoefficients::y_vvv, Limit::kFinite, "a finite derivative Y'_vvv"},
    {"y_vvr", &MmgHullCoefficients::y_vvr, Limit::kFinite, "a finite derivative Y'_vvr"},
    {"y_vrr", &MmgHullCoefficients::y_vrr, Limit::kFinite, "a finite derivative Y'_vrr"},
    {"y_rrr", &MmgHullCoefficients::y_rrr, Limit::kFinite, "a finite derivative Y'_rrr"},
    {"n_v", &MmgHullCoefficients::n_v, Limit::kFinite, "a finite derivative N'_v"},
    {"n_r", &MmgHullCoefficients::n_r, Limit::kFinite, "a finite derivative N'_r"},
    {"n_vvv", &MmgHullCoefficients::n_vvv, Limit::kFinite, "a finite derivative N'_vvv"},
    {"n_vvr", &MmgHullCoefficients::n_vvr, Limit::kFinite, "a finite derivative N'_vvr"},
    {"n_vrr", &MmgHullCoefficients::n_vrr, Limit::kFinite, "a finite derivative N'_vrr"},
    {"n_rrr", &MmgHullCoefficients::n_rrr, Limit::kFinite, "a finite derivative N'_rrr"},
    {"m_x", &MmgHullCoefficients::m_x, Limit::kNonNegative, "an added mass m'_x >= 0"},
    {"m_y", &MmgHullCoefficients::m_y, Limit::kNonNegative, "an added mass m'_y >= 0"},
    {"j_z", &MmgHullCoefficients::j_z, Limit::kNonNegative, "an added yaw inertia J'_z >= 0"},
    {"draft_m", &MmgHullCoefficients::draft_m, Limit::kPositive,
     "a positive draft in m (d of the non-dimensionalisation)"},
    {"side_force_height_m", &MmgHullCoefficients::side_force_height_m, Limit::kFinite,
     "a finite height in m above the baseline"},
};

using RudderCoefficient = Coefficient<MmgRudderConstants>;
constexpr RudderCoefficient kMmgRudder[] = {
    {"t_r", &MmgRudderConstants::t_r, Limit::kFraction,
     "a steering resistance deduction t_R in [0, 1)"},
    {"a_h", &MmgRudderConstants::a_h, Limit::kFinite, "a finite rudder force increase factor a_H"},
    {"x_h_nd", &MmgRudderConstants::x_h_nd, Limit::kFinite,
     "a finite position x'_H of the additional lateral force (of Lpp from midships)"},
    {"f_alpha", &MmgRudderConstants::f_alpha, Limit::kPositive,
     "a positive lift gradient f_alpha in 1/rad"},
    {"epsilon", &MmgRudderConstants::epsilon, Limit::kPositive,
     "a positive wake ratio epsilon = (1 - w_R)/(1 - w_P)"},
    {"kappa", &MmgRudderConstants::kappa, Limit::kNonNegative,
     "a propeller-wash correction kappa >= 0"},
    {"l_r_nd", &MmgRudderConstants::l_r_nd, Limit::kFinite,
     "a finite effective longitudinal position l'_R (of Lpp)"},
    {"gamma_r_minus", &MmgRudderConstants::gamma_r_minus, Limit::kNonNegative,
     "a flow-straightening coefficient gamma_R >= 0 (for beta_R < 0)"},
    {"gamma_r_plus", &MmgRudderConstants::gamma_r_plus, Limit::kNonNegative,
     "a flow-straightening coefficient gamma_R >= 0 (for beta_R >= 0)"},
};

template <typename Struct, std::size_t N>
std::array<const char*, N> keys_of(const Coefficient<Struct> (&table)[N]) {
  std::array<const char*, N> keys{};
  for (std::size_t i = 0; i < N; ++i) keys[i] = table[i].key;
  return keys;
}

// Every coefficient of the table, each required.
template <typename Struct, std::size_t N>
Struct read_coefficients(const Value& v, const Coefficient<Struct> (&table)[N]) {
  const std::array<const char*, N> keys = keys_of(table);
  const Object o = v.object(Keys(keys));
  Struct s;
  for (const Coefficient<Struct>& c : table) s.*c.field = read_limited(o[c.key], c.limit, c.what);
  return s;
}

template <typename Struct, std::size_t N>
nlohmann::ordered_json coefficients_json(const Struct& s, const Coefficient<Struct> (&table)[N]) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const Coefficient<Struct>& c : table) j[c.key] = s.*c.field;
  return j;
}

// A key that only means something with another setting is refused without it, rather than
// silently ignored (coefficients written for a model the file does not choose).
void refuse_without(const Object& o, const char* key, bool allowed, const std::string& belongs) {
  if (o.has(key) && !allowed)
    o[key].fail("no " + std::string(key) + ": it belongs with " + belongs);
}

DisselHullOptions read_dissel_hull(const Object& o) {
  DisselHullOptions d;
  if (auto v = o.optional("lift")) d.lift = v->boolean("true or false");
  if (auto v = o.optional("friction")) d.friction = v->boolean("true or false");
  if (auto v = o.optional("form_factor")) {
    d.form_factor = v->number("a form factor k > -1 (the friction line is multiplied by 1 + k)");
    if (!(d.form_factor > -1.0)) v->fail("a form factor k > -1");
  }
  if (auto v = o.optional("wave_resistance")) d.wave_resistance = v->choice({"none", "michell"});
  if (auto v = o.optional("curvature_correction")) d.curvature_correction = v->boolean("true or false");
  if (auto v = o.optional("kirchhoff_anchor")) d.kirchhoff_anchor = v->boolean("true or false");
  if (auto v = o.optional("cross_flow_drag"))
    d.cross_flow_drag = v->non_negative("a cross-flow drag coefficient C_D >= 0 (0: no cross-flow drag)");
  if (auto v = o.optional("lift_fraction")) {
    d.lift_fraction = v->number("the fraction of the Kutta circulation, 0 to 1 (1: the full lift)");
    if (!(d.lift_fraction >= 0.0 && d.lift_fraction <= 1.0))
      v->fail("the fraction of the Kutta circulation, 0 to 1 (1: the full lift)");
    if (!d.lift) v->fail("no lift_fraction with \"lift\": false (there is no lift to take a fraction of)");
  }
  return d;
}

HullForceSpec read_hull_forces(const Object& o) {
  HullForceSpec h;
  if (auto v = o.optional("model")) h.model = v->choice({"mmg", "none", "dissel"});
  refuse_without(o, "mmg", h.model == "mmg", "\"model\": \"mmg\"");
  refuse_without(o, "dissel", h.model == "dissel", "\"model\": \"dissel\"");
  if (h.model == "mmg") h.mmg = read_coefficients(o["mmg"], kMmgHull);
  if (h.model == "dissel" && o.has("dissel"))
    h.dissel = read_dissel_hull(
        o["dissel"].object({"lift", "friction", "form_factor", "wave_resistance", "curvature_correction",
                            "kirchhoff_anchor", "cross_flow_drag", "lift_fraction"}));
  return h;
}

RudderModelSpec read_rudder_model(const Object& o) {
  RudderModelSpec r;
  if (auto v = o.optional("model")) r.model = choice_of<RudderModel>(*v);
  const bool mmg = r.model == RudderModel::kMmg;
  // The MMG rudder has its own inflow model (epsilon, kappa and the propeller wash).
  refuse_without(o, "inflow", !mmg, "\"model\": \"blocking\" or \"low_aspect_lift\"");
  if (auto v = o.optional("inflow")) r.inflow = choice_of<RudderInflow>(*v);
  refuse_without(o, "actuator_disk_kappa", !mmg && r.inflow == RudderInflow::kActuatorDisk,
                 "\"inflow\": \"actuator_disk\"");
  if (auto v = o.optional("actuator_disk_kappa")) {
    r.actuator_disk_kappa = v->from_up_to(
        0.0, 1.0, true, "a share in [0, 1] of the far-wake velocity increase at the rudder");
  }
  refuse_without(o, "inflow_angle", !mmg, "\"model\": \"blocking\" or \"low_aspect_lift\"");
  if (auto v = o.optional("inflow_angle"))
    r.inflow_angle = choice_of<RudderInflowAngle>(*v);
  refuse_without(o, "normal_force_slope", r.model == RudderModel::kBlocking, "\"model\": \"blocking\"");
  if (auto v = o.optional("normal_force_slope"))
    r.normal_force_slope = choice_of<NormalForceSlope>(*v);
  refuse_without(o, "hull_interaction", !mmg, "\"model\": \"blocking\" or \"low_aspect_lift\" (MMG's has its own)");
  if (auto v = o.optional("hull_interaction")) {
    const Object h = v->object({"t_r", "a_h", "x_h_nd"});
    RudderModelSpec::HullInteraction& hi = r.hull_interaction;
    if (auto t = h.optional("t_r")) hi.t_r = t->from_up_to(0.0, 1.0, false, "a steering resistance deduction t_R in [0, 1)");
    if (auto a = h.optional("a_h")) hi.a_h = a->from_up_to(-1.0, 2.0, true, "a rudder force increase factor a_H in [-1, 2]");
    if (auto x = h.optional("x_h_nd")) hi.x_h_nd = x->from_up_to(-1.0, 1.0, true, "x'_H in [-1, 1] of Lpp from midships");
  }
  refuse_without(o, "mmg", mmg, "\"model\": \"mmg\"");
  if (mmg) r.mmg = read_coefficients(o["mmg"], kMmgRudder);
  return r;
}

PropulsionSpec read_propulsion(const Object& o) {
  PropulsionSpec p;
  if (auto v = o.optional("wake_fraction")) {
    p.wake_fraction = v->from_up_to(0.0, 1.0, false, "a wake fraction w_P0 in [0, 1)");
  }
  if (auto v = o.optional("thrust_deduction")) {
    p.thrust_deduction = v->from_up_to(0.0, 1.0, false, "a thrust deduction t_P in [0, 1)");
  }
  if (auto v = o.optional("wake_c1")) p.wake_c1 = v->non_negative("a wake constant C_1 >= 0");
  if (auto v = o.optional("wake_c2_plus")) {
    p.wake_c2_plus = v->positive("a positive wake constant C_2 for beta_P > 0");
  }
  if (auto v = o.optional("wake_c2_minus")) {
    p.wake_c2_minus = v->positive("a positive wake constant C_2 for beta_P <= 0");
  }
  if (auto v = o.optional("propeller_x_nd")) {
    p.propeller_x_nd = v->number("a finite propeller position x'_P (of Lpp from midships)");
  }
  return p;
}

RollDampingSpec read_roll_damping(const Object& o) {
  RollDampingSpec r;
  if (auto v = o.optional("linear_n_m_s")) {
    r.linear_n_m_s = v->non_negative("a linear roll damping b1 >= 0 in N m s");
  }
  if (auto v = o.optional("quadratic_n_m_s2")) {
    r.quadratic_n_m_s2 = v->non_negative("a quadratic roll damping b2 >= 0 in N m s^2");
  }
  if (auto v = o.optional("linear_damping_ratio")) {
    r.linear_damping_ratio = v->non_negative("a fraction of the critical roll damping >= 0");
  }
  if (auto v = o.optional("turning_roll_moment")) {
    r.turning_roll_moment = v->boolean("true or false");
  }
  refuse_without(o, "turning_roll_lever_m", r.turning_roll_moment, "\"turning_roll_moment\": true");
  if (auto v = o.optional("turning_roll_lever_m")) {
    r.turning_roll_lever_m = v->number("a finite roll lever R1 in m");
  }
  return r;
}

VerticalDampingSpec read_vertical_damping(const Object& o) {
  VerticalDampingSpec d;
  if (auto v = o.optional("heave_damping_ratio")) d.heave_damping_ratio = v->non_negative("a fraction of the critical heave damping >= 0");
  if (auto v = o.optional("pitch_damping_ratio")) d.pitch_damping_ratio = v->non_negative("a fraction of the critical pitch damping >= 0");
  return d;
}

HydrostaticsSpec read_hydrostatics(const Object& o) {
  HydrostaticsSpec h;
  if (auto v = o.optional("model")) h.model = choice_of<HydrostaticsModel>(*v);
  const bool linear = h.model == HydrostaticsModel::kLinear;
  struct Declared {
    const char* key;
    double HydrostaticsSpec::*field;
    const char* what;
  };
  const Declared declared[] = {
      {"gm_transverse_m", &HydrostaticsSpec::gm_transverse_m, "a positive transverse GM in m"},
      {"gm_longitudinal_m", &HydrostaticsSpec::gm_longitudinal_m,
       "a positive longitudinal GM in m"},
      {"waterplane_area_m2", &HydrostaticsSpec::waterplane_area_m2,
       "a positive waterplane area in m^2"},
  };
  for (const Declared& d : declared) {
    refuse_without(o, d.key, linear, "\"model\": \"linear\"");
    if (linear) h.*d.field = o[d.key].positive(d.what);
  }
  return h;
}

AddedMassSpec read_added_mass(const Object& o) {
  AddedMassSpec a;
  struct Entry {
    const char* key;
    double AddedMassSpec::*field;
    const char* what;
  };
  const Entry entries[] = {
      {"surge_kg", &AddedMassSpec::surge_kg, "an added mass in surge >= 0 in kg"},
      {"sway_kg", &AddedMassSpec::sway_kg, "an added mass in sway >= 0 in kg"},
      {"heave_kg", &AddedMassSpec::heave_kg, "an added mass in heave >= 0 in kg"},
      {"roll_kg_m2", &AddedMassSpec::roll_kg_m2, "an added inertia in roll >= 0 in kg m^2"},
      {"pitch_kg_m2", &AddedMassSpec::pitch_kg_m2, "an added inertia in pitch >= 0 in kg m^2"},
      {"yaw_kg_m2", &AddedMassSpec::yaw_kg_m2, "an added inertia in yaw >= 0 in kg m^2"},
  };
  for (const Entry& e : entries) {
    if (auto v = o.optional(e.key)) a.*e.field = v->non_negative(e.what);
  }
  return a;
}

ForcesSpec read_forces(const Object& o) {
  ForcesSpec f;
  if (auto v = o.optional("hull")) f.hull = read_hull_forces(v->object({"model", "mmg", "dissel"}));
  if (auto v = o.optional("rudder")) {
    f.rudder = read_rudder_model(
        v->object({"model", "inflow", "actuator_disk_kappa", "normal_force_slope", "inflow_angle", "hull_interaction", "mmg"}));
  }
  if (auto v = o.optional("propulsion")) {
    f.propulsion = read_propulsion(v->object({"wake_fraction", "thrust_deduction", "wake_c1",
                                              "wake_c2_plus", "wake_c2_minus", "propeller_x_nd"}));
  }
  if (auto v = o.optional("roll_damping")) {
    f.roll_damping = read_roll_damping(v->object(
        {"linear_n_m_s", "quadratic_n_m_s2", "linear_damping_ratio", "turning_roll_moment", "turning_roll_lever_m"}));
  }
  if (auto v = o.optional("vertical_damping")) {
    f.vertical_damping = read_vertical_damping(v->object({"heave_damping_ratio", "pitch_damping_ratio"}));
  }
  if (auto v = o.optional("hydrostatics")) {
    f.hydrostatics = read_hydrostatics(
        v->object({"model", "gm_transverse_m", "gm_longitudinal_m", "waterplane_area_m2"}));
  }
  // Computed from the hull mesh, so by default where there is one.
  f.radiation_damping.model = f.hydrostatics.model == HydrostaticsModel::kMesh ? RadiationDampingModel::kFroudeKrylov
                                                                                : RadiationDampingModel::kNone;
  if (auto v = o.optional("radiation_damping")) {
    const Object r = v->object({"model"});
    f.radiation_damping.model = choice_of<RadiationDampingModel>(r["model"]);
    if (f.radiation_damping.model != RadiationDampingModel::kNone && f.hydrostatics.model != HydrostaticsModel::kMesh)
      r["model"].fail("\"none\" with linear hydrostatics (froude_krylov is computed from the hull mesh)");
  }
  if (auto v = o.optional("added_mass")) {
    f.added_mass = read_added_mass(
        v->object({"surge_kg", "sway_kg", "heave_kg", "roll_kg_m2", "pitch_kg_m2", "yaw_kg_m2"}));
  }
  return f;
}

nlohmann::ordered_json forces_json(const ForcesSpec& f) {
  using Out = nlohmann::ordered_json;
  Out j;
  j["hull"] = {{"model", f.hull.model}};
  if (f.hull.model == "mmg") j["hull"]["mmg"] = coefficients_json(f.hull.mmg, kMmgHull);
  if (f.hull.model == "dissel") {
    const DisselHullOptions& d = f.hull.dissel;
    j["hull"]["dissel"] = {{"lift", d.lift},
                           {"friction", d.friction},
                           {"form_factor", d.form_factor},
                           {"wave_resistance", d.wave_resistance},
                           {"curvature_correction", d.curvature_correction},
                           {"kirchhoff_anchor", d.kirchhoff_anchor},
                           {"cross_flow_drag", d.cross_flow_drag}};
    if (d.lift) j["hull"]["dissel"]["lift_fraction"] = d.lift_fraction;
  }
  Out& rudder = j["rudder"] = {{"model", name_of(f.rudder.model)}};
  if (f.rudder.model == RudderModel::kMmg) {
    rudder["mmg"] = coefficients_json(f.rudder.mmg, kMmgRudder);
  } else {
    rudder["inflow"] = name_of(f.rudder.inflow);
    if (f.rudder.inflow == RudderInflow::kActuatorDisk) {
      rudder["actuator_disk_kappa"] = f.rudder.actuator_disk_kappa;
    }
    if (f.rudder.model == RudderModel::kBlocking) rudder["normal_force_slope"] = name_of(f.rudder.normal_force_slope);
    rudder["inflow_angle"] = name_of(f.rudder.inflow_angle);
    if (f.rudder.hull_interaction.declared()) {
      const RudderModelSpec::HullInteraction& hi = f.rudder.hull_interaction;
      rudder["hull_interaction"] = {{"t_r", hi.t_r}, {"a_h", hi.a_h}, {"x_h_nd", hi.x_h_nd}};
    }
  }
  const PropulsionSpec& p = f.propulsion;
  j["propulsion"] = {{"wake_fraction", p.wake_fraction},
                     {"thrust_deduction", p.thrust_deduction},
                     {"wake_c1", p.wake_c1},
                     {"wake_c2_plus", p.wake_c2_plus},
                     {"wake_c2_minus", p.wake_c2_minus},
                     {"propeller_x_nd", p.propeller_x_nd}};
  const RollDampingSpec& r = f.roll_damping;
  Out& roll = j["roll_damping"] = {{"linear_n_m_s", r.linear_n_m_s},
                                   {"quadratic_n_m_s2", r.quadratic_n_m_s2},
                                   {"linear_damping_ratio", r.linear_damping_ratio},
                                   {"turning_roll_moment", r.turning_roll_moment}};
  if (r.turning_roll_moment) roll["turning_roll_lever_m"] = r.turning_roll_lever_m;
  j["vertical_damping"] = {{"heave_damping_ratio", f.vertical_damping.heave_damping_ratio},
                           {"pitch_damping_ratio", f.vertical_damping.pitch_damping_ratio}};
  j["radiation_damping"] = {{"model", name_of(f.radiation_damping.model)}};
  const HydrostaticsSpec& h = f.hydrostatics;
  Out& hydro = j["hydrostatics"] = {{"model", name_of(h.model)}};
  if (h.model == HydrostaticsModel::kLinear) {
    hydro["gm_transverse_m"] = h.gm_transverse_m;
    hydro["gm_longitudinal_m"] = h.gm_longitudinal_m;
    hydro["waterplane_area_m2"] = h.waterplane_area_m2;
  }
  const AddedMassSpec& a = f.added_mass;
  j["added_mass"] = {{"surge_kg", a.surge_kg},       {"sway_kg", a.sway_kg},
                     {"heave_kg", a.heave_kg},       {"roll_kg_m2", a.roll_kg_m2},
                     {"pitch_kg_m2", a.pitch_kg_m2}, {"yaw_kg_m2", a.yaw_kg_m2}};
  return j;
}

TriangleMesh scaled(TriangleMesh mesh, double scale) {
  if (scale != 1.0) {
    for (Eigen::Vector3d& v : mesh.vertices) v *= scale;
  }
  return mesh;
}

TriangleMesh build_hull(const HullSource& h, const std::string& source) {
  switch (h.kind) {
    case HullSource::Kind::kStl:
      return scaled(load_stl_mesh(h.path), h.scale);
    case HullSource::Kind::kOffsets:
      return scaled(mesh_from_offsets(read_offsets_csv(h.path), h.girth_points), h.scale);
    case HullSource::Kind::kNone:
      return {};
    case HullSource::Kind::kWigley:
      try {
        return make_wigley({h.wigley_length_m, h.wigley_beam_m, h.wigley_draft_m, h.wigley_depth_m,
                            h.wigley_stations, h.wigley_waterlines});
      } catch (const InputError& e) {
        // The parameters came from this file: name them by their place in it.
        const std::string field = e.location().find(' ') == std::string::npos ? e.location() : "";
        throw InputError(source, "/hull/wigley" + (field.empty() ? "" : "/" + field), e.expected(),
                         e.found());
      }
  }
  return {};
}

// ---------------------------------------------------------------------------------------
// Writing

// Radians back to degrees. The round trip through pi/180 can leave the last bit off (90 deg
// may come back as 90.00000000000001, which the reader would refuse), so the result is
// rounded to 12 significant digits: the decimal that was written in the file.
double degrees(double radians) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", radians / kDegree);
  return std::strtod(buf, nullptr);
}

nlohmann::ordered_json vector_json(const Eigen::Vector3d& v) {
  return nlohmann::ordered_json::array({v.x(), v.y(), v.z()});
}

std::string hull_path_text(const std::string& path, const std::filesystem::path& relative_to) {
  if (relative_to.empty()) return std::filesystem::path(path).generic_string();
  std::error_code ec;
  std::filesystem::path base = std::filesystem::absolute(relative_to, ec);
  if (ec) base = relative_to;
  const std::filesystem::path rel =
      std::filesystem::path(path).lexically_normal().lexically_relative(base.lexically_normal());
  return rel.empty() ? std::filesystem::path(path).generic_string() : rel.generic_string();
}

}  // namespace

Ship parse_ship_text(std::string_view text, const std::string& source,
                     const std::filesystem::path& base_dir, const ShipParseOptions& options) {
  JsonReadOptions reading;
  reading.max_depth = kMaxDepth;
  const JsonDocument document(text, source, reading);
  const Value root = document.root();
  const Object o =
      root.object({"name", "notes", "water", "hull", "particulars", "mass", "centre_of_gravity",
                   "radii_of_gyration", "rudders", "propellers", "model_constants", "forces"});
  Ship ship;
  ship.source_file = source;
  ship.name = o["name"].non_empty_string("a non-empty ship name");
  if (auto v = o.optional("notes")) ship.notes = read_notes(*v);
  if (auto v = o.optional("water")) {
    ship.water =
        read_water(v->object({"density_kg_m3", "kinematic_viscosity_m2_s", "gravity_m_s2"}));
  }
  // The forces first: whether the hull may be absent depends on the hydrostatics model.
  if (auto v = o.optional("forces")) {
    ship.forces = read_forces(
        v->object({"hull", "rudder", "propulsion", "roll_damping", "vertical_damping", "radiation_damping", "hydrostatics",
                   "added_mass"}));
  }
  if (auto v = o.optional("hull")) {
    ship.hull_source = read_hull(v->object({"stl", "offsets", "girth_points", "scale", "wigley"}), base_dir);
  } else if (ship.forces.hydrostatics.model == HydrostaticsModel::kLinear) {
    ship.hull_source = HullSource{};
    ship.hull_source.kind = HullSource::Kind::kNone;
  } else {
    throw InputError(source, "/hull",
                     "a hull (stl, offsets or wigley), which body-exact hydrostatics needs",
                     "none (set forces.hydrostatics.model to \"linear\" for a ship without a "
                     "hull mesh)");
  }
  ship.particulars =
      read_particulars(o["particulars"].object({"length_pp_m", "beam_m", "draft_m", "depth_m"}));
  ship.mass_kg = read_mass(o["mass"].object({"displacement_t", "mass_kg"}));
  ship.centre_of_gravity_m =
      read_centre_of_gravity(o["centre_of_gravity"].object({"lcg_m", "tcg_m", "kg_m"}));
  ship.radii_of_gyration_m =
      read_radii_of_gyration(o["radii_of_gyration"].object({"roll_m", "roll_of_beam", "pitch_m",
                                                            "pitch_of_lpp", "yaw_m", "yaw_of_lpp"}),
                             ship.particulars);
  if (auto v = o.optional("rudders")) ship.rudders = read_rudders(*v);
  if (auto v = o.optional("propellers")) ship.propellers = read_propellers(*v);
  if (auto v = o.optional("model_constants")) {
    ship.constants =
        read_model_constants(v->object({"hull_blocking", "rudder_blocking", "slipstream_factor"}));
  }
  if (options.build_hull) ship.hull = build_hull(ship.hull_source, source);
  return ship;
}

Ship load_ship(const std::string& path, const ShipParseOptions& options) {
  const std::string text = read_file(path);
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  return parse_ship_text(text, path, dir, options);
}

std::string ship_to_json(const Ship& ship, const std::filesystem::path& relative_to) {
  using Out = nlohmann::ordered_json;
  Out j;
  j["name"] = ship.name;
  if (!ship.notes.empty()) j["notes"] = ship.notes;
  j["water"] = {{"density_kg_m3", ship.water.density_kg_m3},
                {"kinematic_viscosity_m2_s", ship.water.kinematic_viscosity_m2_s},
                {"gravity_m_s2", ship.water.gravity_m_s2}};
  const HullSource& h = ship.hull_source;
  switch (h.kind) {
    case HullSource::Kind::kStl:
      j["hull"] = {{"stl", hull_path_text(h.path, relative_to)}};
      if (h.scale != 1.0) j["hull"]["scale"] = h.scale;
      break;
    case HullSource::Kind::kOffsets:
      j["hull"] = {{"offsets", hull_path_text(h.path, relative_to)},
                   {"girth_points", h.girth_points}};
      if (h.scale != 1.0) j["hull"]["scale"] = h.scale;
      break;
    case HullSource::Kind::kWigley:
      j["hull"]["wigley"] = {{"length_m", h.wigley_length_m}, {"beam_m", h.wigley_beam_m},
                             {"draft_m", h.wigley_draft_m},   {"depth_m", h.wigley_depth_m},
                             {"stations", h.wigley_stations}, {"waterlines", h.wigley_waterlines}};
      break;
    case HullSource::Kind::kNone:
      break;  // no "hull": the file's hydrostatics are "linear"
  }
  const Particulars& p = ship.particulars;
  j["particulars"] = {{"length_pp_m", p.length_pp_m},
                      {"beam_m", p.beam_m},
                      {"draft_m", p.draft_m},
                      {"depth_m", p.depth_m}};
  j["mass"] = {{"mass_kg", ship.mass_kg}};
  j["centre_of_gravity"] = {{"lcg_m", ship.centre_of_gravity_m.x()},
                            {"tcg_m", ship.centre_of_gravity_m.y()},
                            {"kg_m", ship.centre_of_gravity_m.z()}};
  j["radii_of_gyration"] = {{"roll_m", ship.radii_of_gyration_m.x()},
                            {"pitch_m", ship.radii_of_gyration_m.y()},
                            {"yaw_m", ship.radii_of_gyration_m.z()}};
  j["rudders"] = Out::array();
  for (const Rudder& r : ship.rudders) {
    j["rudders"].push_back({{"name", r.name},
                            {"area_m2", r.area_m2},
                            {"position_m", vector_json(r.position_m)},
                            {"span_m", r.span_m},
                            {"root_chord_m", r.root_chord_m},
                            {"tip_chord_m", r.tip_chord_m},
                            {"max_angle_deg", degrees(r.max_angle_rad)},
                            {"max_rate_deg_s", degrees(r.max_rate_rad_s)}});
  }
  j["propellers"] = Out::array();
  for (const Propeller& pr : ship.propellers) {
    Out q = {{"name", pr.name},
             {"diameter_m", pr.diameter_m},
             {"position_m", vector_json(pr.position_m)}};
    if (pr.open_water) {
      q["open_water"] = {{"advance_ratio", pr.open_water->advance_ratio},
                         {"thrust_coefficient", pr.open_water->thrust_coefficient}};
      if (!pr.open_water->torque_coefficient.empty()) {
        q["open_water"]["torque_coefficient"] = pr.open_water->torque_coefficient;
      }
    } else {
      q["thrust_coefficient"] = pr.thrust_coefficient.value_or(0.0);
    }
    j["propellers"].push_back(std::move(q));
  }
  j["model_constants"] = {{"hull_blocking", {{"c", ship.constants.hull_blocking.c}}},
                          {"rudder_blocking", {{"c", ship.constants.rudder_blocking.c}}},
                          {"slipstream_factor", ship.constants.slipstream_factor}};
  j["forces"] = forces_json(ship.forces);
  return j.dump(2) + "\n";
}

}  // namespace dissel
