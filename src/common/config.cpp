#include "common/config.h"

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include "common/errors.h"
#include "common/format.h"

namespace roughvib::config {

namespace {

const char* TypeName(Type t) {
  switch (t) {
    case Type::kNumber:
      return "number";
    case Type::kInteger:
      return "integer";
    case Type::kString:
      return "string";
    case Type::kBoolean:
      return "boolean";
    case Type::kObject:
      return "object";
    case Type::kArray:
      return "array";
  }
  return "?";
}

bool HasType(const nlohmann::json& v, Type t) {
  switch (t) {
    case Type::kNumber:
      return v.is_number();
    case Type::kInteger:
      return v.is_number_integer() || (v.is_number_float() && std::isfinite(v.get<double>()) &&
                                       v.get<double>() == std::floor(v.get<double>()));
    case Type::kString:
      return v.is_string();
    case Type::kBoolean:
      return v.is_boolean();
    case Type::kObject:
      return v.is_object();
    case Type::kArray:
      return v.is_array();
  }
  return false;
}

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string ShortDump(const nlohmann::json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

// min_length and pattern of a string (or of an array's string items).
void CheckString(const Field& f, const std::string& s, const std::string& source,
                 const std::string& path) {
  if (f.min_length && s.size() < *f.min_length)
    throw ConfigError(
        source, path,
        "\"" + s + "\" is too short (at least " + std::to_string(*f.min_length) + " characters)");
  if (!f.pattern.empty() && !std::regex_search(s, std::regex(f.pattern)))
    throw ConfigError(source, path, "\"" + s + "\" does not match " + f.pattern);
}

void CheckValue(const Field& f, const nlohmann::json& v, const std::string& source,
                const std::string& path) {
  if (!HasType(v, f.type)) {
    throw ConfigError(source, path,
                      "expected " + std::string(TypeName(f.type)) + ", got " + ShortDump(v));
  }
  if (f.type == Type::kNumber || f.type == Type::kInteger) {
    double x = v.get<double>();
    bool ok = std::isfinite(x);
    if (f.minimum) ok = ok && (f.exclusive_minimum ? x > *f.minimum : x >= *f.minimum);
    if (f.maximum) ok = ok && (f.exclusive_maximum ? x < *f.maximum : x <= *f.maximum);
    if (!ok) {
      throw ConfigError(source, path,
                        "value " + FormatNumber(x, 12) + (f.unit.empty() ? "" : " " + f.unit) +
                            " is outside the allowed range " + RangeRule(f));
    }
  }
  if (f.type == Type::kString) CheckString(f, v.get_ref<const std::string&>(), source, path);
  if (f.type == Type::kArray && f.min_items && v.size() < *f.min_items)
    throw ConfigError(source, path,
                      "expected at least " + std::to_string(*f.min_items) +
                          (*f.min_items == 1 ? " item" : " items") + ", got " +
                          std::to_string(v.size()));
  if (f.type == Type::kString && !f.enum_values.empty()) {
    const auto& s = v.get_ref<const std::string&>();
    bool found = false;
    std::string allowed;
    for (const auto& e : f.enum_values) {
      found = found || e == s;
      allowed += (allowed.empty() ? "" : ", ") + e;
    }
    if (!found) throw ConfigError(source, path, "\"" + s + "\" is not one of: " + allowed);
  }
  if (f.type == Type::kObject && f.object) f.object->Check(v, source, path);
  if (f.type == Type::kArray) {
    for (size_t i = 0; i < v.size(); ++i) {
      std::string p = path + "[" + std::to_string(i) + "]";
      if (f.object) {
        f.object->Check(v[i], source, p);
      } else if (f.item_type && !HasType(v[i], *f.item_type)) {
        throw ConfigError(
            source, p,
            "expected " + std::string(TypeName(*f.item_type)) + ", got " + ShortDump(v[i]));
      } else if (!f.item_types.empty()) {
        bool any = false;
        std::string names;
        for (Type t : f.item_types) {
          any = any || HasType(v[i], t);
          names += (names.empty() ? "" : " or ") + std::string(TypeName(t));
        }
        if (!any) throw ConfigError(source, p, "expected " + names + ", got " + ShortDump(v[i]));
      }
      if (v[i].is_string()) CheckString(f, v[i].get_ref<const std::string&>(), source, p);
    }
  }
}

nlohmann::json FieldSchema(const Field& f) {
  nlohmann::json s;
  if (f.type == Type::kObject && f.object) {
    s = f.object->JsonSchema();
  } else {
    s["type"] = TypeName(f.type);
  }
  std::string desc = f.description;
  if (!f.unit.empty()) desc += " Unit: " + f.unit + ".";
  if (!desc.empty()) s["description"] = desc;
  if (f.minimum) s[f.exclusive_minimum ? "exclusiveMinimum" : "minimum"] = *f.minimum;
  if (f.maximum) s[f.exclusive_maximum ? "exclusiveMaximum" : "maximum"] = *f.maximum;
  if (!f.enum_values.empty()) s["enum"] = f.enum_values;
  if (f.type == Type::kArray) {
    if (f.object) {
      s["items"] = f.object->JsonSchema();
    } else if (f.item_type) {
      s["items"] = {{"type", TypeName(*f.item_type)}};
    } else if (!f.item_types.empty()) {
      nlohmann::json types = nlohmann::json::array();
      for (Type t : f.item_types) types.push_back(TypeName(t));
      s["items"] = {{"type", types}};
    }
    if (s.contains("items") && s["items"].contains("type") && s["items"]["type"] == "string") {
      if (f.min_length) s["items"]["minLength"] = *f.min_length;
      if (!f.pattern.empty()) s["items"]["pattern"] = f.pattern;
    }
    if (f.min_items) s["minItems"] = *f.min_items;
  }
  if (f.type == Type::kString) {
    if (f.min_length) s["minLength"] = *f.min_length;
    if (!f.pattern.empty()) s["pattern"] = f.pattern;
  }
  if (!f.default_value.is_null()) s["default"] = f.default_value;
  return s;
}

}  // namespace

std::string RangeRule(const Field& f) {
  std::string r;
  if (f.minimum) r += FormatNumber(*f.minimum, 12) + (f.exclusive_minimum ? " < " : " <= ");
  r += f.key;
  if (f.maximum) r += (f.exclusive_maximum ? " < " : " <= ") + FormatNumber(*f.maximum, 12);
  if (!f.unit.empty()) r += " " + f.unit;
  if (!f.minimum && !f.maximum) r += " finite";
  return r;
}

const Field* ObjectSpec::Find(const std::string& key) const {
  for (const auto& f : fields)
    if (f.key == key) return &f;
  return nullptr;
}

nlohmann::json ObjectSpec::JsonSchema() const {
  nlohmann::json s = {{"type", "object"}};
  if (!title.empty()) s["title"] = title;
  if (!description.empty()) s["description"] = description;
  nlohmann::json props = nlohmann::json::object();
  nlohmann::json required = nlohmann::json::array();
  for (const auto& f : fields) {
    props[f.key] = FieldSchema(f);
    if (f.required) required.push_back(f.key);
  }
  s["properties"] = props;
  if (!required.empty()) s["required"] = required;
  s["additionalProperties"] = allow_additional;
  return s;
}

void ObjectSpec::Check(const nlohmann::json& j, const std::string& source,
                       const std::string& path) const {
  if (!j.is_object()) throw ConfigError(source, path, "expected an object, got " + ShortDump(j));
  for (auto it = j.begin(); it != j.end(); ++it) {
    const Field* f = Find(it.key());
    if (!f) {
      if (allow_additional) continue;
      std::string known;
      for (const auto& g : fields) known += (known.empty() ? "" : ", ") + g.key;
      throw ConfigError(source, Join(path, it.key()), "unknown key (known keys: " + known + ")");
    }
    CheckValue(*f, it.value(), source, Join(path, it.key()));
  }
  for (const auto& f : fields) {
    if (f.required && !j.contains(f.key))
      throw ConfigError(
          source, Join(path, f.key),
          "required key is missing" + (f.unit.empty() ? "" : " (unit " + f.unit + ")"));
  }
}

nlohmann::json SchemaDocument(const ObjectSpec& spec, const std::string& name) {
  nlohmann::json s = spec.JsonSchema();
  s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  s["$id"] = "https://roughvib.invalid/schema/" + name + ".schema.json";
  return s;
}

nlohmann::json ParseJson(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based; report line and column too.
    size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    size_t line = 1, col = 1;
    for (size_t i = 0; i < byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string what = e.what();
    auto pos = what.find("parse error");
    throw Error(source + ":" + std::to_string(line) + ":" + std::to_string(col) + " (byte " +
                std::to_string(byte) +
                "): invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  }
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(path + ": read error");
  return ParseJson(ss.str(), path);
}

void ApplyOverride(nlohmann::json& j, const std::string& assignment, const std::string& source) {
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(source, assignment, "override must read key.path=value");
  std::string path = assignment.substr(0, eq);
  std::string text = assignment.substr(eq + 1);
  nlohmann::json value;
  try {
    value = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error&) {
    value = text;  // bare words are strings: --set surface.kind=sawtooth
  }
  nlohmann::json* node = &j;
  std::string done;
  size_t start = 0;
  while (true) {
    size_t dot = path.find('.', start);
    std::string key =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) throw ConfigError(source, path, "empty key in override");
    done = Join(done, key);
    if (!node->is_object()) throw ConfigError(source, done, "cannot set a key inside a non-object");
    if (dot == std::string::npos) {
      (*node)[key] = value;
      return;
    }
    node = &(*node)[key];
    if (node->is_null()) *node = nlohmann::json::object();
    start = dot + 1;
  }
}

namespace {

std::string RangeText(const Field& f) {
  if (!f.minimum && !f.maximum) return "";
  std::string r;
  if (f.minimum) r += FormatNumber(*f.minimum, 12) + (f.exclusive_minimum ? " < " : " <= ");
  r += "x";
  if (f.maximum) r += (f.exclusive_maximum ? " < " : " <= ") + FormatNumber(*f.maximum, 12);
  return r;
}

std::string TypeText(const Field& f) {
  std::string t = TypeName(f.type);
  if (f.type == Type::kArray) {
    if (f.object)
      t = "array of objects";
    else if (f.item_type)
      t = std::string("array of ") + TypeName(*f.item_type);
    else if (!f.item_types.empty())
      t = "array of scalars";
  }
  if (!f.enum_values.empty()) {
    std::string e;
    for (const auto& v : f.enum_values) e += (e.empty() ? "" : " \\| ") + v;
    t += ": " + e;
  }
  return t;
}

std::string Cell(std::string s) {
  for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2)
    if (i == 0 || s[i - 1] != '\\') s.insert(i, "\\");
  return s;
}

void Rows(const ObjectSpec& spec, const std::string& path, std::string& out) {
  for (const auto& f : spec.fields) {
    const std::string key = path.empty() ? f.key : path + "." + f.key;
    const std::string item = f.type == Type::kArray && f.object ? key + "[]" : key;
    out += "| `" + item + "` | " + Cell(TypeText(f)) + " | " + f.unit + " | " + RangeText(f) +
           " | " +
           (f.required                  ? "required"
            : f.default_value.is_null() ? ""
                                        : "`" + Cell(f.default_value.dump()) + "`") +
           " | " + Cell(f.description) + " |\n";
    if (f.object) Rows(*f.object, item, out);
  }
}

}  // namespace

std::string MarkdownReference(const ObjectSpec& spec, const std::string& path) {
  std::string out;
  if (!spec.description.empty()) out += spec.description + "\n\n";
  out +=
      "| key | type | unit | range | default | description |\n| --- | --- | --- | --- | --- | --- "
      "|\n";
  Rows(spec, path, out);
  return out + "\n";
}

}  // namespace roughvib::config
