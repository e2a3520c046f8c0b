// Strict reading of JSON input files (the ship file, the case file): every fault stops with
// an InputError(source, location, expected, found) that names the file, the place and what
// was wrong, never a silent default.
//
// Reading happens in two passes. JsonDocument first runs a syntax pass that reports a
// syntax error as "line L, column C" and refuses what nlohmann's DOM parser lets through
// or should not meet: a key given twice in one object (the DOM keeps the last) and nesting
// deeper than JsonReadOptions::max_depth. Then the schema pass walks the document with
// JsonValue, a value that knows its JSON pointer ("/rudders/0/area_m2"), and JsonObject,
// an object view that refuses, up front, every key not in the list it is given, so that a
// misspelt key is reported as unknown rather than as the missing key it was meant to be.
// The typed getters (number, positive, integer, string, ...) take the `expected` text of
// the message: what the value should have been, in the user's terms and units.
//
//   const JsonDocument doc = read_json_document(path);
//   const JsonObject top = doc.root().object({"name", "speed_kn", "rudders"});
//   const std::string name = top["name"].non_empty_string("a non-empty name");  // required
//   double speed_kn = 10.0;
//   if (auto v = top.optional("speed_kn")) speed_kn = v->positive("a positive speed in kn");
//   for (const JsonValue& r : top["rudders"].array("an array of rudders")) {
//     const JsonObject o = r.object({"area_m2"});
//     o["area_m2"].positive("a positive area in m^2");
//   }
//   // ship.json: /rudders/1/area_m2: expected a positive area in m^2, found -2
//   // ship.json: /rudders/0/aera_m2: expected one of the keys area_m2, found the unknown
//   //            key "aera_m2"
//
// For checks a getter does not cover, read the value through json() and report with
// fail(expected), which shows the value as found, or fail(expected, found).
#pragma once

#include <cstddef>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dissel/core/model_choices.h"

namespace dissel {

struct JsonReadOptions {
  // Objects and arrays nested deeper than this are refused in the syntax pass. The cap
  // keeps code that recurses over a value (printing one in a message) safe on hostile input.
  int max_depth = 64;
  // How a list of keys reads in a message: "a, b and c" for the object's keys and "a, b or
  // c" for the choice among them (kProse), or "a, b, c" in both places (kCommas).
  enum class KeyList { kProse, kCommas };
  KeyList key_list = KeyList::kProse;
};

// A JSON value as it would appear in the file, shortened to 80 characters for a message
// ("a non-finite number" for one that JSON cannot write).
std::string show_json(const nlohmann::json& value);

// `key` escaped as one reference token of a JSON pointer (RFC 6901: "~" as "~0", "/" as "~1").
std::string json_pointer_token(std::string_view key);

class JsonValue;

// A parsed document and the name it has in messages. Values point into it, so it stays in
// place: it can be neither copied nor moved (read_json_document returns it all the same).
class JsonDocument {
 public:
  // Runs the syntax pass and parses `text`. Throws InputError(source, "line L, column C",
  // "valid JSON", what went wrong) for a syntax error; InputError(source, "/pointer/key",
  // "each key once in an object", ...) for a duplicate key; InputError(source, pointer,
  // "objects and arrays nested at most N deep", "deeper nesting") beyond max_depth.
  JsonDocument(std::string_view text, std::string source, const JsonReadOptions& options = {});
  JsonDocument(const JsonDocument&) = delete;
  JsonDocument& operator=(const JsonDocument&) = delete;

  const nlohmann::json& json() const { return json_; }
  const std::string& source() const { return source_; }
  const JsonReadOptions& options() const { return options_; }
  JsonValue root() const;

 private:
  std::string source_;
  JsonReadOptions options_;
  nlohmann::json json_;
};

// Reads the file (dissel/io/atomic_file.h: read_file) and parses it; the path is the source.
JsonDocument read_json_document(const std::string& path, const JsonReadOptions& options = {});

class JsonObject;

// A value of a document and its JSON pointer ("" for the root). Cheap to copy; valid while
// its document lives. Every getter throws InputError(source, pointer, expected, found),
// `found` being the value as written (show_json) unless said otherwise.
class JsonValue {
 public:
  JsonValue(const JsonDocument& document, const nlohmann::json& json, std::string pointer)
      : document_(&document), json_(&json), pointer_(std::move(pointer)) {}

  const nlohmann::json& json() const { return *json_; }
  const std::string& pointer() const { return pointer_; }
  const std::string& source() const { return document_->source(); }
  const JsonDocument& document() const { return *document_; }

  [[noreturn]] void fail(const std::string& expected) const;
  [[noreturn]] void fail(const std::string& expected, const std::string& found) const;

  // A finite number.
  double number(const std::string& expected) const;
  double positive(const std::string& expected) const;                        // > 0
  double non_negative(const std::string& expected) const;                    // >= 0
  double in_range(double lo, double hi, const std::string& expected) const;  // in (lo, hi]
  // In [lo, hi), or [lo, hi] when `closed`.
  double from_up_to(double lo, double hi, bool closed, const std::string& expected) const;
  // A whole number in [lo, hi]; the message adds ", an integer from LO to HI" to `expected`.
  int integer(int lo, int hi, const std::string& expected) const;
  std::string string(const std::string& expected) const;
  std::string non_empty_string(const std::string& expected) const;
  bool boolean(const std::string& expected) const;
  // One of a fixed list of names; the message lists them ("one of a, b, c").
  std::string choice(std::initializer_list<const char*> names) const;
  std::string choice(std::span<const char* const> names) const;
  // The elements of an array, each with its own pointer ("/list/0", "/list/1", ...).
  std::vector<JsonValue> array(const std::string& expected) const;
  // An array of finite numbers; `element` is what one number is ("a time in s").
  std::vector<double> numbers(const std::string& element) const;
  // The value as an object whose keys all come from `keys` (see JsonObject).
  JsonObject object(std::initializer_list<const char*> keys) const;
  JsonObject object(std::span<const char* const> keys) const;

 private:
  const JsonDocument* document_;
  const nlohmann::json* json_;
  std::string pointer_;
};

// An object whose keys were checked against a list: constructing one throws
// InputError(source, pointer, "an object with the keys ...", found) for a value that is no
// object, and InputError(source, pointer + "/key", "one of the keys ...", "the unknown key
// \"key\"") for the first key not in the list. Which keys are required is up to the caller:
// operator[] for those, optional() for the rest.
class JsonObject {
 public:
  JsonObject(const JsonValue& value, std::span<const char* const> keys);
  JsonObject(const JsonValue& value, std::initializer_list<const char*> keys)
      : JsonObject(value, std::span<const char* const>(keys.begin(), keys.size())) {}

  bool has(const char* key) const { return value_.json().contains(key); }
  // A required key: InputError(source, pointer + "/key", "the required key \"key\"",
  // "no such key") when absent.
  JsonValue operator[](const char* key) const;
  std::optional<JsonValue> optional(const char* key) const;
  // Which of `alternatives` is present; InputError unless exactly one is.
  std::string exactly_one_of(std::initializer_list<const char*> alternatives) const;

  const JsonValue& value() const { return value_; }
  const std::string& pointer() const { return value_.pointer(); }

 private:
  std::string child_pointer(std::string_view key) const;

  JsonValue value_;
};

inline JsonValue JsonDocument::root() const { return JsonValue(*this, json_, ""); }

// Sets each (JSON pointer, value) in `json` (a design sweep's variant of a ship file,
// docs/sweep.md): every pointer below the root, its parent already in `json`. InputError
// (source, the pointer, ...) otherwise, `what` naming the document in the message.
void set_at_pointers(nlohmann::json& json, const std::vector<std::pair<std::string, nlohmann::json>>& values,
                     const std::string& source, const std::string& what);

// A model choice (core/model_choices.h) by its name: "one of" its names, in their order.
template <class E>
E choice_of(const JsonValue& value) {
  return *enum_from_name<E>(value.choice(std::span<const char* const>(EnumNames<E>::names)));
}

}  // namespace dissel
