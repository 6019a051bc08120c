// The libFuzzer entry points of our WAV, MAT and HDF5 pre-checks (tests/io/fuzz/, run for
// minutes by scripts/fuzz-binary.sh) compiled into the unit tests under other names: every
// committed regression input, every peer file of the format and every shipped record go
// through them, whole and cut at 16 places, and must pass or throw roughvib::Error.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "test_util.h"

extern "C" int WavFuzzOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int MatFuzzOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int Hdf5FuzzOneInput(const std::uint8_t* data, std::size_t size);

namespace roughvib::io {
namespace {

namespace fs = std::filesystem;

// Files under `roots` whose extension is one of `exts` (roots that do not exist are skipped).
std::vector<std::string> Files(const std::vector<std::string>& roots,
                               const std::vector<std::string>& exts) {
  std::vector<std::string> out;
  for (const auto& r : roots) {
    if (!fs::is_directory(r)) continue;
    for (const auto& e : fs::recursive_directory_iterator(r)) {
      if (!e.is_regular_file() || e.file_size() > (4u << 20)) continue;
      for (const auto& x : exts)
        if (e.path().extension() == x) out.push_back(e.path().string());
    }
  }
  return out;
}

void Replay(int (*entry)(const std::uint8_t*, std::size_t), const std::vector<std::string>& files) {
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(entry(b.data(), b.size()), 0) << f;
    for (int k = 1; k <= 16; ++k)
      EXPECT_EQ(entry(b.data(), b.size() * k / 17), 0) << f << " cut " << k << "/17";
  }
}

const std::string kRegressions = ROUGHVIB_FUZZ_REGRESSIONS;
const std::string kPeers = std::string(ROUGHVIB_SHARED_DIR) + "/data/peers";
const std::string kExamples = std::string(ROUGHVIB_SOURCE_DIR) + "/examples";

TEST(FuzzReplay, WavPreCheck) {
  const auto files = Files({kRegressions + "/wav", kPeers}, {".wav", ".rf64", ".w64"});
  if (files.empty()) GTEST_SKIP() << "no WAV inputs (../shared not mounted)";
  Replay(&WavFuzzOneInput, files);
}

TEST(FuzzReplay, MatPreCheck) {
  const auto files = Files({kRegressions + "/mat", kPeers}, {".mat"});
  if (files.empty()) GTEST_SKIP() << "no MAT inputs (../shared not mounted)";
  Replay(&MatFuzzOneInput, files);
}

TEST(FuzzReplay, Hdf5PreCheck) {
  const auto files = Files({kRegressions + "/hdf5", kExamples, kPeers}, {".h5", ".hdf5"});
  ASSERT_FALSE(files.empty()) << "the shipped records under " << kExamples;
  Replay(&Hdf5FuzzOneInput, files);
}

}  // namespace
}  // namespace roughvib::io
