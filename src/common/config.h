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
                                             // matched in full, e.g. "^[^=]+=.*$"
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

// Reads and parses a JSON file. Throws roughvib::Error naming the file, line, column and byte
// offset of a syntax error, or the reason the file cannot be read.
nlohmann::json ReadJsonFile(const std::string& path);
// Parses JSON text; `source` names it in error messages.
nlohmann::json ParseJson(const std::string& text, const std::string& source);

// Applies "a.b.c=value" overrides (value parsed as JSON, else taken as a string) to `j`.
// Throws ConfigError for a malformed assignment.
void ApplyOverride(nlohmann::json& j, const std::string& assignment, const std::string& source);

// Human-readable rule of a field's range, e.g. "0 <= eps < 1".
std::string RangeRule(const Field& f);

}  // namespace roughvib::config
