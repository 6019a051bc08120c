// One description of a config struct, bound to its members: the same list of keys drives the
// strict parser (unknown keys, wrong types, values out of range rejected with the file and key
// path), the writer, the JSON Schema in data_schema/ and the key reference in the docs
// (docs/style.md, practice 10; Drake's yaml archive visits a struct the same way). Defaults are
// the struct's own (Ceres' Options model): the schema's "default" of a key is what a default-
// constructed struct (or the prototype given) holds, so code and files cannot disagree.
//
//   const config::Binding<Body>& BodyBinding() {
//     static const auto b = config::Binding<Body>("body", "The rigid body.")
//         .Add("kind", &Body::kind, kBodyKinds, config::Doc("point or slider").Required())
//         .Add("mass_kg", &Body::mass_kg, config::Doc("Mass m.").Unit("kg").Above(0).Required());
//     return b;
//   }
//   Body b = BodyBinding().Read(json, {"scene.json", "body"});
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config.h"
#include "common/errors.h"

namespace roughvib::config {

// The names of an enum's values: parsed and written through this one table, listed in the schema
// and in messages.
template <typename E>
class EnumNames {
 public:
  EnumNames(std::initializer_list<std::pair<E, const char*>> values) : values_(values) {}
  // Throws roughvib::Error "`what` "NAME" is not one of: a, b, c".
  E Parse(std::string_view name, std::string_view what) const {
    for (const auto& [v, n] : values_)
      if (name == n) return v;
    throw Error(std::string(what) + " \"" + std::string(name) + "\" is not one of: " + Joined());
  }
  const char* Name(E v) const {
    for (const auto& [x, n] : values_)
      if (x == v) return n;
    return "?";
  }
  std::vector<std::string> List() const {
    std::vector<std::string> out;
    for (const auto& [v, n] : values_) out.push_back(n);
    return out;
  }
  std::string Joined() const {
    std::string s;
    for (const auto& [v, n] : values_) s += (s.empty() ? "" : ", ") + std::string(n);
    return s;
  }

 private:
  std::vector<std::pair<E, const char*>> values_;
};

// How a key is documented and checked: description, SI unit, range, whether it is required.
struct Doc {
  Field field;
  explicit Doc(std::string description) {
    field.description = std::move(description);
    field.required = false;
  }
  Doc& Unit(std::string u) { return field.unit = std::move(u), *this; }
  Doc& Min(double v) { return field.minimum = v, field.exclusive_minimum = false, *this; }   // >= v
  Doc& Above(double v) { return field.minimum = v, field.exclusive_minimum = true, *this; }  // > v
  Doc& Max(double v) { return field.maximum = v, field.exclusive_maximum = false, *this; }   // <= v
  Doc& Below(double v) { return field.maximum = v, field.exclusive_maximum = true, *this; }  // < v
  Doc& Required() { return field.required = true, *this; }
  Doc& MinItems(std::size_t n) { return field.min_items = n, *this; }  // arrays
  // No "default" in the schema (the default is computed, e.g. a name from the file name).
  Doc& NoDefault() { return no_default = true, *this; }
  // A string written only when not empty (and no default in the schema).
  Doc& OmitEmpty() { return omit_empty = no_default = true, *this; }
  bool no_default = false, omit_empty = false;
};

// A key documented by hand (for Custom and Ignore): not required unless the caller says so.
inline Field PlainField(const char* key, Type type, std::string description = "") {
  Field f;
  f.key = key;
  f.type = type;
  f.description = std::move(description);
  f.required = false;
  return f;
}

// Where a file's values are read: its name (for messages and relative paths) and the key path of
// the object being read.
struct ReadContext {
  std::string source;  // file, or what stands for it ("scene (--set load_N=2)")
  std::string path;    // key path of the object ("" = top level)
  std::string Key(const std::string& key) const { return path.empty() ? key : path + "." + key; }
};

namespace detail {
// JSON type of a member type: double; int, long, std::uint64_t; bool; std::string.
template <typename V>
struct Scalar {
  static_assert(std::is_same_v<V, double> || std::is_same_v<V, int> || std::is_same_v<V, long> ||
                    std::is_same_v<V, std::uint64_t> || std::is_same_v<V, bool> ||
                    std::is_same_v<V, std::string>,
                "a bound member is a double, int, long, uint64_t, bool or string");
  static constexpr Type type = std::is_same_v<V, bool>       ? Type::kBoolean
                               : std::is_integral_v<V>       ? Type::kInteger
                               : std::is_floating_point_v<V> ? Type::kNumber
                                                             : Type::kString;
};
template <typename V>
struct IsOptional : std::false_type {};
template <typename V>
struct IsOptional<std::optional<V>> : std::true_type {};
template <typename V>
struct IsVector : std::false_type {};
template <typename V>
struct IsVector<std::vector<V>> : std::true_type {};
}  // namespace detail

template <typename T>
class Binding {
 public:
  using Reader = std::function<void(const nlohmann::json& value, T& out, const ReadContext& at)>;
  using Writer = std::function<void(const T& in, nlohmann::json& object)>;

  Binding(std::string title, std::string description)
      : title_(std::move(title)), description_(std::move(description)) {}

  // A scalar (double, int, long, uint64, bool, string), an optional scalar (absent: no value, no
  // default), or a vector of scalars.
  template <typename V>
  Binding& Add(const char* key, V T::*member, Doc doc) {
    Field f = std::move(doc.field);
    f.key = key;
    if constexpr (detail::IsOptional<V>::value) {
      f.type = detail::Scalar<typename V::value_type>::type;
    } else if constexpr (detail::IsVector<V>::value) {
      f.type = Type::kArray;
      f.item_type = detail::Scalar<typename V::value_type>::type;
    } else {
      f.type = detail::Scalar<V>::type;
    }
    return Entry(
        std::move(f), doc.no_default || detail::IsOptional<V>::value, nullptr,
        [member](const nlohmann::json& v, T& out, const ReadContext&) {
          if constexpr (detail::IsOptional<V>::value)
            out.*member = v.get<typename V::value_type>();
          else
            out.*member = v.get<V>();
        },
        [member, key = std::string(key), omit_empty = doc.omit_empty](const T& in,
                                                                      nlohmann::json& j) {
          if constexpr (detail::IsOptional<V>::value) {
            if (in.*member) j[key] = *(in.*member);
          } else if constexpr (std::is_same_v<V, std::string> || detail::IsVector<V>::value) {
            if (!omit_empty || !(in.*member).empty()) j[key] = in.*member;
          } else {
            (void)omit_empty;
            j[key] = in.*member;
          }
        });
  }

  // An enum member, by its names.
  template <typename E>
  Binding& Add(const char* key, E T::*member, const EnumNames<E>& names, Doc doc) {
    Field f = Keyed(doc, key, Type::kString);
    f.enum_values = names.List();
    return Entry(
        std::move(f), doc.no_default, nullptr,
        [member, &names, key = std::string(key)](const nlohmann::json& v, T& out,
                                                 const ReadContext& at) {
          out.*member = names.Parse(v.get<std::string>(), at.source + ": " + at.Key(key));
        },
        [member, &names, key = std::string(key)](const T& in, nlohmann::json& j) {
          j[key] = names.Name(in.*member);
        });
  }

  // A nested object: read into the member (which keeps the parent's defaults for the keys the
  // file omits), described with the member's defaults.
  template <typename U>
  Binding& Add(const char* key, U T::*member, const Binding<U>& sub, Doc doc) {
    return Entry(
        Keyed(doc, key, Type::kObject), true,
        [member, &sub](const T& defaults) {
          return std::make_shared<const ObjectSpec>(sub.Spec(defaults.*member));
        },
        [member, &sub, key = std::string(key)](const nlohmann::json& v, T& out,
                                               const ReadContext& at) {
          sub.Fill(v, out.*member, ReadContext{at.source, at.Key(key)});
        },
        [member, &sub, key = std::string(key)](const T& in, nlohmann::json& j) {
          j[key] = sub.Write(in.*member);
        });
  }

  // An optional nested object: absent in the file, absent in the struct.
  template <typename U>
  Binding& Add(const char* key, std::optional<U> T::*member, const Binding<U>& sub, Doc doc) {
    return Nested(
        key, doc, Type::kObject, sub,
        [member, &sub, key = std::string(key)](const nlohmann::json& v, T& out,
                                               const ReadContext& at) {
          out.*member = sub.Fresh(v, ReadContext{at.source, at.Key(key)});
        },
        [member, &sub, key = std::string(key)](const T& in, nlohmann::json& j) {
          if (in.*member) j[key] = sub.Write(*(in.*member));
        });
  }

  // An array of objects.
  template <typename U>
  Binding& Add(const char* key, std::vector<U> T::*member, const Binding<U>& item, Doc doc) {
    return Nested(
        key, doc, Type::kArray, item,
        [member, &item, key = std::string(key)](const nlohmann::json& v, T& out,
                                                const ReadContext& at) {
          auto& vec = out.*member;
          vec.clear();
          for (std::size_t i = 0; i < v.size(); ++i)
            vec.push_back(item.Fresh(
                v[i], ReadContext{at.source, at.Key(key) + "[" + std::to_string(i) + "]"}));
        },
        [member, &item, key = std::string(key)](const T& in, nlohmann::json& j) {
          nlohmann::json a = nlohmann::json::array();
          for (const auto& u : in.*member) a.push_back(item.Write(u));
          j[key] = a;
        });
  }

  // A key accepted and checked, not stored ("$schema", "comment"). `f.type` gives its type.
  Binding& Ignore(Field f) {
    f.required = false;
    return Entry(std::move(f), true, nullptr, nullptr, nullptr);
  }

  // A key read and written by the caller's functions: units converted at the edge (xi_deg stored
  // as xi_rad), keyed maps, values that need the file's folder. `f` documents and checks it; its
  // default (if any) is written by `write` from the defaults.
  Binding& Custom(Field f, Reader read, Writer write, bool no_default = false) {
    return Entry(std::move(f), no_default, nullptr, std::move(read), std::move(write));
  }
  // A nested object described by a spec built elsewhere (e.g. another file's layout).
  Binding& CustomObject(Field f, std::shared_ptr<const ObjectSpec> spec, Reader read,
                        Writer write) {
    f.type = Type::kObject;
    return Entry(
        std::move(f), true, [spec](const T&) { return spec; }, std::move(read), std::move(write));
  }

  // The JSON Schema description, with the defaults `defaults` holds.
  ObjectSpec Spec(const T& defaults = T{}) const {
    ObjectSpec s;
    s.title = title_;
    s.description = description_;
    const nlohmann::json written = Write(defaults);
    for (const auto& e : entries_) {
      Field f = e.field;
      if (e.object) f.object = e.object(defaults);
      if (!f.required && !e.no_default && f.type != Type::kObject && written.contains(f.key))
        f.default_value = written[f.key];
      s.fields.push_back(std::move(f));
    }
    return s;
  }

  // Checks `j` strictly (ConfigError naming at.source and the key path) and reads it into a copy
  // of `start` (the defaults).
  T Read(const nlohmann::json& j, const ReadContext& at, T start = T{}) const {
    CheckSpec().Check(j, at.source, at.path);
    Fill(j, start, at);
    return start;
  }

  // Reads the keys `j` has into `out` (no check: Read's Check already covered nested objects).
  void Fill(const nlohmann::json& j, T& out, const ReadContext& at) const {
    for (const auto& e : entries_)
      if (e.read && j.contains(e.field.key)) e.read(j[e.field.key], out, at);
  }

  // The keys `j` has, read into a default T (no check: for a nested object, which Read checked).
  T Fresh(const nlohmann::json& j, const ReadContext& at) const {
    T t{};
    Fill(j, t, at);
    return t;
  }

  // Every stored key of `t` (optionals only when they hold a value).
  nlohmann::json Write(const T& t) const {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& e : entries_)
      if (e.write) e.write(t, j);
    return j;
  }

 private:
  struct EntryT {
    Field field;
    bool no_default;
    std::function<std::shared_ptr<const ObjectSpec>(const T&)> object;
    Reader read;
    Writer write;
  };
  // `doc` as the field `key` of type `type`.
  static Field Keyed(Doc& doc, const char* key, Type type) {
    Field f = std::move(doc.field);
    f.key = key;
    f.type = type;
    return f;
  }
  // A nested object without defaults in the parent (optional, or the items of an array): its
  // field, described with the nested struct's own defaults.
  template <typename U>
  Binding& Nested(const char* key, Doc& doc, Type type, const Binding<U>& sub, Reader read,
                  Writer write) {
    return Entry(
        Keyed(doc, key, type), true,
        [&sub](const T&) { return std::make_shared<const ObjectSpec>(sub.Spec(U{})); },
        std::move(read), std::move(write));
  }
  Binding& Entry(Field f, bool no_default,
                 std::function<std::shared_ptr<const ObjectSpec>(const T&)> object, Reader read,
                 Writer write) {
    entries_.push_back(
        {std::move(f), no_default, std::move(object), std::move(read), std::move(write)});
    return *this;
  }
  // The spec the checks use (types, ranges, enums, keys: defaults do not matter), built once.
  const ObjectSpec& CheckSpec() const {
    std::call_once(check_once_->flag, [&] { check_once_->spec = Spec(); });
    return check_once_->spec;
  }
  struct Once {
    std::once_flag flag;
    ObjectSpec spec;
  };

  std::string title_, description_;
  std::vector<EntryT> entries_;
  std::shared_ptr<Once> check_once_ = std::make_shared<Once>();
};

}  // namespace roughvib::config
