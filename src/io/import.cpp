#include "io/import.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>

#include "common/errors.h"
#include "io/atomic_file.h"
#include "io/internal/checks.h"
#include "io/internal/csv_parser.h"
#include "io/units.h"

namespace roughvib::io {

namespace {

// --units for one channel: returns the factor (scale, offset) to apply to the samples read.
bool UnitChange(Channel& c, const ImportSettings& s, const std::string& file, double* scale,
                double* offset) {
  *scale = 1.0;
  *offset = 0.0;
  if (s.units.empty() || c.original_unit == s.units) return false;
  const auto si = ToSi(s.units);
  if (!si)
    throw Error("--units " + s.units +
                ": unknown unit (known: m, mm, um, nm, uin, V, mV, g, m/s, N, ...)");
  if (!c.original_unit.empty()) {
    if (s.conflict == MetadataConflict::kError)
      throw Error(file + ": channel \"" + c.name +
                  "\": contradicting metadata: the file gives unit \"" + c.original_unit +
                  "\" but --units says \"" + s.units + "\" (use --override to reinterpret)");
  }
  // raw = (samples - old_offset) / old_scale; new = raw * new_scale + new_offset.
  *scale = si->scale / c.si_scale;
  *offset = si->offset - c.si_offset * *scale;
  c.original_unit = s.units;
  c.unit = si->si_unit;
  c.si_scale = si->scale;
  c.si_offset = si->offset;
  return true;
}

void ApplyMetadata(Record& r, const ImportSettings& s) {
  for (const auto& m : s.metadata) SetMetadata(r, m.key, m.value, m.where, s.conflict);
  if (!r.operating_point.rpm_channel.empty() && !r.has_channel(r.operating_point.rpm_channel))
    (void)r.channel(r.operating_point.rpm_channel);  // throws naming the known channels
}

std::vector<std::size_t> Selection(const Record& r, const ImportSettings& s) {
  std::vector<std::size_t> keep;
  if (s.channels.empty()) {
    for (std::size_t k = 0; k < r.channels.size(); ++k) keep.push_back(k);
    return keep;
  }
  for (const std::string& name : s.channels) {
    if (auto d = r.attributes.find("dropped_channels");
        d != r.attributes.end() && d->contains(name))
      throw Error((*d)[name].get<std::string>());  // left out by CheckRecord: say why
    (void)r.channel(name);                         // throws "no channel NAME (channels: ...)"
    for (std::size_t k = 0; k < r.channels.size(); ++k)
      if (r.channels[k].name == name) keep.push_back(k);
  }
  return keep;
}

}  // namespace

ImportSettings ImportSettingsFor(const ReadChoices& c) {
  ImportSettings s;
  s.read.rate_Hz = c.rate_Hz;
  s.read.decimal_comma = c.decimal_comma;
  s.read.resample = c.resample;
  s.read.format = c.format;
  s.read.column_names = c.names;
  s.units = c.units;
  return s;
}

void ApplySettings(Record& r, const ImportSettings& s) {
  const std::vector<std::size_t> keep = Selection(r, s);
  // Bounded work: a record's channels become one dataset each, and a file of thousands of
  // variables (matio's test cases: 31,641 from 1.6 MB) would take minutes and a GB to write.
  if (keep.size() > kMaxRecordChannels) {
    std::string some;
    for (std::size_t i = 0; i < 5 && i < keep.size(); ++i)
      some += (i ? ", " : "") + ("\"" + r.channels[keep[i]].name + "\"");
    throw Error(r.source_file + ": " + std::to_string(keep.size()) + " channels (" + some +
                ", ...); a record holds at most " + std::to_string(kMaxRecordChannels) +
                ": name the ones to keep with --channel NAME (repeatable)");
  }
  std::vector<Channel> kept;
  for (std::size_t k : keep) kept.push_back(std::move(r.channels[k]));
  r.channels = std::move(kept);
  for (Channel& c : r.channels) {
    double scale, offset;
    if (UnitChange(c, s, r.source_file, &scale, &offset))
      for (double& v : c.samples) v = v * scale + offset;
  }
  ApplyMetadata(r, s);
}

Record ReadRecord(const std::string& path, const ImportSettings& s) {
  Record r = ReadRecord(path, s.read);
  ApplySettings(r, s);
  CheckRecord(r);  // again: metadata from flags (gauge range) may add clipping warnings
  return r;
}

ImportSummary ImportToHdf5(const std::string& path, const std::string& out,
                           const ImportSettings& s) {
  internal::CheckRegularFile(path);
  ImportSummary sum;
  sum.format = s.read.format.empty() ? DetectFormat(path) : s.read.format;
  if (sum.format != "csv" || s.read.resample) {
    Record r = ReadRecord(path, s.read);
    ApplySettings(r, s);
    CheckRecord(r);  // again: metadata from flags (gauge range) may add clipping warnings
    std::sort(r.warnings.begin(), r.warnings.end());
    r.warnings.erase(std::unique(r.warnings.begin(), r.warnings.end()), r.warnings.end());
    WriteHdf5Record(r, out, s.write);
    sum.channels = r.channels.size();
    sum.samples = r.channels.empty() ? 0 : r.channels[0].samples.size();
    sum.warnings = r.warnings;
    return sum;
  }
  // CSV: stream pieces of text -> parser -> appended HDF5 chunks.
  s.read.Validate(path);
  sum.streamed = true;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open (" + std::strerror(errno) + ")");
  WriteFileAtomicWith(out, [&](const std::string& tmp) {
    internal::CsvParser parser(path, s.read);
    std::unique_ptr<Hdf5RecordWriter> writer;
    std::vector<std::size_t> keep;
    std::vector<std::pair<double, double>> change;  // per kept channel: --units factor
    std::vector<internal::ClipScanner> clips;
    std::vector<char> clip_on;
    std::vector<std::vector<double>> pieces;
    std::string buf(s.chunk_bytes, '\0');
    std::string carry;
    auto flush = [&] {
      if (!parser.started()) return;
      Record& r = parser.record();
      if (!writer) {
        keep = Selection(r, s);
        writer = std::make_unique<Hdf5RecordWriter>(tmp, s.write);
        Record probe;  // gauge range may come from the file or from the user
        probe.gauge = r.gauge;
        for (const auto& m : s.metadata)
          if (m.key == "gauge_range_m")
            SetMetadata(probe, m.key, m.value, m.where, MetadataConflict::kOverride);
        for (std::size_t k : keep) {
          double scale, offset;
          UnitChange(r.channels[k], s, path, &scale, &offset);
          change.emplace_back(scale, offset);
          writer->AddChannel(r.channels[k]);
          const bool on =
              probe.gauge.range_m && *probe.gauge.range_m > 0 && r.channels[k].unit == "m";
          clips.emplace_back(path, r.channels[k].name, on ? *probe.gauge.range_m : 1.0, kClipRun);
          clip_on.push_back(on);
        }
      }
      parser.TakeSamples(&pieces);
      for (std::size_t i = 0; i < keep.size(); ++i) {
        std::vector<double>& p = pieces[keep[i]];
        if (change[i].first != 1.0 || change[i].second != 0.0)
          for (double& v : p) v = v * change[i].first + change[i].second;
        if (clip_on[i]) clips[i].Feed(p.data(), p.size());
        writer->Append(i, p.data(), p.size());
      }
    };
    while (in) {
      in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
      const std::size_t got = static_cast<std::size_t>(in.gcount());
      sum.bytes_in += got;
      if (got == 0) break;
      std::string_view piece(buf.data(), got);
      const std::size_t last_nl = piece.rfind('\n');
      if (last_nl == std::string_view::npos) {
        carry.append(piece);
        continue;
      }
      if (!carry.empty()) {
        carry.append(piece.substr(0, last_nl + 1));
        parser.Feed(carry);
        carry.clear();
      } else {
        parser.Feed(piece.substr(0, last_nl + 1));
      }
      carry.assign(piece.substr(last_nl + 1));
      flush();
    }
    if (!carry.empty()) parser.Feed(carry);
    parser.Finish();
    flush();
    if (!writer) throw Error(path + ": no data rows");
    Record& r = parser.record();
    ApplyMetadata(r, s);
    for (std::size_t i = 0; i < clips.size(); ++i)
      if (clip_on[i])
        for (auto& w : clips[i].Finish()) r.warnings.push_back(std::move(w));
    Record meta;
    meta.operating_point = r.operating_point;
    meta.surface = r.surface;
    meta.slider = r.slider;
    meta.gauge = r.gauge;
    meta.source_file = r.source_file;
    meta.source_format = r.source_format;
    meta.attributes = r.attributes;
    for (std::size_t k : keep) {
      internal::CheckTimeBase(path, r.channels[k]);  // fixed by Finish(), as CheckRecord would
      Channel c = r.channels[k];
      c.samples.clear();
      double scale, offset;
      UnitChange(c, s, path, &scale, &offset);
      if (auto w = internal::UnknownUnitWarning(path, c)) r.warnings.push_back(std::move(*w));
      meta.channels.push_back(std::move(c));
    }
    meta.warnings = r.warnings;
    writer->Finish(meta);
    sum.channels = keep.size();
    sum.samples = parser.rows();
    sum.warnings = r.warnings;
  });
  return sum;
}

}  // namespace roughvib::io
