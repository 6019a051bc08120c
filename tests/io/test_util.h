// Shared helpers for the io tests: peer files, temporary files, error matching.
#pragma once
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "common/errors.h"
#include "io/format.h"

namespace roughvib::io::test {

// The record `reader` makes of the file `path` (its source read whole; no CheckRecord, no
// ImportOptions::Validate: what the reader itself does).
inline Record ReadWith(const FormatReader& reader, const std::string& path,
                       const ImportOptions& options = {}) {
  return reader.open(path, options)->ReadAll();
}
// The same for `text` as the content of a file named `name` (readers with open_bytes).
inline Record ReadText(const FormatReader& reader, std::string_view text, const std::string& name,
                       const ImportOptions& options = {}) {
  return reader.open_bytes(text, name, options)->ReadAll();
}

inline std::string Peer(const std::string& rel) {
  return std::string(ROUGHVIB_SHARED_DIR) + "/data/peers/" + rel;
}

#define REQUIRE_PEER(path)             \
  if (!std::filesystem::exists(path))  \
  GTEST_SKIP() << "peer file " << path \
               << " absent (../shared not mounted; or set ROUGHVIB_SHARED_DIR)"

// A fresh temporary directory, removed with the object.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("roughvib-io-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string File(const std::string& name, const std::string& content) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  std::string Path(const std::string& name) const { return (path_ / name).string(); }
  std::size_t Count() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(path_)) ++n;
    return n;
  }

 private:
  std::filesystem::path path_;
};

// Runs f, expects roughvib::Error whose message matches `regex` (ECMAScript).
template <typename F>
void ExpectError(F&& f, const std::string& regex) {
  try {
    f();
    ADD_FAILURE() << "no error thrown; expected /" << regex << "/";
  } catch (const roughvib::Error& e) {
    EXPECT_THAT(e.what(), ::testing::ContainsRegex(regex));
  }
}

}  // namespace roughvib::io::test
