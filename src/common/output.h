// One description of an output struct, bound to its members: the Binding<T> idea of
// common/binding.h, for results. Each field is described once (key, unit, description, the
// outputs that carry it) and that one list writes the analysis cache entry and reads it back
// (strictly), writes summary.json, gives results.h5 its columns and arrays with their @units
// (report/internal/h5_table.h), generates data_schema/results.md, and lets a binding (the Python
// module, next) walk a struct: per field its key, unit, description and value (ForEach).
//
//   struct Point { double load_N = 0; std::optional<double> peak_Hz; std::string note; };
//   const output::Description<Point>& PointFields() {
//     static const auto d =
//         output::Description<Point>("point", "One operating point.", output::kSummary)
//             .Add("load_N", &Point::load_N, output::Doc("Load F.").Unit("N"))
//             .Add("peak_Hz", &Point::peak_Hz, output::Doc("Main peak.").Unit("Hz"))
//             .Add("note", &Point::note, output::Doc("A note.", output::kCache));
//     return d;
//   }
//   PointFields().Write(p, output::kSummary)  // {"load_N": 0.45, "peak_Hz": null}
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/binding.h"
#include "common/errors.h"
#include "common/json_optional.h"

namespace roughvib::output {

// The outputs a field reaches (a field may reach several: kCache | kSummary).
enum Target : unsigned {
  kCache = 1u << 0,    // the analysis cache entry: written, and read back by Read()
  kSummary = 1u << 1,  // summary.json (and `analyze --json`)
  kTable = 1u << 2,    // results.h5: a column of its table, or an array of its row's group
};
using Targets = unsigned;
inline constexpr Targets kModelOnly = 0;  // in the model (ForEach) only: no file carries it yet
inline constexpr Targets kEverywhere = kCache | kSummary | kTable;
inline constexpr Targets kAny = ~0u;  // Write/ForEach: every field, the model-only ones too

enum class Kind {
  kNumber,
  kInteger,
  kBoolean,
  kString,
  kNumbers,
  kStrings,
  kObject,
  kObjects,
  kJson
};
const char* KindName(Kind k);  // "number", "integer", ..., "array of numbers", "JSON"

// The unit of what a recording's channel measured ("m" for a displacement gauge, "m/s^2" for an
// accelerometer): not known to the description, given to a table when it is written.
inline constexpr const char* kChannelUnit = "(channel unit)";

struct Schema;

// One field of an output struct.
struct Field {
  std::string key;
  Kind kind = Kind::kNumber;
  std::string unit;  // SI unit ("" = none), or kChannelUnit
  std::string description;
  Targets targets = kModelOnly;
  bool nullable = false;                 // null in JSON, NaN in a table, when there is no value
  bool omit_empty = false;               // JSON: left out (not null, [] or "") when empty
  std::string table_key;                 // its name in results.h5, when not `key`
  std::string condition;                 // results.h5: written only when the writer says it holds
  std::vector<std::string> enum_values;  // kString fields written from an enum
  std::shared_ptr<const Schema> object;  // kObject, kObjects: the nested description
  bool computed = false;                 // derived from other members: written, never read back
  const std::string& TableKey() const { return table_key.empty() ? key : table_key; }
};

// The type-independent half of a description: what the docs and a table writer walk.
struct Schema {
  std::string title, description;
  std::vector<Field> fields;
};

// How a field is documented and where it goes (by default, where its description's fields go).
class Doc {
 public:
  explicit Doc(std::string description) { field.description = std::move(description); }
  Doc(std::string description, Targets to) : Doc(std::move(description)) { targets = to; }
  Doc& Unit(std::string u) { return field.unit = std::move(u), *this; }
  Doc& ChannelUnit() { return field.unit = kChannelUnit, *this; }
  Doc& TableKey(std::string k) { return field.table_key = std::move(k), *this; }
  Doc& When(std::string condition) { return field.condition = std::move(condition), *this; }
  Doc& OmitEmpty() { return field.omit_empty = true, *this; }
  Field field;
  std::optional<Targets> targets;
};

// Markdown rows "| key path | type | unit | description |" of the fields of `s` that reach
// `target`, nested objects expanded under their key ("records[].file").
std::string MarkdownFields(const Schema& s, Target target, const std::string& prefix = "");
// Text for a Markdown table cell ("|" escaped).
std::string MarkdownCell(const std::string& text);

namespace detail {
// How a member type is written and read: scalars, optionals of scalars, vectors of numbers or
// strings, JSON kept as it is.
template <typename V>
struct Value {
  static_assert(std::is_arithmetic_v<V> || std::is_same_v<V, std::string>,
                "an output field is a number, integer, boolean, string, optional, vector or JSON");
  static constexpr Kind kind = std::is_same_v<V, bool>       ? Kind::kBoolean
                               : std::is_integral_v<V>       ? Kind::kInteger
                               : std::is_floating_point_v<V> ? Kind::kNumber
                                                             : Kind::kString;
  static constexpr bool nullable = false;
  static nlohmann::json Write(const V& v) { return v; }
  static void Read(const nlohmann::json& j, V& v) { v = j.get<V>(); }
};
template <typename V>
struct Value<std::optional<V>> {
  static constexpr Kind kind = Value<V>::kind;
  static constexpr bool nullable = true;
  static nlohmann::json Write(const std::optional<V>& v) {
    if constexpr (std::is_same_v<V, double>)
      return JsonOrNull(v);  // also null for a value that is not finite
    else
      return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  }
  static void Read(const nlohmann::json& j, std::optional<V>& v) {
    v.reset();
    if (!j.is_null()) Value<V>::Read(j, v.emplace());
  }
};
template <typename V>
struct Value<std::vector<V>> {
  static_assert(std::is_floating_point_v<V> || std::is_same_v<V, std::string>,
                "a vector field holds numbers or strings");
  static constexpr Kind kind = std::is_floating_point_v<V> ? Kind::kNumbers : Kind::kStrings;
  static constexpr bool nullable = false;
  static nlohmann::json Write(const std::vector<V>& v) { return v; }
  static void Read(const nlohmann::json& j, std::vector<V>& v) { v = j.get<std::vector<V>>(); }
};
template <>
struct Value<nlohmann::json> {
  static constexpr Kind kind = Kind::kJson;
  static constexpr bool nullable = true;
  static nlohmann::json Write(const nlohmann::json& v) { return v; }
  static void Read(const nlohmann::json& j, nlohmann::json& v) { v = j; }
};
}  // namespace detail

template <typename T>
class Description {
 public:
  // A field's value as written for the targets `to` (nested objects write their fields that
  // reach `to`); and read back (`path` names the value in messages).
  using Getter = std::function<nlohmann::json(const T&, Targets to)>;
  using Setter = std::function<void(const nlohmann::json&, T&, Target from, const std::string&)>;
  struct Entry {
    Field field;
    Getter get;
    Setter set;  // empty for computed fields
  };

  // `targets`: where a field goes when its Doc does not say.
  Description(std::string title, std::string description, Targets targets = kModelOnly)
      : targets_(targets) {
    schema_->title = std::move(title);
    schema_->description = std::move(description);
  }

  // A member: a number, integer, boolean or string, an optional one (null when empty), a vector
  // of numbers or strings, or JSON kept as it is.
  template <typename V>
  Description& Add(const char* key, V T::*member, Doc doc) {
    using X = detail::Value<V>;
    return Push(
        key, X::kind, X::nullable, std::move(doc),
        [member](const T& t, Targets) { return X::Write(t.*member); },
        [member](const nlohmann::json& j, T& t, Target, const std::string&) {
          X::Read(j, t.*member);
        });
  }

  // An enum member (or an optional one), written by its names.
  template <typename E>
  requires std::is_enum_v<E> Description& Add(const char* key, E T::*member,
                                              const config::EnumNames<E>& names, Doc doc) {
    doc.field.enum_values = names.List();
    return Push(
        key, Kind::kString, false, std::move(doc),
        [member, &names](const T& t, Targets) { return nlohmann::json(names.Name(t.*member)); },
        [member, &names](const nlohmann::json& j, T& t, Target, const std::string& at) {
          t.*member = names.Parse(j.get<std::string>(), at);
        });
  }
  template <typename E>
  requires std::is_enum_v<E> Description& Add(const char* key, std::optional<E> T::*member,
                                              const config::EnumNames<E>& names, Doc doc) {
    doc.field.enum_values = names.List();
    return Push(
        key, Kind::kString, true, std::move(doc),
        [member, &names](const T& t, Targets) {
          const auto& v = t.*member;
          return v ? nlohmann::json(names.Name(*v)) : nlohmann::json(nullptr);
        },
        [member, &names](const nlohmann::json& j, T& t, Target, const std::string& at) {
          auto& v = t.*member;
          v.reset();
          if (!j.is_null()) v = names.Parse(j.get<std::string>(), at);
        });
  }

  // A nested object, an optional one (null when empty) or a vector of them, described by `sub`
  // (which must outlive this description: descriptions are function-local statics).
  template <typename U>
  Description& Add(const char* key, U T::*member, const Description<U>& sub, Doc doc) {
    doc.field.object = sub.schema();
    return Push(
        key, Kind::kObject, false, std::move(doc),
        [member, &sub](const T& t, Targets to) { return sub.Write(t.*member, to); },
        [member, &sub](const nlohmann::json& j, T& t, Target from, const std::string& at) {
          sub.ReadInto(j, t.*member, from, at);
        });
  }
  template <typename U>
  Description& Add(const char* key, std::optional<U> T::*member, const Description<U>& sub,
                   Doc doc) {
    doc.field.object = sub.schema();
    return Push(
        key, Kind::kObject, true, std::move(doc),
        [member, &sub](const T& t, Targets to) {
          const auto& v = t.*member;
          return v ? sub.Write(*v, to) : nlohmann::json(nullptr);
        },
        [member, &sub](const nlohmann::json& j, T& t, Target from, const std::string& at) {
          auto& v = t.*member;
          v.reset();
          if (!j.is_null()) sub.ReadInto(j, v.emplace(), from, at);
        });
  }
  template <typename U>
  Description& Add(const char* key, std::vector<U> T::*member, const Description<U>& sub, Doc doc) {
    doc.field.object = sub.schema();
    return Push(
        key, Kind::kObjects, false, std::move(doc),
        [member, &sub](const T& t, Targets to) {
          nlohmann::json a = nlohmann::json::array();
          for (const U& u : t.*member) a.push_back(sub.Write(u, to));
          return a;
        },
        [member, &sub](const nlohmann::json& j, T& t, Target from, const std::string& at) {
          if (!j.is_array()) throw Error(at + ": expected an array");
          auto& v = t.*member;
          v.assign(j.size(), U{});
          for (std::size_t i = 0; i < j.size(); ++i)
            sub.ReadInto(j[i], v[i], from, at + "[" + std::to_string(i) + "]");
        });
  }

  // A value computed from the struct (a count, an interval as [lo, hi], a block's message):
  // written, never read back, so never in the cache. `value(const T&)` returns a type Add takes.
  template <typename F>
  Description& Computed(const char* key, F value, Doc doc) {
    using V = std::decay_t<std::invoke_result_t<F, const T&>>;
    using X = detail::Value<V>;
    doc.field.computed = true;
    return Push(
        key, X::kind, X::nullable, std::move(doc),
        [value](const T& t, Targets) { return X::Write(value(t)); }, nullptr);
  }

  // The fields of member `member` (described by `sub`) as fields of this struct, reaching only
  // the targets in `only`: a table row that holds a struct and adds columns of its own.
  template <typename U>
  Description& Include(U T::*member, const Description<U>& sub, Targets only = kAny) {
    for (const auto& e : sub.entries()) {
      Doc doc("", e.field.targets & only);
      doc.field = e.field;
      Setter set;
      if (e.set)
        set = [member, s = e.set](const nlohmann::json& j, T& t, Target from,
                                  const std::string& at) { s(j, t.*member, from, at); };
      Push(
          e.field.key.c_str(), e.field.kind, e.field.nullable, std::move(doc),
          [member, g = e.get](const T& t, Targets to) { return g(t.*member, to); }, std::move(set));
    }
    return *this;
  }

  // The fields of `t` that reach `to` (kAny: all), as a JSON object.
  nlohmann::json Write(const T& t, Targets to) const {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& e : entries_) {
      if (!Reaches(e.field, to)) continue;
      nlohmann::json v = e.get(t, to);
      if (e.field.omit_empty && (v.is_null() || (v.is_array() && v.empty()) ||
                                 (v.is_string() && v.get_ref<const std::string&>().empty())))
        continue;
      j[e.field.key] = std::move(v);
    }
    return j;
  }

  // Reads what Write(t, from) wrote. Strict: an unknown key, a missing one (but omit_empty
  // fields) or a value of the wrong type throws roughvib::Error naming `where` and the key path.
  T Read(const nlohmann::json& j, Target from, const std::string& where) const {
    T t{};
    ReadInto(j, t, from, where);
    return t;
  }
  void ReadInto(const nlohmann::json& j, T& t, Target from, const std::string& at) const {
    if (!j.is_object()) throw Error(at + ": expected an object");
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool known = false;
      for (const auto& e : entries_)
        known = known || (e.field.key == it.key() && (e.field.targets & from));
      if (!known) throw Error(at + "." + it.key() + ": unknown key");
    }
    for (const auto& e : entries_) {
      if (!(e.field.targets & from)) continue;
      const std::string path = at + "." + e.field.key;
      if (!j.contains(e.field.key)) {
        if (e.field.omit_empty) continue;
        throw Error(path + ": missing");
      }
      try {
        e.set(j[e.field.key], t, from, path);
      } catch (const nlohmann::json::exception& x) {
        throw Error(path + ": " + x.what());
      }
    }
  }

  // Every field of `t` with its value (kAny: nested objects hold every field too):
  // f(const Field&, const nlohmann::json& value). What a binding walks.
  template <typename F>
  void ForEach(const T& t, F f) const {
    for (const auto& e : entries_) f(e.field, e.get(t, kAny));
  }

  const std::vector<Entry>& entries() const { return entries_; }
  std::shared_ptr<const Schema> schema() const { return schema_; }

 private:
  static bool Reaches(const Field& f, Targets to) { return to == kAny || (f.targets & to); }

  Description& Push(const char* key, Kind kind, bool nullable, Doc doc, Getter get, Setter set) {
    Field f = std::move(doc.field);
    f.key = key;
    f.kind = kind;
    f.nullable = nullable;
    f.targets = doc.targets.value_or(targets_);
    if (f.computed && (f.targets & kCache))
      throw std::logic_error("output field " + f.key + ": computed, so never cached");
    for (const auto& e : entries_)
      if (e.field.key == f.key && ((e.field.targets & f.targets) || e.field.targets == f.targets))
        throw std::logic_error("output field " + f.key + " described twice for one output");
    if ((f.targets & kCache) && !set)
      throw std::logic_error("output field " + f.key + ": cached but cannot be read back");
    schema_->fields.push_back(f);
    entries_.push_back({std::move(f), std::move(get), std::move(set)});
    return *this;
  }

  Targets targets_;
  std::shared_ptr<Schema> schema_ = std::make_shared<Schema>();
  std::vector<Entry> entries_;
};

}  // namespace roughvib::output
