// The FFTW wisdom file between runs (cli.h): where it lives, reading it and storing it.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <system_error>

#include "cli/cli.h"
#include "io/atomic_file.h"
#include "signal/fft_plan.h"

namespace roughvib::cli {

namespace {

// A wisdom file holds one line per plan (~80 bytes); anything past this is not ours.
constexpr std::uintmax_t kMaxWisdomBytes = 4u << 20;

std::string WisdomPath() {
  if (const char* v = std::getenv("ROUGHVIB_FFTW_WISDOM")) {
    const std::string s(v);
    return s == "off" ? std::string() : s;
  }
  std::filesystem::path dir;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && std::filesystem::path(x).is_absolute()) {
    dir = x;  // the XDG base-directory rule: a relative value is ignored
  } else if (const char* h = std::getenv("HOME"); h && *h) {
    dir = std::filesystem::path(h) / ".cache";
  } else {
    return {};
  }
  return (dir / "roughvib" / "fftw-wisdom").string();
}

}  // namespace

FftWisdom LoadFftWisdom() {
  FftWisdom w;
  w.path = WisdomPath();
  if (w.path.empty()) return w;
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(w.path, ec);
  if (ec || bytes == 0 || bytes > kMaxWisdomBytes || !std::filesystem::is_regular_file(w.path, ec))
    return w;
  std::ifstream in(w.path, std::ios::binary);
  w.loaded.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) w.loaded.clear();
  signal::FftPlanCache::Instance().SetWisdom(w.loaded);
  return w;
}

void SaveFftWisdom(const FftWisdom& wisdom) {
  if (wisdom.path.empty()) return;
  const std::string now = signal::FftPlanCache::Instance().ExportWisdom();
  if (now.empty() || now == wisdom.loaded) return;
  try {
    std::error_code ec;
    const auto parent = std::filesystem::path(wisdom.path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    io::WriteFileAtomic(wisdom.path, now);
  } catch (...) {
    // A cache: a read-only home or a full disk costs the next run its planning time, nothing else.
  }
}

}  // namespace roughvib::cli
