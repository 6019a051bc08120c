// Shared helpers for the io tests: peer files, temporary files, error matching.
#pragma once
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "common/errors.h"

namespace roughvib::io::test {

inline std::string Peer(const std::string& rel) {
  return std::string(ROUGHVIB_SHARED_DIR) + "/data/peers/" + rel;
}

#define REQUIRE_PEER(path)            \
  if (!std::filesystem::exists(path)) \
  GTEST_SKIP() << "peer file " << path << " absent (../shared not mounted)"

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
