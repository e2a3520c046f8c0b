#include "dissel/io/ship_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <set>
#include <system_error>
#include <utility>
#include <vector>

#include "dissel/core/error.h"
#include "dissel/geometry/wigley.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/offsets.h"
#include "dissel/io/stl.h"

namespace dissel {
namespace {

using Json = nlohmann::json;

constexpr double kDegree = std::numbers::pi / 180.0;
// Deeper nesting than any ship file needs; the cap keeps printing a value in a message
// (which recurses) safe on hostile input.
constexpr int kMaxDepth = 64;
constexpr int kMaxCount = 100'000;  // stations, waterlines, girth points

// ---------------------------------------------------------------------------------------
// Messages

std::string pointer_token(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

// A JSON value as it would appear in the file, shortened for a message.
std::string show(const Json& value) {
  constexpr std::size_t kMaxShown = 80;
  if (value.is_number_float() && !std::isfinite(value.get<double>())) return "a non-finite number";
  std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  if (text.size() > kMaxShown) text = text.substr(0, kMaxShown - 3) + "...";
  return text;
}

// A key in a message, as JSON writes it (quoted, escaped), shortened.
std::string show_key(const std::string& key) { return show(Json(key)); }

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

std::string join(std::initializer_list<const char*> keys, const char* last_separator) {
  std::string out;
  std::size_t i = 0;
  for (const char* k : keys) {
    if (i > 0) out += i + 1 == keys.size() ? last_separator : ", ";
    out += k;
    ++i;
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Syntax: a first pass with the SAX interface, which reports the position of a syntax
// error and catches what the DOM parser lets through silently (a key given twice, where
// the last one would win) or should not meet (absurd nesting).

std::string line_and_column(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

class SyntaxCheck : public nlohmann::json_sax<Json> {
 public:
  SyntaxCheck(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& key) override {
    Frame& f = frames_.back();
    if (!f.keys.insert(key).second) {
      throw InputError(source_, pointer() + "/" + pointer_token(key), "each key once in an object",
                       show_key(key) + " a second time");
    }
    f.current = pointer_token(key);
    return true;
  }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& error) override {
    // nlohmann's message repeats its own position; keep only what went wrong.
    std::string what = error.what();
    if (const auto at = what.find("column "); at != std::string::npos) {
      if (const auto colon = what.find(": ", at); colon != std::string::npos) {
        what = what.substr(colon + 2);
      }
    } else if (const auto bracket = what.find("] "); bracket != std::string::npos) {
      what = what.substr(bracket + 2);
    }
    throw InputError(source_, line_and_column(text_, position > 0 ? position - 1 : 0), "valid JSON",
                     what);
  }

 private:
  struct Frame {
    bool array = false;
    std::string token;    // this container's own token in its parent
    int next_index = 0;   // arrays: the index of the next element
    std::string current;  // objects: the token of the key being read
    std::set<std::string> keys;
  };

  std::string pointer() const {
    std::string p;
    for (std::size_t i = 1; i < frames_.size(); ++i) p += "/" + frames_[i].token;
    return p;
  }
  // The token under which the value now starting sits in its parent.
  std::string child_token() {
    if (frames_.empty()) return "";
    Frame& f = frames_.back();
    return f.array ? std::to_string(f.next_index++) : f.current;
  }
  bool value() {
    child_token();
    return true;
  }
  bool open(bool array) {
    std::string token = child_token();
    if (static_cast<int>(frames_.size()) >= kMaxDepth) {
      throw InputError(source_, pointer(),
                       "objects and arrays nested at most " + std::to_string(kMaxDepth) + " deep",
                       "deeper nesting");
    }
    Frame f;
    f.array = array;
    f.token = std::move(token);
    frames_.push_back(std::move(f));
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }

  std::string_view text_;
  const std::string& source_;
  std::vector<Frame> frames_;
};

// ---------------------------------------------------------------------------------------
// Schema: a JSON value that knows its JSON pointer, and an object view that rejects keys it
// does not know up front, so that a misspelt key is reported as such rather than as the
// missing key it was meant to be.

class Object;

class Value {
 public:
  Value(const Json& json, std::string pointer, const std::string& source)
      : json_(&json), pointer_(std::move(pointer)), source_(&source) {}

  const Json& json() const { return *json_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& source() const { return *source_; }

  [[noreturn]] void fail(const std::string& expected) const {
    throw InputError(*source_, pointer_, expected, show(*json_));
  }
  [[noreturn]] void fail(const std::string& expected, const std::string& found) const {
    throw InputError(*source_, pointer_, expected, found);
  }

  double number(const std::string& what) const {
    if (!json_->is_number()) fail(what);
    const double v = json_->get<double>();
    if (!std::isfinite(v)) fail(what);
    return v;
  }
  double positive(const std::string& what) const {
    const double v = number(what);
    if (!(v > 0.0)) fail(what);
    return v;
  }
  double non_negative(const std::string& what) const {
    const double v = number(what);
    if (!(v >= 0.0)) fail(what);
    return v;
  }
  // A number in (lo, hi].
  double in_range(double lo, double hi, const std::string& what) const {
    const double v = number(what);
    if (!(v > lo && v <= hi)) fail(what);
    return v;
  }
  int integer(int lo, int hi, const std::string& what) const {
    const std::string expected =
        what + ", an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
    if (json_->is_number_unsigned()) {
      const auto v = json_->get<std::uint64_t>();
      if (v > static_cast<std::uint64_t>(hi) || static_cast<std::int64_t>(v) < lo) fail(expected);
      return static_cast<int>(v);
    }
    if (json_->is_number_integer()) {
      const auto v = json_->get<std::int64_t>();
      if (v < lo || v > hi) fail(expected);
      return static_cast<int>(v);
    }
    fail(expected);
  }
  std::string string(const std::string& what) const {
    if (!json_->is_string()) fail(what);
    return json_->get<std::string>();
  }
  std::string non_empty_string(const std::string& what) const {
    std::string s = string(what);
    if (s.empty()) fail(what);
    return s;
  }
  std::vector<Value> array(const std::string& what) const {
    if (!json_->is_array()) fail(what);
    std::vector<Value> out;
    out.reserve(json_->size());
    for (std::size_t i = 0; i < json_->size(); ++i) {
      out.emplace_back((*json_)[i], pointer_ + "/" + std::to_string(i), *source_);
    }
    return out;
  }
  std::vector<double> numbers(const std::string& element) const {
    std::vector<double> out;
    for (const Value& v : array("an array of numbers (" + element + ")")) {
      out.push_back(v.number(element));
    }
    return out;
  }
  Eigen::Vector3d position() const {
    const std::string what = "a position [x, y, z] in m (hull frame: x from AP, y to port, z up)";
    const std::vector<Value> items = array(what);
    if (items.size() != 3) fail(what);
    return {items[0].number("a finite x in m"), items[1].number("a finite y in m"),
            items[2].number("a finite z in m")};
  }
  Object object(std::initializer_list<const char*> keys) const;

 private:
  const Json* json_;
  std::string pointer_;
  const std::string* source_;
};

class Object {
 public:
  Object(const Value& value, std::initializer_list<const char*> keys) : value_(value) {
    const std::string list = "an object with the keys " + join(keys, " and ");
    if (!value.json().is_object()) value.fail(list);
    for (const auto& item : value.json().items()) {
      const bool known =
          std::any_of(keys.begin(), keys.end(), [&](const char* k) { return item.key() == k; });
      if (!known) {
        throw InputError(value.source(), child_pointer(item.key()),
                         "one of the keys " + join(keys, " or "),
                         "the unknown key " + show_key(item.key()));
      }
    }
  }

  bool has(const char* key) const { return value_.json().contains(key); }

  Value operator[](const char* key) const {
    const auto it = value_.json().find(key);
    if (it == value_.json().end()) {
      throw InputError(value_.source(), child_pointer(key),
                       "the required key \"" + std::string(key) + "\"", "no such key");
    }
    return Value(*it, child_pointer(key), value_.source());
  }

  std::optional<Value> optional(const char* key) const {
    if (!has(key)) return std::nullopt;
    return (*this)[key];
  }

  // Which of `alternatives` is present; exactly one must be.
  std::string exactly_one_of(std::initializer_list<const char*> alternatives) const {
    std::vector<std::string> present;
    for (const char* k : alternatives) {
      if (has(k)) present.emplace_back(k);
    }
    if (present.size() != 1) {
      std::string found = present.empty() ? "none of them" : "";
      for (std::size_t i = 0; i < present.size(); ++i) {
        found += (i == 0 ? "" : " and ") + ("\"" + present[i] + "\"");
      }
      throw InputError(value_.source(), value_.pointer(),
                       "exactly one of the keys " + join(alternatives, " or "), found);
    }
    return present.front();
  }

  const Value& value() const { return value_; }

 private:
  std::string child_pointer(std::string_view key) const {
    return value_.pointer() + "/" + pointer_token(key);
  }

  Value value_;
};

Object Value::object(std::initializer_list<const char*> keys) const { return Object(*this, keys); }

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
    r.position_m = o["position_m"].position();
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
    p.position_m = o["position_m"].position();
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

void read_notes(const Value& v) {
  const char* what = "a string or an array of strings";
  if (v.json().is_string()) return;
  for (const Value& line : v.array(what)) line.string(what);
}

TriangleMesh build_hull(const HullSource& h, const std::string& source) {
  switch (h.kind) {
    case HullSource::Kind::kStl:
      return load_stl_mesh(h.path);
    case HullSource::Kind::kOffsets:
      return mesh_from_offsets(read_offsets_csv(h.path), h.girth_points);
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
  SyntaxCheck check(text, source);
  Json::sax_parse(text, &check);
  const Json json = Json::parse(text);

  const Value root(json, "", source);
  const Object o =
      root.object({"name", "notes", "water", "hull", "particulars", "mass", "centre_of_gravity",
                   "radii_of_gyration", "rudders", "propellers", "model_constants"});
  Ship ship;
  ship.source_file = source;
  ship.name = o["name"].non_empty_string("a non-empty ship name");
  if (auto v = o.optional("notes")) read_notes(*v);
  if (auto v = o.optional("water")) {
    ship.water =
        read_water(v->object({"density_kg_m3", "kinematic_viscosity_m2_s", "gravity_m_s2"}));
  }
  ship.hull_source =
      read_hull(o["hull"].object({"stl", "offsets", "girth_points", "wigley"}), base_dir);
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
  j["water"] = {{"density_kg_m3", ship.water.density_kg_m3},
                {"kinematic_viscosity_m2_s", ship.water.kinematic_viscosity_m2_s},
                {"gravity_m_s2", ship.water.gravity_m_s2}};
  const HullSource& h = ship.hull_source;
  switch (h.kind) {
    case HullSource::Kind::kStl:
      j["hull"] = {{"stl", hull_path_text(h.path, relative_to)}};
      break;
    case HullSource::Kind::kOffsets:
      j["hull"] = {{"offsets", hull_path_text(h.path, relative_to)},
                   {"girth_points", h.girth_points}};
      break;
    case HullSource::Kind::kWigley:
      j["hull"]["wigley"] = {{"length_m", h.wigley_length_m}, {"beam_m", h.wigley_beam_m},
                             {"draft_m", h.wigley_draft_m},   {"depth_m", h.wigley_depth_m},
                             {"stations", h.wigley_stations}, {"waterlines", h.wigley_waterlines}};
      break;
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
  return j.dump(2) + "\n";
}

}  // namespace dissel
