// The analysis cache of `roughvib analyze`: OUT/cache/NAME.json, one entry per recording (its
// RecordResult as RecordFields() writes it: data_schema/results.md), simulator prediction or
// rough-surface ensemble. An entry's name is a 64-bit content key of what
// the result depends on: for a recording, the file's bytes and the settings; for the simulator,
// the settings (exact doubles). The key is CRC-32 in the high word and Adler-32 in the low word
// (zlib, already a dependency): the cache only needs to notice a changed input, not to resist
// an adversary, and two independent 32-bit checksums of the same bytes make an accidental match
// (~2^-64 for random changes) negligible.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace roughvib::campaign {

// Bump when an analysis changes, so old cache entries are not reused.
inline constexpr const char* kCacheVersion = "campaign-record-6";

std::uint64_t HashBytes(const void* data, std::size_t n);
std::uint64_t HashFile(
    const std::string& path);      // streamed; throws roughvib::Error naming the file
std::string Hex(std::uint64_t h);  // 16 lowercase hex digits

class ResultCache {
 public:
  // `enabled` false: nothing is read or written (--no-cache).
  ResultCache(std::string dir, bool enabled) : dir_(std::move(dir)), enabled_(enabled) {}

  // The name of a recording's entry: its bytes and the settings `key`.
  static std::string RecordEntry(const std::string& path, const nlohmann::json& key);
  // The name of an entry that depends on the settings `key` alone, e.g. "sim-0123abcd...".
  static std::string SettingsEntry(const std::string& prefix, const nlohmann::json& key);

  // The entry, if the cache is on and holds a readable one (a damaged entry is not an error:
  // it is recomputed and overwritten); else compute() stored and returned. *reused says which.
  nlohmann::json Get(const std::string& name, const std::function<nlohmann::json()>& compute,
                     bool* reused) const;
  // The same, for results stored by to_json and restored by from_json (which may throw on a
  // damaged entry: the result is then computed again).
  template <typename T>
  T Get(const std::string& name, const std::function<T()>& compute,
        const std::function<nlohmann::json(const T&)>& to_json,
        const std::function<T(const nlohmann::json&)>& from_json, bool* reused) const {
    if (auto j = Load(name)) {
      try {
        T t = from_json(*j);
        *reused = true;
        return t;
      } catch (const std::exception&) {
        // damaged entry: computed again below
      }
    }
    *reused = false;
    T t = compute();
    Store(name, to_json(t));
    return t;
  }

 private:
  std::optional<nlohmann::json> Load(const std::string& name) const;
  void Store(const std::string& name, const nlohmann::json& j) const;  // atomically

  std::string dir_;
  bool enabled_;
};

}  // namespace roughvib::campaign
