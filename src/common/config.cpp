#include "common/config.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <string_view>
#include <utility>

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

// At most n bytes of s for a message: its first n - 3 and "..." when longer.
std::string Cut(std::string_view s, std::size_t n) {
  return s.size() <= n ? std::string(s) : std::string(s.substr(0, n - 3)) + "...";
}

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// min_length and pattern of a string (or of an array's string items).
void CheckString(const Field& f, const std::string& s, const std::string& source,
                 const std::string& path) {
  if (f.min_length && s.size() < *f.min_length)
    throw ConfigError(
        source, path,
        ShortDump(s) + " is too short (at least " + std::to_string(*f.min_length) + " characters)");
  // std::regex (libstdc++) recurses once per character matched: a 100 KB string overflowed the
  // stack. Strings checked against a pattern (key=value assignments) are short; longer ones are
  // refused before the match.
  if (!f.pattern.empty() && s.size() > kMaxPatternBytes)
    throw ConfigError(source, path,
                      ShortDump(s) + " is " + std::to_string(s.size()) + " bytes long, above the " +
                          std::to_string(kMaxPatternBytes) + " a value matched against " +
                          f.pattern + " may have");
  if (!f.pattern.empty() && !std::regex_search(s, std::regex(f.pattern)))
    throw ConfigError(source, path, ShortDump(s) + " does not match " + f.pattern);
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
    if (!found) throw ConfigError(source, path, ShortDump(s) + " is not one of: " + allowed);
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

namespace {

// Compact JSON of `v` appended to `out` until `out` holds `budget` characters: the same text
// as v.dump() for what it writes. Every call appends before it recurses, so the work is bounded
// by the budget; `depth` bounds the stack (a value built in code is not depth-checked).
void BoundedDump(const nlohmann::json& v, std::size_t budget, int depth, std::string& out) {
  constexpr auto kReplace = nlohmann::json::error_handler_t::replace;
  if (out.size() >= budget) return;
  if (v.is_string()) {
    const auto& str = v.get_ref<const std::string&>();
    const std::size_t room = budget - out.size();
    out += nlohmann::json(str.size() > room ? str.substr(0, room) : str)
               .dump(-1, ' ', false, kReplace);
    return;
  }
  if (!v.is_structured()) {
    out += v.dump(-1, ' ', false, kReplace);
    return;
  }
  const bool object = v.is_object();
  out += object ? '{' : '[';
  if (depth >= 32 && !v.empty()) {
    out += "...";
    return;
  }
  bool first = true;
  for (auto it = v.begin(); it != v.end() && out.size() < budget; ++it) {
    if (!first) out += ',';
    first = false;
    if (object) {
      BoundedDump(nlohmann::json(it.key()), budget, depth + 1, out);
      out += ':';
    }
    BoundedDump(*it, budget, depth + 1, out);
  }
  out += object ? '}' : ']';
}

// 1-based line and column of byte `byte` (0-based) of `text`.
std::pair<std::size_t, std::size_t> LineColumn(const std::string& text, std::size_t byte) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

std::string Where(const std::string& text, const std::string& source, std::size_t byte) {
  const auto [line, col] = LineColumn(text, byte);
  return source + ":" + std::to_string(line) + ":" + std::to_string(col) + " (byte " +
         std::to_string(byte) + ")";
}

// True when the JSON number `t` (as written: -?digits[.digits][e[+-]digits]) is beyond the
// largest double. Called only when std::from_chars said "out of range", which is also what it
// says for numbers too small for a double (1e-999, which reads as 0 like strtod does): the
// decimal exponent of the leading digit tells the two apart.
bool Overflows(std::string_view t) {
  std::size_t i = t.empty() || t[0] != '-' ? 0 : 1;
  bool seen = false, fraction = false;
  long long lead = 0, after_point = 0;  // 123 -> 2, 0.001 -> -3
  for (; i < t.size() && t[i] != 'e' && t[i] != 'E'; ++i) {
    if (t[i] == '.') {
      fraction = true;
      continue;
    }
    if (fraction) ++after_point;
    if (!seen && t[i] != '0') {
      seen = true;
      lead = fraction ? -after_point : 0;
    } else if (seen && !fraction) {
      ++lead;
    }
  }
  if (!seen) return false;  // zero
  long long exponent = 0;
  if (i < t.size()) {
    ++i;
    const bool negative = i < t.size() && t[i] == '-';
    if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
    for (;
         i < t.size() && std::isdigit(static_cast<unsigned char>(t[i])) && exponent < 1'000'000'000;
         ++i)
      exponent = exponent * 10 + (t[i] - '0');
    if (negative) exponent = -exponent;
  }
  return lead + exponent > 0;
}

// One container open at the scan's position: its key (objects) or index (arrays) so far.
struct ScanFrame {
  bool object = false;
  bool want_key = false;  // objects: the next string is a key
  std::string_view key;
  std::size_t index = 0;
};

// "body.mass_kg", "recordings[3].file": the key path of the value the scan is at, each key cut
// to 40 bytes and the middle of a long path left out, so that the message stays short.
std::string ScanPath(const std::string& base, const std::vector<ScanFrame>& stack) {
  std::string path = base;
  const std::size_t n = stack.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (n > 8 && k == 3) {
      path += "...(" + std::to_string(n - 7) + " more levels)...";
      k = n - 4;
    }
    const ScanFrame& f = stack[k];
    if (!f.object) {
      path += "[" + std::to_string(f.index) + "]";
    } else if (!f.want_key) {
      path += (path.empty() ? "" : ".") + Cut(f.key, 40);
    }
  }
  return path.empty() ? "(top level)" : path;
}

// One pass over `text` (O(n), no recursion) before nlohmann parses it: nesting deeper than
// limits.max_depth and numbers beyond a double are errors here, with the byte offset and key
// path of the value. Text that is not JSON is left to nlohmann's syntax errors.
// base_path, base_depth: where the text goes in a larger value (a --set value under its key).
void ScanJson(const std::string& text, const std::string& source, const JsonLimits& limits,
              const std::string& base_path = "", std::size_t base_depth = 0) {
  std::vector<ScanFrame> stack;
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n; ++i) {
    const char c = text[i];
    if (c == '"') {
      std::size_t j = i + 1;
      while (j < n && text[j] != '"') j += text[j] == '\\' ? 2 : 1;
      if (!stack.empty() && stack.back().object && stack.back().want_key) {
        stack.back().key = std::string_view(text).substr(i + 1, std::min(j, n) - i - 1);
        stack.back().want_key = false;
      }
      i = j;
    } else if (c == '[' || c == '{') {
      if (base_depth + stack.size() >= limits.max_depth)
        throw Error(Where(text, source, i) + ": " + ScanPath(base_path, stack) +
                    ": JSON nested deeper than " + std::to_string(limits.max_depth) +
                    " levels (arrays and objects inside one another), the most roughvib reads; "
                    "its layouts nest a few levels: is this file damaged or another kind?");
      stack.push_back({c == '{', c == '{', {}, 0});
    } else if (c == ']' || c == '}') {
      if (!stack.empty()) stack.pop_back();
    } else if (c == ',' && !stack.empty()) {
      if (stack.back().object)
        stack.back().want_key = true;
      else
        ++stack.back().index;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      std::size_t j = i;
      while (j < n && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '-' ||
                       text[j] == '+' || text[j] == '.' || text[j] == 'e' || text[j] == 'E'))
        ++j;
      const std::string_view t = std::string_view(text).substr(i, j - i);
      double x = 0;
      const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
      if (r.ec == std::errc::result_out_of_range && Overflows(t)) {
        const std::string shown = Cut(t, 40);
        throw Error(Where(text, source, i) + ": " + ScanPath(base_path, stack) + ": number " +
                    shown + " is beyond the range of a double (|x| <= " +
                    FormatNumber(std::numeric_limits<double>::max(), 4) +
                    "): expected a finite number");
      }
      i = j - 1;
    }
  }
}

}  // namespace

std::string ShortDump(const nlohmann::json& v, std::size_t max_chars) {
  std::string s;
  // A few characters past the cut, so that a value of exactly max_chars is not cut.
  BoundedDump(v, max_chars + 1, 0, s);
  if (s.size() > max_chars) s = s.substr(0, max_chars > 3 ? max_chars - 3 : 0) + "...";
  return s;
}

nlohmann::json ParseJson(const std::string& text, const std::string& source,
                         const JsonLimits& limits) {
  ScanJson(text, source, limits);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based; report line and column too.
    size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    std::string what = e.what();
    auto pos = what.find("parse error");
    throw Error(Where(text, source, byte) +
                ": invalid JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const nlohmann::json::out_of_range& e) {
    // ScanJson refuses every number nlohmann would (406); kept so that none is "internal".
    throw Error(source + ": invalid JSON: " + e.what());
  }
}

nlohmann::json ReadJsonFile(const std::string& path, const JsonLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(path + ": read error");
  return ParseJson(ss.str(), path, limits);
}

void ApplyOverride(nlohmann::json& j, const std::string& assignment, const std::string& source_in) {
  // The source names the assignment, which may be long: messages keep its first 160 bytes.
  const std::string source = Cut(source_in, 160);
  auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(source, Cut(assignment, 60), "override must read key.path=value");
  const std::string path = assignment.substr(0, eq), shown = Cut(path, 120);
  std::string text = assignment.substr(eq + 1);
  // The value goes `levels` objects down (one per key): with its own nesting, the result must
  // be within the one depth limit of every JSON input.
  const std::size_t levels =
      static_cast<std::size_t>(std::count(path.begin(), path.end(), '.')) + 1;
  const std::size_t max_depth = JsonLimits{}.max_depth;
  if (levels >= max_depth)
    throw ConfigError(source, shown,
                      "key path of " + std::to_string(levels) +
                          " keys: the file would nest deeper than " + std::to_string(max_depth) +
                          " levels, the most roughvib reads");
  nlohmann::json value;
  // A value that starts like a number, array or object must be within ParseJson's limits
  // (--set load_N=1e999 is an error, not the string "1e999"); text that is not JSON is a bare
  // word, a string: --set surface.kind=sawtooth, --set name=3rd-run.
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos &&
      (text[first] == '[' || text[first] == '{' || text[first] == '-' ||
       std::isdigit(static_cast<unsigned char>(text[first]))))
    ScanJson(text, source + " value", JsonLimits{}, shown, levels);
  try {
    value = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    value = text;
  }
  nlohmann::json* node = &j;
  std::string done;
  size_t start = 0;
  while (true) {
    size_t dot = path.find('.', start);
    std::string key =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) throw ConfigError(source, shown, "empty key in override");
    done = Join(done, key);
    if (!node->is_object())
      throw ConfigError(source, Cut(done, 120), "cannot set a key inside a non-object");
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
