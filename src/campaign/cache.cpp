#include "campaign/cache.h"

#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/config.h"
#include "common/errors.h"
#include "io/atomic_file.h"

namespace roughvib::campaign {

namespace {

namespace fs = std::filesystem;

struct ContentKey {
  uLong crc = crc32_z(0L, Z_NULL, 0);
  uLong adler = adler32_z(0L, Z_NULL, 0);
  void Update(const void* data, std::size_t n) {
    const auto* b = static_cast<const Bytef*>(data);
    crc = crc32_z(crc, b, n);
    adler = adler32_z(adler, b, n);
  }
  std::uint64_t Digest() const {
    return (static_cast<std::uint64_t>(crc & 0xffffffffu) << 32) | (adler & 0xffffffffu);
  }
};

}  // namespace

std::uint64_t HashBytes(const void* data, std::size_t n) {
  ContentKey k;
  k.Update(data, n);
  return k.Digest();
}

std::uint64_t HashFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");
  ContentKey k;
  std::vector<char> buf(4u << 20);  // 4 MiB pieces
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto got = in.gcount();
    if (got > 0) k.Update(buf.data(), static_cast<std::size_t>(got));
  }
  return k.Digest();
}

std::string Hex(std::uint64_t h) {
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(h));
  return s;
}

std::string ResultCache::RecordEntry(const std::string& path, const nlohmann::json& key) {
  const std::string ks = key.dump();
  return Hex(HashFile(path) ^ (HashBytes(ks.data(), ks.size()) * 0x9E3779B97F4A7C15ull));
}

std::string ResultCache::SettingsEntry(const std::string& prefix, const nlohmann::json& key) {
  const std::string ks = key.dump();
  return prefix + Hex(HashBytes(ks.data(), ks.size()));
}

std::optional<nlohmann::json> ResultCache::Load(const std::string& name) const {
  if (!enabled_) return std::nullopt;
  const fs::path entry = fs::path(dir_) / (name + ".json");
  if (!fs::is_regular_file(entry)) return std::nullopt;
  try {
    std::ifstream in(entry, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    // Under the limits of every JSON input: an entry nested too deep or holding 1e999 is damaged.
    return config::ParseJson(text.str(), entry.string());
  } catch (const std::exception&) {
    return std::nullopt;  // damaged: recomputed and overwritten
  }
}

void ResultCache::Store(const std::string& name, const nlohmann::json& j) const {
  if (!enabled_) return;
  fs::create_directories(dir_);
  io::WriteFileAtomic((fs::path(dir_) / (name + ".json")).string(), j.dump() + "\n");
}

nlohmann::json ResultCache::Get(const std::string& name,
                                const std::function<nlohmann::json()>& compute,
                                bool* reused) const {
  return Get<nlohmann::json>(
      name, compute, [](const nlohmann::json& j) { return j; },
      [](const nlohmann::json& j) { return j; }, reused);
}

}  // namespace roughvib::campaign
