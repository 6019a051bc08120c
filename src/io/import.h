// Import any supported file into a record file: what `roughvib import` and the I/O benchmark
// run. A source that streams (RecordSource::streams: CSV, TDMS) is written piece by piece, in
// bounded memory whatever the file's size; the others are read whole, then written.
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
  std::string format;                     // the reader's name (RecordSource::format)
  bool streamed = false;                  // written piece by piece from a source that streams
  std::size_t channels = 0, samples = 0;  // samples per channel (first channel)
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
// (naming file, line/offset, field, value) and leaves `out` untouched on failure. Streamed or
// read whole, the record is the same, checked as CheckRecord checks; its warnings are in the
// order the file gives them when streamed, sorted when read whole. A non-finite sample met
// while streaming makes it read the file again whole: CheckRecord's rule for it (leave the
// channel out with a warning) needs the whole record.
ImportSummary ImportToHdf5(const std::string& path, const std::string& out,
                           const ImportSettings& settings);

}  // namespace roughvib::io
