// Minimal TDMS writer for tests, fuzz seeds and the benchmark: one segment at a time, standard
// (non-DAQmx) raw-data indexes, properties from JSON values (number -> DBL, integer -> I32,
// string -> String, bool -> Boolean).
#pragma once
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/formats/tdms.h"

namespace roughvib::io::testing_tdms {

struct Bytes {
  std::vector<std::uint8_t> b;
  template <typename T>
  void put(T v, bool be) {
    unsigned char x[sizeof(T)];
    std::memcpy(x, &v, sizeof(T));
    if (be == (std::endian::native == std::endian::little)) std::reverse(x, x + sizeof(T));
    b.insert(b.end(), x, x + sizeof(T));
  }
  void str(const std::string& s, bool be) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size()), be);
    b.insert(b.end(), s.begin(), s.end());
  }
};

using Props = std::vector<std::pair<std::string, nlohmann::json>>;

struct Obj {
  enum Kind { kNoData, kIndex, kReuse } kind = kNoData;
  std::string path;
  tdms::DataType type = tdms::DataType::kDouble;
  std::uint64_t values = 0;
  Props props;
  static Obj Group(const std::string& g, Props p = {}) {
    return {kNoData, "/'" + g + "'", {}, 0, std::move(p)};
  }
  static Obj Channel(const std::string& g, const std::string& c, tdms::DataType t, std::uint64_t n,
                     Props p = {}) {
    return {kIndex, "/'" + g + "'/'" + c + "'", t, n, std::move(p)};
  }
  static Obj Reuse(const std::string& g, const std::string& c) {
    return {kReuse, "/'" + g + "'/'" + c + "'", {}, 0, {}};
  }
};

struct Segment {
  bool big_endian = false;
  bool interleaved = false;
  bool new_obj_list = true;
  std::vector<Obj> objects;
  Bytes raw;
  std::optional<std::uint64_t> next_offset_override;

  std::vector<std::uint8_t> bytes() const {
    const bool be = big_endian;
    Bytes meta;
    meta.put<std::uint32_t>(static_cast<std::uint32_t>(objects.size()), be);
    for (const Obj& o : objects) {
      meta.str(o.path, be);
      if (o.kind == Obj::kNoData) {
        meta.put<std::uint32_t>(0xFFFFFFFFu, be);
      } else if (o.kind == Obj::kReuse) {
        meta.put<std::uint32_t>(0, be);
      } else {
        meta.put<std::uint32_t>(20, be);
        meta.put<std::uint32_t>(static_cast<std::uint32_t>(o.type), be);
        meta.put<std::uint32_t>(1, be);
        meta.put<std::uint64_t>(o.values, be);
      }
      meta.put<std::uint32_t>(static_cast<std::uint32_t>(o.props.size()), be);
      for (const auto& [name, v] : o.props) {
        meta.str(name, be);
        if (v.is_string()) {
          meta.put<std::uint32_t>(0x20, be);
          meta.str(v.get<std::string>(), be);
        } else if (v.is_boolean()) {
          meta.put<std::uint32_t>(0x21, be);
          meta.put<std::uint8_t>(v.get<bool>() ? 1 : 0, be);
        } else if (v.is_number_integer()) {
          meta.put<std::uint32_t>(3, be);
          meta.put<std::int32_t>(v.get<std::int32_t>(), be);
        } else {
          meta.put<std::uint32_t>(10, be);
          meta.put<double>(v.get<double>(), be);
        }
      }
    }
    std::uint32_t toc = (1u << 1) | (raw.b.empty() ? 0u : (1u << 3));
    if (new_obj_list) toc |= 1u << 2;
    if (interleaved) toc |= 1u << 5;
    if (be) toc |= 1u << 6;
    Bytes out;
    out.b = {'T', 'D', 'S', 'm'};
    out.put<std::uint32_t>(toc, false);
    out.put<std::uint32_t>(4713, be);
    out.put<std::uint64_t>(next_offset_override.value_or(meta.b.size() + raw.b.size()), be);
    out.put<std::uint64_t>(meta.b.size(), be);
    out.b.insert(out.b.end(), meta.b.begin(), meta.b.end());
    out.b.insert(out.b.end(), raw.b.begin(), raw.b.end());
    return out.b;
  }
};

inline std::size_t Find(const std::vector<std::uint8_t>& hay, const std::string& needle) {
  auto it = std::search(hay.begin(), hay.end(), needle.begin(), needle.end());
  return static_cast<std::size_t>(it - hay.begin());
}

}  // namespace roughvib::io::testing_tdms
