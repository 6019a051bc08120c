#include "io/internal/time_names.h"

#include <cctype>
#include <string>

namespace roughvib::io::internal {

namespace {
std::string Form(std::string_view s) {
  std::string out;
  for (char c : s)
    out +=
        c == ' ' || c == '-' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}
}  // namespace

bool IsSampleRateName(std::string_view name) {
  const std::string l = Form(name);
  for (const char* k : {"fs", "fs_hz", "sr", "sr_hz", "sample_rate", "samplerate", "sampling_rate",
                        "samplingrate", "srate", "rate_hz", "sample_rate_hz", "sampling_rate_hz",
                        "sampling_frequency", "sample_frequency", "fsamp"})
    if (l == k) return true;
  return l.size() > 12 && (l.ends_with("_sample_rate") || l.ends_with("samplerate"));
}

bool IsSampleIntervalName(std::string_view name) {
  const std::string l = Form(name);
  for (const char* k : {"dt", "dt_s", "ts", "sample_interval", "sampling_interval", "delta_t"})
    if (l == k) return true;
  return false;
}

}  // namespace roughvib::io::internal
