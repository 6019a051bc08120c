// libFuzzer target (scripts/fuzz.sh csv): the CSV reader on arbitrary bytes. Bad input must end
// in roughvib::Error; anything else (crash, sanitizer report, other exception, hang) is a bug. The
// source read whole and streamed in pieces of a few dozen bytes must agree: the same record, or
// both an error.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "common/errors.h"
#include "io/formats/readers.h"
#include "io/metadata.h"

namespace {

using namespace roughvib::io;

// The record streamed: the header completed by Read, the samples gathered from its pieces.
std::optional<Record> Streamed(std::string_view text, ImportOptions o) {
  try {
    const auto src = CsvFormat().open_bytes(text, "fuzz.csv", o);
    std::vector<std::vector<double>> samples(src->header().channels.size());
    src->Read([&](std::size_t k, std::span<const double> p) {
      samples.at(k).insert(samples[k].end(), p.begin(), p.end());
    });
    Record r = src->header();
    for (std::size_t k = 0; k < samples.size(); ++k) r.channels[k].samples = std::move(samples[k]);
    return r;
  } catch (const roughvib::Error&) {
    return std::nullopt;
  }
}

bool Same(const Record& a, const Record& b) {
  if (a.channels.size() != b.channels.size() || MetadataJson(a) != MetadataJson(b)) return false;
  for (std::size_t k = 0; k < a.channels.size(); ++k) {
    const Channel &x = a.channels[k], &y = b.channels[k];
    if (x.name != y.name || x.unit != y.unit || x.samples != y.samples || x.dt_s != y.dt_s ||
        x.t0_s != y.t0_s || x.attributes != y.attributes)
      return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (int variant = 0; variant < 2; ++variant) {
    ImportOptions o;
    o.decimal_comma = variant == 1;
    o.resample = (size & 1) != 0;
    o.rate_Hz = 1000;
    std::optional<Record> whole;
    try {
      whole = CsvFormat().open_bytes(text, "fuzz.csv", o)->ReadAll();
    } catch (const roughvib::Error&) {
    }
    o.piece_bytes = 1 + size % 61;
    const std::optional<Record> streamed = Streamed(text, o);
    if (whole.has_value() != streamed.has_value() || (whole && !Same(*whole, *streamed)))
      std::abort();  // whole and streamed reads disagree
  }
  return 0;
}
