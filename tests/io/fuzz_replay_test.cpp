// Every libFuzzer target (tests/io/fuzz/fuzz_<format>.cpp, run for minutes by scripts/fuzz.sh)
// compiled into the unit tests under its own name (<Format>FuzzOneInput): the inputs committed in
// fuzz/regressions/<format>/ and fuzz/corpus/<format>/, and for the binary formats every peer file
// and shipped record of the format, go through it whole and cut at 16 places, and must pass or
// throw roughvib::Error (a target aborts on anything else).
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "test_util.h"

extern "C" int CsvFuzzOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int LvmFuzzOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int Uff58FuzzOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int TdmsFuzzOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int MdfFuzzOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int WavFuzzOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int MatFuzzOneInput(const std::uint8_t* data, std::size_t size);
extern "C" int Hdf5FuzzOneInput(const std::uint8_t* data, std::size_t size);

namespace roughvib::io {
namespace {

namespace fs = std::filesystem;

const std::string kFuzz = ROUGHVIB_FUZZ_DIR;
const std::string kPeers = std::string(ROUGHVIB_SHARED_DIR) + "/data/peers";
const std::string kExamples = std::string(ROUGHVIB_SOURCE_DIR) + "/examples";

// The committed inputs of `format` (regressions/ and corpus/; not README or dot files), then the
// files under `roots` whose extension is one of `exts`, up to 4 MiB each (roots that do not exist
// are skipped).
std::vector<std::string> Inputs(const std::string& format, const std::vector<std::string>& roots,
                                const std::vector<std::string>& exts) {
  std::vector<std::string> out;
  for (const char* kind : {"regressions", "corpus"}) {
    const fs::path dir = fs::path(kFuzz) / kind / format;
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (e.is_regular_file() && name.front() != '.' && name != "README")
        out.push_back(e.path().string());
    }
  }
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
  std::cout << files.size() << " input(s) replayed\n";
}

TEST(FuzzReplay, Csv) {
  const auto files = Inputs("csv", {}, {});
  ASSERT_FALSE(files.empty()) << kFuzz << "/regressions/csv";
  Replay(&CsvFuzzOneInput, files);
}

TEST(FuzzReplay, Lvm) {
  const auto files = Inputs("lvm", {}, {});
  ASSERT_FALSE(files.empty()) << kFuzz << "/regressions/lvm";
  Replay(&LvmFuzzOneInput, files);
}

TEST(FuzzReplay, Uff58) {
  const auto files = Inputs("uff58", {}, {});
  ASSERT_FALSE(files.empty()) << kFuzz << "/regressions/uff58";
  Replay(&Uff58FuzzOneInput, files);
}

TEST(FuzzReplay, Tdms) {
  const auto files = Inputs("tdms", {kPeers}, {".tdms"});
  if (files.empty()) GTEST_SKIP() << "no TDMS inputs (../shared not mounted)";
  Replay(&TdmsFuzzOneInput, files);
}

TEST(FuzzReplay, Mdf) {
  const auto files = Inputs("mdf", {kPeers}, {".mf4", ".mdf"});
  if (files.empty()) GTEST_SKIP() << "no MDF inputs (../shared not mounted)";
  Replay(&MdfFuzzOneInput, files);
}

TEST(FuzzReplay, WavPreCheck) {
  const auto files = Inputs("wav", {kPeers}, {".wav", ".rf64", ".w64"});
  if (files.empty()) GTEST_SKIP() << "no WAV inputs (../shared not mounted)";
  Replay(&WavFuzzOneInput, files);
}

TEST(FuzzReplay, MatPreCheck) {
  const auto files = Inputs("mat", {kPeers}, {".mat"});
  if (files.empty()) GTEST_SKIP() << "no MAT inputs (../shared not mounted)";
  Replay(&MatFuzzOneInput, files);
}

TEST(FuzzReplay, Hdf5PreCheck) {
  const auto files = Inputs("hdf5", {kExamples, kPeers}, {".h5", ".hdf5"});
  ASSERT_FALSE(files.empty()) << "the shipped records under " << kExamples;
  Replay(&Hdf5FuzzOneInput, files);
}

}  // namespace
}  // namespace roughvib::io
