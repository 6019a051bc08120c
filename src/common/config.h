// One description per configuration object drives the strict JSON parser, the JSON Schema in
// data_schema/ and the docs (docs/style.md, practice 10). Later modules (scenes, fit specs,
// campaigns) describe their files with the same ObjectSpec.
#pragma once
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace roughvib::config {

enum class Type { kNumber, kInteger, kString, kBoolean, kObject, kArray };

// The longest string ObjectSpec::Check matches against a Field::pattern: std::regex recurses per
// character (a 100 KB string overflowed an 8 MiB stack; 20 KB did not), so longer ones are
// refused before the match.
constexpr std::size_t kMaxPatternBytes = 4096;

struct ObjectSpec;

// One key of a JSON object.
struct Field {
  std::string key;
  Type type = Type::kNumber;
  std::string unit;         // SI unit shown in messages and the schema ("" = dimensionless)
  std::string description;  // one sentence for the schema and the docs
  bool required = true;
  std::optional<double> minimum, maximum;  // numbers only
  bool exclusive_minimum = false, exclusive_maximum = false;
  std::vector<std::string> enum_values;      // strings only; empty = any string
  std::shared_ptr<const ObjectSpec> object;  // kObject, or the items of a kArray of objects
  std::optional<Type> item_type;             // kArray of scalars
  std::vector<Type> item_types;              // kArray of scalars of several types (any of them)
  std::optional<std::size_t> min_items;      // arrays
  std::optional<std::size_t> min_length;     // strings (and the string items of an array)
  std::string pattern;                       // strings (and string items): ECMAScript regex,
                                             // matched in full, e.g. "^[^=]+=.*$"; such strings
                                             // may have at most kMaxPatternBytes
  nlohmann::json default_value;              // null = no default; documented in the schema
};

struct ObjectSpec {
  std::string title;
  std::string description;
  std::vector<Field> fields;
  bool allow_additional = false;  // unknown keys are errors unless this is set

  // JSON Schema (draft 2020-12) of this object, nested objects inline.
  nlohmann::json JsonSchema() const;
  // Throws ConfigError(source, key path, ...) for unknown keys, missing required keys, wrong types,
  // out-of-range numbers and values outside an enum. `path` is the key path of `j` itself.
  void Check(const nlohmann::json& j, const std::string& source,
             const std::string& path = "") const;
  const Field* Find(const std::string& key) const;
};

// The JSON Schema document of a file layout: spec.JsonSchema() with "$schema" (draft 2020-12)
// and "$id" (https://roughvib.invalid/schema/NAME.schema.json), as committed in data_schema/.
nlohmann::json SchemaDocument(const ObjectSpec& spec, const std::string& name);

// The key reference of a layout as Markdown: one row per key path with its type, unit, range,
// default and description (the docs' half of "one description").
std::string MarkdownReference(const ObjectSpec& spec, const std::string& path = "");

// The limits every JSON input of roughvib is read under (campaign.json, scenes, fit specs,
// --params, --set values, sweep specs, the cache, JSON in HDF5 attributes): all of them go through
// ParseJson. Both are checked by one linear scan of the text before nlohmann builds the value, so
// nothing ever walks a value that breaks them.
struct JsonLimits {
  // Arrays and objects nested inside one another (the top-level value is depth 1). The code that
  // walks a value (schema checks, dump, comparison) recurses once per level: a value nested
  // 100,000 deep overflowed its stack. 256 is far beyond any layout roughvib reads (scenes and
  // campaigns nest at most 5 deep) and far below the ~50,000 levels an 8 MiB stack holds.
  std::size_t max_depth = 256;
};

// Reads and parses a JSON file. Throws roughvib::Error naming the file, line, column and byte
// offset of a syntax error, or the reason the file cannot be read.
nlohmann::json ReadJsonFile(const std::string& path, const JsonLimits& limits = {});
// Parses JSON text; `source` names it in error messages. Throws roughvib::Error naming source,
// line, column and byte offset for: a syntax error; nesting deeper than limits.max_depth; a
// number outside the range of a double (1e999, -1e999: |x| > 1.797e308; tiny numbers such as
// 1e-999 read as 0, as strtod does), with the key path of the value and the number as written.
nlohmann::json ParseJson(const std::string& text, const std::string& source,
                         const JsonLimits& limits = {});

// At most `max_chars` characters of `v` as compact JSON ("..." at the end when cut), for error
// messages. Bounded in time and stack whatever `v` holds: it serialises only what it prints
// (never dumps the whole value first) and stops descending 32 levels down. Strings are cut
// before they are escaped; invalid UTF-8 is replaced (U+FFFD), never thrown on.
std::string ShortDump(const nlohmann::json& v, std::size_t max_chars = 60);

// Applies "a.b.c=value" overrides (value parsed as JSON, else taken as a string) to `j`.
// Throws ConfigError for a malformed assignment, a key path deeper than JsonLimits::max_depth,
// and a value that starts like a JSON number, array or object but breaks ParseJson's limits
// (--set load_N=1e999 is an error, not the string "1e999").
void ApplyOverride(nlohmann::json& j, const std::string& assignment, const std::string& source);

// Human-readable rule of a field's range, e.g. "0 <= eps < 1".
std::string RangeRule(const Field& f);

}  // namespace roughvib::config
