// One reader interface: a format's reader (FormatReader, format.h) opens a file, or bytes, as a
// RecordSource, which gives the record's header first and then its samples, whole or streamed.
// ReadRecord reads a source whole; ImportToHdf5 streams the sources that stream.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/record.h"

namespace roughvib::io {

// Receives samples from RecordSource::Read: `piece` holds the next samples [SI] of header channel
// `channel`. Each channel's pieces come in order; pieces of different channels may interleave
// (CSV: every channel, a piece of rows at a time) or follow one another (TDMS: channel by
// channel). The span is valid during the call only.
using SampleSink = std::function<void(std::size_t channel, std::span<const double> piece)>;

class RecordSource {
 public:
  virtual ~RecordSource() = default;
  RecordSource(const RecordSource&) = delete;
  RecordSource& operator=(const RecordSource&) = delete;

  // The reader that opened it (FormatReader::name: "csv", "tdms", ...). header().source_format
  // may name another: a roughvib record keeps the format it was imported from.
  const std::string& format() const { return format_; }

  // The record without samples: channels (name, unit and so quantity(), original_unit, SI scale,
  // t0_s, dt_s, attributes), operating point, surface, slider, gauge, source, attributes and
  // warnings. Final from the start when header_final(); otherwise Read completes it (CSV: the
  // time base fitted to the whole time column, `# key:` lines between the rows, the row count).
  virtual const Record& header() const = 0;
  virtual bool header_final() const = 0;
  // Samples of header channel `channel` when known before they are read (binary formats, records
  // read whole); nullopt until Read has counted them (CSV).
  virtual std::optional<std::uint64_t> sample_count(std::size_t channel) const = 0;

  // Whether Read reads the file as it goes, in pieces of about ImportOptions::piece_bytes, so
  // that memory stays bounded whatever the file's size (CSV, TDMS); otherwise the record was read
  // whole when the source was opened and Read hands over each channel as one piece.
  virtual bool streams() const = 0;

  // Delivers every sample to `sink`, once per source; afterwards header() is final. Throws
  // roughvib::Error, as the format's reader does, for malformed data met on the way.
  virtual void Read(const SampleSink& sink) = 0;
  // Reads every sample into the header's channels: the whole record, as the format's reader
  // makes it (CheckRecord, format.h, is the caller's). Instead of Read, once per source.
  virtual Record ReadAll();

 protected:
  explicit RecordSource(std::string format) : format_(std::move(format)) {}

 private:
  std::string format_;
};

// A source over a record read whole (the formats that cannot stream, and CSV with --resample,
// which needs the whole time column): header() is `record` without its samples.
std::unique_ptr<RecordSource> WholeRecordSource(Record record, std::string format);

}  // namespace roughvib::io
