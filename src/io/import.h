// Import any supported file into a record file: what `roughvib import` and the I/O benchmark
// run. CSV streams (bounded memory, any size); other formats are read whole (ReadRecord).
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "io/format.h"
#include "io/hdf5_record.h"
#include "io/metadata.h"
#include "io/record.h"

namespace roughvib::io {

struct ImportSettings {
  ImportOptions read;                 // reader options (decimal comma, resample, ...)
  std::vector<std::string> channels;  // keep only these channels (empty = all)
  std::string units;                  // unit of channels whose file gives none ("um")
  // Metadata given by the user: (key, value, where), e.g. ("load_N", "0.45", "--load-N").
  struct Meta {
    std::string key, value, where;
  };
  std::vector<Meta> metadata;
  // A user value that differs from the file's is an error unless kOverride (then the user
  // value wins and the file's is kept in attributes["overridden"]). The same rule governs
  // --units against a unit the file states.
  MetadataConflict conflict = MetadataConflict::kError;
  Hdf5WriteOptions write;
  std::size_t chunk_bytes = 8u << 20;  // CSV streaming: bytes of text per piece
};

// How to read a file, as a user says it: the reading flags every command shares
// (cli/read_flags.h binds them) and a campaign's `import` block (campaign/record.cpp) are both
// this, and ImportSettingsFor is the one place that turns it into settings. Unset, false or
// empty: the reader's default.
struct ReadChoices {
  std::optional<double> rate_Hz;   // --rate-Hz, "rate_Hz": ImportOptions::rate_Hz
  bool decimal_comma = false;      // --decimal-comma, "decimal_comma"
  bool resample = false;           // --resample, "resample"
  std::string format;              // --format, "format": force a reader
  std::string units;               // --units, "units": unit of channels whose file states none
  std::vector<std::string> names;  // --names, "names": column names of a headerless table
};
ImportSettings ImportSettingsFor(const ReadChoices& choices);

struct ImportSummary {
  std::string format;
  bool streamed = false;                  // true when the CSV streaming path ran
  std::size_t channels = 0, samples = 0;  // samples per channel (first channel)
  std::size_t bytes_in = 0;
  std::vector<std::string> warnings;
};

// The most channels a record holds (after --channel selection); more is an error naming them.
inline constexpr std::size_t kMaxRecordChannels = 1024;

// Applies channel selection, --units and user metadata to a record read whole.
void ApplySettings(Record& record, const ImportSettings& settings);
// Reads `path` whole with `settings` (reader options, then ApplySettings and the record checks):
// the record `roughvib import` would write, for commands that analyse a file directly.
Record ReadRecord(const std::string& path, const ImportSettings& settings);

// Reads `path` and writes the canonical record to `out` atomically. Throws roughvib::Error
// (naming file, line/offset, field, value) and leaves `out` untouched on failure.
ImportSummary ImportToHdf5(const std::string& path, const std::string& out,
                           const ImportSettings& settings);

}  // namespace roughvib::io
