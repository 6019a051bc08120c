#include "io/import.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <span>

#include "common/errors.h"
#include "io/atomic_file.h"
#include "io/internal/checks.h"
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

// The channels kept (--channel, in the order asked; else all), at most kMaxRecordChannels.
std::vector<std::size_t> Selection(const Record& r, const ImportSettings& s) {
  std::vector<std::size_t> keep;
  if (s.channels.empty()) {
    for (std::size_t k = 0; k < r.channels.size(); ++k) keep.push_back(k);
  } else {
    for (const std::string& name : s.channels) {
      if (auto d = r.attributes.find("dropped_channels");
          d != r.attributes.end() && d->contains(name))
        throw Error((*d)[name].get<std::string>());  // left out by CheckRecord: say why
      (void)r.channel(name);                         // throws "no channel NAME (channels: ...)"
      for (std::size_t k = 0; k < r.channels.size(); ++k)
        if (r.channels[k].name == name) keep.push_back(k);
    }
  }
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
  return keep;
}

// A record read whole, checked, with the settings applied: what ReadRecord and the import of a
// source that does not stream make of it.
Record Settle(Record r, const std::string& path, const ImportSettings& s) {
  CheckRecord(r, path);
  ApplySettings(r, s);
  CheckRecord(r);  // again: metadata from flags (gauge range) may add clipping warnings
  return r;
}

ImportSummary ImportWhole(RecordSource& src, const std::string& path, const std::string& out,
                          const ImportSettings& s) {
  ImportSummary sum;
  sum.format = src.format();
  Record r = Settle(src.ReadAll(), path, s);
  std::sort(r.warnings.begin(), r.warnings.end());
  r.warnings.erase(std::unique(r.warnings.begin(), r.warnings.end()), r.warnings.end());
  WriteHdf5Record(r, out, s.write);
  sum.channels = r.channels.size();
  sum.samples = r.channels.empty() ? 0 : r.channels[0].samples.size();
  sum.warnings = r.warnings;
  return sum;
}

// Thrown by ImportStreamed at a non-finite sample (ImportToHdf5 then reads the file whole).
struct NonFiniteSample {};

void AddWarning(Record& r, std::string w) {
  if (std::find(r.warnings.begin(), r.warnings.end(), w) == r.warnings.end())
    r.warnings.push_back(std::move(w));
}

// A kept channel while streaming: as written (--units applied), the factor --units puts on its
// samples, and its clipping scan when the gauge range is known and it is a length.
struct StreamedChannel {
  Channel channel;
  double scale = 1, offset = 0;
  std::optional<internal::ClipScanner> clip;
};

// The checks and settings of Settle, on a header and pieces instead of a whole record: the
// header's checks first when it is final (as CheckRecord's come first), then channel selection
// and --units, the samples appended as they come, and at the end the checks of the complete
// header, the metadata and the warnings.
ImportSummary ImportStreamed(RecordSource& src, const std::string& path, const std::string& out,
                             const ImportSettings& s) {
  const Record& h = src.header();
  std::vector<std::uint64_t> counts(h.channels.size(), 0);
  if (src.header_final()) {
    for (std::size_t k = 0; k < counts.size(); ++k) counts[k] = src.sample_count(k).value_or(0);
    internal::CheckChannels(h, counts, path);
    std::fill(counts.begin(), counts.end(), 0);
  }
  const std::vector<std::size_t> keep = Selection(h, s);
  std::vector<int> slot(h.channels.size(), -1);  // header channel -> kept position
  Record probe;  // the gauge range may come from the file or from the user
  probe.gauge = h.gauge;
  for (const auto& m : s.metadata)
    if (m.key == "gauge_range_m")
      SetMetadata(probe, m.key, m.value, m.where, MetadataConflict::kOverride);
  const std::optional<double> range = probe.gauge.range_m;
  std::vector<StreamedChannel> kept;
  for (std::size_t k : keep) {
    StreamedChannel c;
    c.channel = h.channels[k];
    UnitChange(c.channel, s, path, &c.scale, &c.offset);
    if (range && *range > 0 && c.channel.unit == "m")
      c.clip.emplace(path, c.channel.name, *range, kClipRun);
    slot[k] = static_cast<int>(kept.size());
    kept.push_back(std::move(c));
  }
  ImportSummary sum;
  sum.format = src.format();
  sum.streamed = true;
  WriteFileAtomicWith(out, [&](const std::string& tmp) {
    Hdf5RecordWriter writer(tmp, s.write);
    for (const StreamedChannel& c : kept) writer.AddChannel(c.channel);
    std::vector<double> si;
    src.Read([&](std::size_t k, std::span<const double> piece) {
      counts[k] += piece.size();
      for (double v : piece)
        if (!std::isfinite(v)) throw NonFiniteSample{};
      if (slot[k] < 0) return;
      StreamedChannel& c = kept[static_cast<std::size_t>(slot[k])];
      if (c.scale != 1.0 || c.offset != 0.0) {
        si.assign(piece.begin(), piece.end());
        for (double& v : si) v = v * c.scale + c.offset;
        piece = si;
      }
      if (c.clip) c.clip->Feed(piece.data(), piece.size());
      writer.Append(static_cast<std::size_t>(slot[k]), piece.data(), piece.size());
    });
    internal::CheckChannels(src.header(), counts, path);  // complete now
    Record r = src.header();
    r.channels.clear();
    for (std::size_t i = 0; i < keep.size(); ++i) {
      Channel c = src.header().channels[keep[i]];  // final time base and attributes
      double scale, offset;
      UnitChange(c, s, path, &scale, &offset);
      r.channels.push_back(std::move(c));
    }
    ApplyMetadata(r, s);
    for (StreamedChannel& c : kept)
      if (c.clip)
        for (auto& w : c.clip->Finish()) AddWarning(r, std::move(w));
    for (const Channel& c : r.channels)
      if (auto w = internal::UnknownUnitWarning(path, c)) AddWarning(r, std::move(*w));
    writer.Finish(r);
    sum.channels = keep.size();
    sum.samples = keep.empty() ? 0 : counts[keep.front()];
    sum.warnings = r.warnings;
  });
  return sum;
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
  return Settle(OpenRecord(path, s.read)->ReadAll(), path, s);
}

ImportSummary ImportToHdf5(const std::string& path, const std::string& out,
                           const ImportSettings& s) {
  const std::unique_ptr<RecordSource> src = OpenRecord(path, s.read);
  if (!src->streams()) return ImportWhole(*src, path, out, s);
  try {
    return ImportStreamed(*src, path, out, s);
  } catch (const NonFiniteSample&) {
    return ImportWhole(*OpenRecord(path, s.read), path, out, s);
  }
}

}  // namespace roughvib::io
