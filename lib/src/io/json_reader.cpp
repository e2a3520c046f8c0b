#include "dissel/io/json_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

#include "dissel/core/error.h"
#include "dissel/io/atomic_file.h"
#include "dissel/io/text.h"

namespace dissel {
namespace {

using Json = nlohmann::json;
using Keys = std::span<const char* const>;

// A key in a message, as JSON writes it (quoted, escaped), shortened.
std::string show_key(const std::string& key) { return show_json(Json(key)); }

std::string join(Keys keys, const char* last_separator) {
  std::string out;
  std::size_t i = 0;
  for (const char* k : keys) {
    if (i > 0) out += i + 1 == keys.size() ? last_separator : ", ";
    out += k;
    ++i;
  }
  return out;
}

// A list of keys in the document's style: `last_separator` before the last one, or commas.
std::string key_list(const JsonDocument& document, Keys keys, const char* last_separator) {
  const bool prose = document.options().key_list == JsonReadOptions::KeyList::kProse;
  return join(keys, prose ? last_separator : ", ");
}

// ---------------------------------------------------------------------------------------
// Syntax: a first pass with the SAX interface, which reports the position of a syntax
// error and catches what the DOM parser lets through silently (a key given twice, where
// the last one would win) or should not meet (absurd nesting).

class SyntaxCheck : public nlohmann::json_sax<Json> {
 public:
  SyntaxCheck(std::string_view text, const std::string& source, int max_depth)
      : text_(text), source_(source), max_depth_(max_depth) {}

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
      throw InputError(source_, pointer() + "/" + json_pointer_token(key),
                       "each key once in an object", show_key(key) + " a second time");
    }
    f.current = json_pointer_token(key);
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
    if (static_cast<int>(frames_.size()) >= max_depth_) {
      throw InputError(source_, pointer(),
                       "objects and arrays nested at most " + std::to_string(max_depth_) + " deep",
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
  int max_depth_;
  std::vector<Frame> frames_;
};

Json parse_checked(std::string_view text, const std::string& source, int max_depth) {
  SyntaxCheck check(text, source, max_depth);
  Json::sax_parse(text, &check);
  return Json::parse(text);
}

}  // namespace

std::string show_json(const Json& value) {
  constexpr std::size_t kMaxShown = 80;
  if (value.is_number_float() && !std::isfinite(value.get<double>())) return "a non-finite number";
  std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  if (text.size() > kMaxShown) text = text.substr(0, kMaxShown - 3) + "...";
  return text;
}

std::string json_pointer_token(std::string_view key) {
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

// ---------------------------------------------------------------------------------------
// JsonDocument

JsonDocument::JsonDocument(std::string_view text, std::string source,
                           const JsonReadOptions& options)
    : source_(std::move(source)),
      options_(options),
      json_(parse_checked(text, source_, options_.max_depth)) {}

JsonDocument read_json_document(const std::string& path, const JsonReadOptions& options) {
  return JsonDocument(read_file(path), path, options);
}

// ---------------------------------------------------------------------------------------
// JsonValue

void JsonValue::fail(const std::string& expected) const {
  throw InputError(source(), pointer_, expected, show_json(*json_));
}

void JsonValue::fail(const std::string& expected, const std::string& found) const {
  throw InputError(source(), pointer_, expected, found);
}

double JsonValue::number(const std::string& expected) const {
  if (!json_->is_number()) fail(expected);
  const double v = json_->get<double>();
  if (!std::isfinite(v)) fail(expected);
  return v;
}

double JsonValue::positive(const std::string& expected) const {
  const double v = number(expected);
  if (!(v > 0.0)) fail(expected);
  return v;
}

double JsonValue::non_negative(const std::string& expected) const {
  const double v = number(expected);
  if (!(v >= 0.0)) fail(expected);
  return v;
}

double JsonValue::in_range(double lo, double hi, const std::string& expected) const {
  const double v = number(expected);
  if (!(v > lo && v <= hi)) fail(expected);
  return v;
}

double JsonValue::from_up_to(double lo, double hi, bool closed, const std::string& expected) const {
  const double v = number(expected);
  if (!(v >= lo && (closed ? v <= hi : v < hi))) fail(expected);
  return v;
}

int JsonValue::integer(int lo, int hi, const std::string& expected) const {
  const std::string what =
      expected + ", an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
  if (json_->is_number_unsigned()) {
    const auto v = json_->get<std::uint64_t>();
    if (v > static_cast<std::uint64_t>(hi) || static_cast<std::int64_t>(v) < lo) fail(what);
    return static_cast<int>(v);
  }
  if (json_->is_number_integer()) {
    const auto v = json_->get<std::int64_t>();
    if (v < lo || v > hi) fail(what);
    return static_cast<int>(v);
  }
  fail(what);
}

std::string JsonValue::string(const std::string& expected) const {
  if (!json_->is_string()) fail(expected);
  return json_->get<std::string>();
}

std::string JsonValue::non_empty_string(const std::string& expected) const {
  std::string s = string(expected);
  if (s.empty()) fail(expected);
  return s;
}

bool JsonValue::boolean(const std::string& expected) const {
  if (!json_->is_boolean()) fail(expected);
  return json_->get<bool>();
}

std::string JsonValue::choice(std::initializer_list<const char*> names) const {
  return choice(Keys(names.begin(), names.size()));
}

std::string JsonValue::choice(Keys names) const {
  const std::string what = "one of " + join(names, ", ");
  std::string s = string(what);
  if (std::none_of(names.begin(), names.end(), [&](const char* n) { return s == n; })) {
    fail(what);
  }
  return s;
}

std::vector<JsonValue> JsonValue::array(const std::string& expected) const {
  if (!json_->is_array()) fail(expected);
  std::vector<JsonValue> out;
  out.reserve(json_->size());
  for (std::size_t i = 0; i < json_->size(); ++i) {
    out.emplace_back(*document_, (*json_)[i], pointer_ + "/" + std::to_string(i));
  }
  return out;
}

std::vector<double> JsonValue::numbers(const std::string& element) const {
  std::vector<double> out;
  for (const JsonValue& v : array("an array of numbers (" + element + ")")) {
    out.push_back(v.number(element));
  }
  return out;
}

JsonObject JsonValue::object(std::initializer_list<const char*> keys) const {
  return JsonObject(*this, keys);
}

JsonObject JsonValue::object(Keys keys) const { return JsonObject(*this, keys); }

// ---------------------------------------------------------------------------------------
// JsonObject

JsonObject::JsonObject(const JsonValue& value, Keys keys) : value_(value) {
  const JsonDocument& document = value.document();
  if (!value.json().is_object())
    value.fail("an object with the keys " + key_list(document, keys, " and "));
  for (const auto& item : value.json().items()) {
    const bool known =
        std::any_of(keys.begin(), keys.end(), [&](const char* k) { return item.key() == k; });
    if (!known) {
      throw InputError(value.source(), child_pointer(item.key()),
                       "one of the keys " + key_list(document, keys, " or "),
                       "the unknown key " + show_key(item.key()));
    }
  }
}

JsonValue JsonObject::operator[](const char* key) const {
  const auto it = value_.json().find(key);
  if (it == value_.json().end()) {
    throw InputError(value_.source(), child_pointer(key),
                     "the required key \"" + std::string(key) + "\"", "no such key");
  }
  return JsonValue(value_.document(), *it, child_pointer(key));
}

std::optional<JsonValue> JsonObject::optional(const char* key) const {
  if (!has(key)) return std::nullopt;
  return (*this)[key];
}

std::string JsonObject::exactly_one_of(std::initializer_list<const char*> alternatives) const {
  std::vector<std::string> present;
  for (const char* k : alternatives) {
    if (has(k)) present.emplace_back(k);
  }
  if (present.size() != 1) {
    std::string found = present.empty() ? "none of them" : "";
    for (std::size_t i = 0; i < present.size(); ++i) {
      found += (i == 0 ? "" : " and ") + ("\"" + present[i] + "\"");
    }
    throw InputError(
        value_.source(), value_.pointer(),
        "exactly one of the keys " +
            key_list(value_.document(), Keys(alternatives.begin(), alternatives.size()), " or "),
        found);
  }
  return present.front();
}

std::string JsonObject::child_pointer(std::string_view key) const {
  return value_.pointer() + "/" + json_pointer_token(key);
}

void set_at_pointers(Json& json, const std::vector<std::pair<std::string, Json>>& values, const std::string& source,
                     const std::string& what) {
  for (const auto& [key, value] : values) {
    Json::json_pointer ptr;
    try {
      ptr = Json::json_pointer(key);
    } catch (const Json::exception&) {
      throw InputError(source, key, "a JSON pointer (RFC 6901)", show_key(key));
    }
    if (key.empty() || !json.contains(ptr.parent_pointer()))
      throw InputError(source, key, "a pointer whose parent exists in " + what, show_key(key));
    json[ptr] = value;
  }
}

}  // namespace dissel
