#include "io/hdf5_record.h"

#include <hdf5.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <functional>
#include <future>
#include <map>
#include <optional>
#include <thread>

#include "common/config.h"
#include "common/errors.h"
#include "common/format.h"
#include "common/provenance.h"
#include "io/atomic_file.h"
#include "io/format.h"
#include "io/formats/readers.h"
#include "io/internal/hdf5_id.h"
#include "io/internal/hdf5_util.h"
#include "io/internal/hdf5_write.h"
#include "io/internal/text.h"
#include "io/metadata.h"
#include "io/record_layout.h"  // generated: kRecordLayoutJson

namespace roughvib::io {

namespace {

using Id = internal::Hdf5Id;

void Quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

[[noreturn]] void Fail(const std::string& file, const std::string& what) {
  throw Error(file + ": " + what);
}

Id Check(hid_t id, herr_t (*close)(hid_t), const std::string& file, const std::string& what) {
  if (id < 0) Fail(file, what);
  return Id(id, close);
}

void CheckErr(herr_t e, const std::string& file, const std::string& what) {
  if (e < 0) Fail(file, what);
}

using internal::AttrString;
using internal::CheckHdf5BeforeReading;
using internal::Members;
using internal::ReadString;

void AttrStr(hid_t obj, const char* name, const std::string& value, const std::string& file) {
  Id type = internal::Utf8StringType();
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id a = Check(H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, file,
               std::string("cannot create attribute ") + name);
  const char* p = value.c_str();
  CheckErr(H5Awrite(a, type, &p), file, std::string("cannot write attribute ") + name);
}

void AttrDouble(hid_t obj, const char* name, double v, const std::string& file) {
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id a = Check(H5Acreate2(obj, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
               file, std::string("cannot create attribute ") + name);
  CheckErr(H5Awrite(a, H5T_NATIVE_DOUBLE, &v), file, std::string("cannot write attribute ") + name);
}

void ScalarDouble(hid_t group, const char* name, double v, const char* units,
                  const std::string& file) {
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id d =
      Check(H5Dcreate2(group, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
            H5Dclose, file, std::string("cannot create dataset ") + name);
  CheckErr(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v), file,
           std::string("cannot write dataset ") + name);
  AttrStr(d, "units", units, file);
}

void ScalarString(hid_t group, const char* name, const std::string& v, const std::string& file) {
  Id type = internal::Utf8StringType();
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id d = Check(H5Dcreate2(group, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
               H5Dclose, file, std::string("cannot create dataset ") + name);
  const char* p = v.c_str();
  CheckErr(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p), file,
           std::string("cannot write ") + name);
}

Id Group(hid_t parent, const char* name, const std::string& file) {
  return Check(H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, file,
               std::string("cannot create group ") + name);
}

std::optional<double> AttrNumber(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return std::nullopt;
  Id a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  Id type(H5Aget_type(a), H5Tclose);
  const H5T_class_t c = H5Tget_class(type);
  if (c != H5T_FLOAT && c != H5T_INTEGER) return std::nullopt;
  Id space(H5Aget_space(a), H5Sclose);
  if (H5Sget_simple_extent_npoints(space) != 1) return std::nullopt;
  double v = 0;
  if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) < 0) return std::nullopt;
  return v;
}

bool Exists(hid_t loc, const std::string& path) {
  // Checks each component: H5Lexists fails on a path whose parent is missing.
  std::size_t pos = 0;
  while (true) {
    pos = path.find('/', pos + 1);
    const std::string prefix = path.substr(0, pos);
    if (!prefix.empty() && prefix != "/" && H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0)
      return false;
    if (pos == std::string::npos) return true;
  }
}

std::optional<double> DatasetNumber(hid_t loc, const std::string& path) {
  if (!Exists(loc, path)) return std::nullopt;
  Id d(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) return std::nullopt;
  double v = 0;
  Id space(H5Dget_space(d), H5Sclose);
  if (H5Sget_simple_extent_npoints(space) != 1) return std::nullopt;
  if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) < 0) return std::nullopt;
  return v;
}

std::string DatasetString(hid_t loc, const std::string& path) {
  if (!Exists(loc, path)) return {};
  Id d(H5Dopen2(loc, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) return {};
  return ReadString(d, false).value_or("");
}

nlohmann::json ParseJsonAttr(hid_t obj, const char* name, const std::string& where) {
  const auto s = AttrString(obj, name);
  if (!s) return nlohmann::json::object();
  // Under the limits of every JSON input (nesting depth, finite numbers): the message names
  // the attribute, the offset in its text and the limit.
  return config::ParseJson(*s, where + ": attribute " + name + " (JSON text)");
}

std::string ChannelGroupName(std::size_t k) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "ch%04zu", k);
  return buf;
}

}  // namespace

// ---------------------------------------------------------------- streaming writer

// With compression, full chunks are shuffled and deflated on worker threads (std::async) and
// written by this thread with H5Dwrite_chunk: the bytes are exactly what HDF5's shuffle and
// deflate filters produce, so any HDF5 reader decodes them; HDF5 itself is only called from
// the writing thread. In-flight chunks are bounded (2 per hardware thread), so memory is too.
struct Hdf5RecordWriter::Impl {
  std::string path;
  Hdf5WriteOptions options;
  internal::Hdf5WriteFile file;  // first: closed last, after every object in it (issue 34)
  Id channels;
  struct Chan {
    Id group, data;
    hsize_t size = 0;             // samples appended
    hsize_t chunks_sent = 0;      // chunks handed to the pipeline
    std::vector<double> pending;  // samples of the chunk being filled
    double quantum = 0;           // > 0: stored as int16 (options.integer_quantum)
  };
  std::vector<Chan> chans;
  struct Job {
    std::size_t channel;
    hsize_t chunk;
    std::future<std::vector<unsigned char>> bytes;
  };
  std::deque<Job> in_flight;
  std::size_t max_in_flight = 4;

  bool direct() const { return options.deflate_level > 0 && options.integer_quantum.empty(); }
  hsize_t chunk() const { return std::max<hsize_t>(1, options.chunk_samples); }

  static std::vector<unsigned char> Encode(std::vector<double> block, bool shuffle, int level,
                                           int strategy) {
    const std::size_t n = block.size(), bytes = n * sizeof(double);
    std::vector<unsigned char> raw(bytes);
    const auto* in = reinterpret_cast<const unsigned char*>(block.data());
    if (shuffle) {
      for (std::size_t b = 0; b < sizeof(double); ++b) {
        unsigned char* out = raw.data() + b * n;
        for (std::size_t i = 0; i < n; ++i) out[i] = in[i * sizeof(double) + b];
      }
    } else {
      std::memcpy(raw.data(), in, bytes);
    }
    // A zlib stream, as HDF5's deflate filter writes; Z_RLE finds the runs that shuffling makes
    // of sign/exponent bytes at a fraction of the default strategy's cost (mantissa noise does
    // not compress either way). Any inflate decodes it.
    z_stream zs{};
    std::vector<unsigned char> z;
    if (deflateInit2(&zs, level, Z_DEFLATED, 15, 8, strategy) != Z_OK) return z;
    z.resize(deflateBound(&zs, static_cast<uLong>(bytes)));
    zs.next_in = raw.data();
    zs.avail_in = static_cast<uInt>(bytes);
    zs.next_out = z.data();
    zs.avail_out = static_cast<uInt>(z.size());
    const int rc = deflate(&zs, Z_FINISH);
    z.resize(rc == Z_STREAM_END ? zs.total_out : 0);
    deflateEnd(&zs);
    return z;
  }

  void Submit(std::size_t k) {
    Chan& c = chans[k];
    std::vector<double> block(chunk(), 0.0);  // the last chunk is padded, as HDF5 stores it
    std::copy(c.pending.begin(), c.pending.end(), block.begin());
    c.pending.clear();
    const bool shuffle = options.shuffle;
    const int level = std::min(options.deflate_level, 9);
    const int strategy = options.deflate_rle ? Z_RLE : Z_DEFAULT_STRATEGY;
    in_flight.push_back(
        {k, c.chunks_sent++,
         std::async(std::launch::async, Encode, std::move(block), shuffle, level, strategy)});
    while (in_flight.size() > max_in_flight) WriteOldest();
  }

  void WriteOldest() {
    Job j = std::move(in_flight.front());
    in_flight.pop_front();
    const std::vector<unsigned char> z = j.bytes.get();
    if (z.empty()) Fail(path, "deflate failed");
    Chan& c = chans[j.channel];
    hsize_t dims[1] = {c.size};
    CheckErr(H5Dset_extent(c.data, dims), path, "cannot extend dataset");
    hsize_t offset[1] = {j.chunk * chunk()};
    CheckErr(H5Dwrite_chunk(c.data, H5P_DEFAULT, 0, offset, z.size(), z.data()), path,
             "cannot write a chunk");
    file.Check();  // a full disk ends a long write at the chunk that met it
  }

  void Drain() {
    for (std::size_t k = 0; k < chans.size(); ++k)
      if (!chans[k].pending.empty()) Submit(k);
    while (!in_flight.empty()) WriteOldest();
  }
};

Hdf5RecordWriter::Hdf5RecordWriter(const std::string& path, const Hdf5WriteOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Quiet();
  impl_->path = path;
  impl_->options = options;
  impl_->file = internal::Hdf5WriteFile(path, internal::Hdf5WriteFile::Mode::kCreate);
  impl_->channels = Group(impl_->file, "channels", path);
  impl_->max_in_flight = 2 * std::max(1u, std::thread::hardware_concurrency());
}

Hdf5RecordWriter::~Hdf5RecordWriter() {
  for (auto& j : impl_->in_flight) j.bytes.wait();  // no worker outlives its buffers
}

std::size_t Hdf5RecordWriter::AddChannel(const Channel& channel) {
  Impl& m = *impl_;
  const std::string gname = ChannelGroupName(m.chans.size());
  Impl::Chan c;
  c.group = Group(m.channels, gname.c_str(), m.path);
  hsize_t dims[1] = {0}, maxdims[1] = {H5S_UNLIMITED};
  Id space(H5Screate_simple(1, dims, maxdims), H5Sclose);
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  hsize_t chunk[1] = {std::max<hsize_t>(1, m.options.chunk_samples)};
  H5Pset_chunk(dcpl, 1, chunk);
  if (m.options.shuffle) H5Pset_shuffle(dcpl);
  if (m.options.deflate_level > 0)
    H5Pset_deflate(dcpl, static_cast<unsigned>(std::min(m.options.deflate_level, 9)));
  const auto quantum = m.options.integer_quantum.find(channel.name);
  c.quantum = quantum == m.options.integer_quantum.end() ? 0.0 : quantum->second;
  const hid_t type = c.quantum > 0 ? H5T_STD_I16LE : H5T_IEEE_F64LE;
  c.data = Check(H5Dcreate2(c.group, "data", type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose,
                 m.path, "cannot create dataset /channels/" + gname + "/data");
  m.chans.push_back(std::move(c));
  return m.chans.size() - 1;
}

void Hdf5RecordWriter::Append(std::size_t channel, const double* samples, std::size_t n) {
  if (n == 0) return;
  Impl& m = *impl_;
  Impl::Chan& c = m.chans.at(channel);
  if (m.direct()) {
    const std::size_t chunk = m.chunk();
    while (n > 0) {
      const std::size_t take = std::min(n, chunk - c.pending.size());
      c.pending.insert(c.pending.end(), samples, samples + take);
      c.size += take;
      samples += take;
      n -= take;
      if (c.pending.size() == chunk) m.Submit(channel);
    }
    return;
  }
  hsize_t newsize[1] = {c.size + n};
  CheckErr(H5Dset_extent(c.data, newsize), m.path, "cannot extend dataset");
  Id fspace(H5Dget_space(c.data), H5Sclose);
  hsize_t start[1] = {c.size}, count[1] = {n};
  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
  Id mspace(H5Screate_simple(1, count, nullptr), H5Sclose);
  if (c.quantum > 0) {
    std::vector<std::int16_t> q(n);
    for (std::size_t k = 0; k < n; ++k) {
      const double v = std::round(samples[k] / c.quantum);
      if (!(std::abs(v) <= 32767))
        Fail(m.path, "sample " + std::to_string(c.size + k) + " = " + std::to_string(samples[k]) +
                         " does not fit 16-bit integers of quantum " + std::to_string(c.quantum));
      q[k] = static_cast<std::int16_t>(v);
    }
    CheckErr(H5Dwrite(c.data, H5T_NATIVE_INT16, mspace, fspace, H5P_DEFAULT, q.data()), m.path,
             "cannot write samples");
    c.size += n;
    m.file.Check();
    return;
  }
  CheckErr(H5Dwrite(c.data, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, samples), m.path,
           "cannot write samples");
  c.size += n;
  m.file.Check();
}

void Hdf5RecordWriter::Finish(const Record& r) {
  Impl& m = *impl_;
  const std::string& f = m.path;
  if (r.channels.size() != m.chans.size()) Fail(f, "internal: channel count changed while writing");
  m.Drain();
  for (std::size_t k = 0; k < m.chans.size(); ++k) {
    const Channel& ch = r.channels[k];
    Impl::Chan& c = m.chans[k];
    AttrStr(c.group, "name", ch.name, f);
    AttrStr(c.group, "unit", ch.unit, f);
    AttrStr(c.group, "original_unit", ch.original_unit, f);
    AttrDouble(c.group, "si_scale", ch.si_scale, f);
    AttrDouble(c.group, "si_offset", ch.si_offset, f);
    AttrStr(c.group, "attributes", ch.attributes.dump(), f);
    // NWB TimeSeries data attributes; NeXus @units.
    AttrStr(c.data, "unit", ch.unit, f);
    AttrStr(c.data, "units", ch.unit, f);
    const bool integer = c.quantum > 0;
    AttrDouble(c.data, "conversion", integer ? c.quantum : 1.0, f);
    AttrDouble(c.data, "offset", 0.0, f);
    AttrDouble(c.data, "resolution", integer ? c.quantum : -1.0, f);
    Id space(H5Screate(H5S_SCALAR), H5Sclose);
    Id st = Check(H5Dcreate2(c.group, "starting_time", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                             H5P_DEFAULT, H5P_DEFAULT),
                  H5Dclose, f, "cannot create starting_time");
    CheckErr(H5Dwrite(st, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &ch.t0_s), f,
             "cannot write starting_time");
    AttrDouble(st, "rate", ch.rate_Hz(), f);
    AttrDouble(st, "dt_s", ch.dt_s, f);
    AttrStr(st, "unit", "seconds", f);
    AttrStr(st, "units", "s", f);
  }
  AttrStr(m.file, "schema", kRecordSchema, f);
  AttrStr(m.file, "schema_version", kRecordSchemaVersion, f);
  AttrStr(m.file, "source_file", r.source_file, f);
  AttrStr(m.file, "source_format", r.source_format, f);
  AttrStr(m.file, "provenance", Provenance(m.options.command).dump(), f);
  AttrStr(m.file, "attributes", r.attributes.dump(), f);
  AttrStr(m.file, "warnings", nlohmann::json(r.warnings).dump(), f);
  {
    Id meta = Group(m.file, "metadata", f);
    std::map<std::string_view, Id> groups;  // /metadata/<group>, each present, empty or not
    for (const char* g : {"operating_point", "slider", "gauge"}) groups[g] = Group(meta, g, f);
    for (const MetadataKey& k : MetadataKeys()) {
      const hid_t at = k.group.empty() ? hid_t(meta) : hid_t(groups.at(k.group));
      const std::string field(k.field);
      const nlohmann::json v = MetadataValue(k, r);  // null: absent, no dataset
      if (v.is_number())
        ScalarDouble(at, field.c_str(), v.get<double>(), std::string(k.unit).c_str(), f);
      else if (v.is_string())
        ScalarString(at, field.c_str(), v.get<std::string>(), f);
    }
  }
  m.chans.clear();
  m.channels = Id();
  m.file.Close();  // writes the metadata; throws naming the cause of a failed write
}

void WriteHdf5Record(const Record& record, const std::string& path,
                     const Hdf5WriteOptions& options) {
  WriteFileAtomicWith(path, [&](const std::string& tmp) {
    Hdf5RecordWriter w(tmp, options);
    for (const Channel& c : record.channels) {
      const std::size_t k = w.AddChannel(c);
      w.Append(k, c.samples.data(), c.samples.size());
    }
    w.Finish(record);
  });
}

// ---------------------------------------------------------------- reader

Record ReadHdf5Record(const std::string& path) {
  Quiet();
  if (H5Fis_hdf5(path.c_str()) <= 0) Fail(path, "not an HDF5 file (or unreadable)");
  CheckHdf5BeforeReading(path);  // before libhdf5 trusts them
  Id file = Check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, path,
                  "cannot open HDF5 file");
  const auto schema = AttrString(file, "schema");
  if (!schema || *schema != kRecordSchema)
    Fail(path, "not a roughvib record: root attribute schema = " +
                   (schema ? "\"" + *schema + "\"" : std::string("(absent)")) + ", expected \"" +
                   kRecordSchema + "\"");
  const auto version = AttrString(file, "schema_version").value_or("");
  if (version.substr(0, 2) != "1.")
    Fail(path,
         "record schema_version \"" + version + "\" is not supported (this roughvib reads 1.x)");
  Record r;
  r.source_file = AttrString(file, "source_file").value_or(path);
  r.source_format = AttrString(file, "source_format").value_or("hdf5");
  r.attributes = ParseJsonAttr(file, "attributes", path + ": /");
  const nlohmann::json warnings = ParseJsonAttr(file, "warnings", path + ": /");
  if (warnings.is_array())
    for (const auto& w : warnings) r.warnings.push_back(w.get<std::string>());
  if (!Exists(file, "/channels")) Fail(path, "/channels: group missing");
  Id chans =
      Check(H5Gopen2(file, "/channels", H5P_DEFAULT), H5Gclose, path, "/channels: cannot open");
  for (const std::string& g : Members(chans)) {
    const std::string where = path + ": /channels/" + g;
    Id grp = Check(H5Gopen2(chans, g.c_str(), H5P_DEFAULT), H5Gclose, path,
                   "/channels/" + g + ": not a group");
    Channel c;
    c.name = AttrString(grp, "name").value_or(g);
    c.unit = AttrString(grp, "unit").value_or("");
    c.original_unit = AttrString(grp, "original_unit").value_or(c.unit);
    c.si_scale = AttrNumber(grp, "si_scale").value_or(1.0);
    c.si_offset = AttrNumber(grp, "si_offset").value_or(0.0);
    c.attributes = ParseJsonAttr(grp, "attributes", where);
    if (H5Lexists(grp, "data", H5P_DEFAULT) <= 0) Fail(where, "dataset data missing");
    Id d = Check(H5Dopen2(grp, "data", H5P_DEFAULT), H5Dclose, path,
                 "/channels/" + g + "/data: cannot open");
    Id space(H5Dget_space(d), H5Sclose);
    if (H5Sget_simple_extent_ndims(space) != 1) Fail(where, "data: expected a 1-D dataset");
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    if (n < 0) Fail(where, "data: unreadable dataspace");
    internal::CheckDeclaredExtent(d, static_cast<std::uint64_t>(n), where + "/data");
    Id type(H5Dget_type(d), H5Tclose);
    const H5T_class_t cls = H5Tget_class(type);
    c.samples.resize(static_cast<std::size_t>(n));
    const double conversion = AttrNumber(d, "conversion").value_or(1.0);
    const double offset = AttrNumber(d, "offset").value_or(0.0);
    if (cls == H5T_FLOAT) {
      if (n > 0)
        CheckErr(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.samples.data()),
                 path, "/channels/" + g + "/data: read failed (corrupt or truncated file?)");
      if (conversion != 1.0 || offset != 0.0)
        for (double& v : c.samples) v = v * conversion + offset;
    } else if (cls == H5T_INTEGER) {
      // Raw ADC counts (NWB): physical = data * conversion + offset.
      std::vector<long long> raw(static_cast<std::size_t>(n));
      if (n > 0)
        CheckErr(H5Dread(d, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()), path,
                 "/channels/" + g + "/data: read failed (corrupt or truncated file?)");
      for (std::size_t k = 0; k < raw.size(); ++k)
        c.samples[k] = static_cast<double>(raw[k]) * conversion + offset;
      c.attributes["raw_integer_data"] = {{"conversion", conversion}, {"offset", offset}};
    } else {
      Fail(where, "data: expected a float or integer dataset");
    }
    if (H5Lexists(grp, "starting_time", H5P_DEFAULT) <= 0)
      Fail(where, "dataset starting_time missing");
    Id st = Check(H5Dopen2(grp, "starting_time", H5P_DEFAULT), H5Dclose, path,
                  "/channels/" + g + "/starting_time");
    CheckErr(H5Dread(st, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &c.t0_s), path,
             "starting_time: read failed");
    if (const auto dt = AttrNumber(st, "dt_s")) {
      c.dt_s = *dt;
    } else if (const auto rate = AttrNumber(st, "rate"); rate && *rate > 0) {
      c.dt_s = 1.0 / *rate;
    } else {
      Fail(where, "starting_time: attribute rate (Hz) missing or not > 0");
    }
    r.channels.push_back(std::move(c));
  }
  for (const MetadataKey& k : MetadataKeys()) {
    const std::string at =
        "/metadata/" + (k.group.empty() ? "" : std::string(k.group) + "/") + std::string(k.field);
    if (k.number)
      *k.number(r) = DatasetNumber(file, at);
    else
      *k.text(r) = DatasetString(file, at);
  }
  return r;
}

// ---------------------------------------------------------------- validation

namespace {

bool Match(const std::string& pattern, const std::string& path) {
  std::vector<std::string_view> a, b;
  internal::Split(pattern, '/', &a);
  internal::Split(path, '/', &b);
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] != "*" && a[i] != b[i]) return false;
  return true;
}

std::string ParentGroup(const std::string& path) {
  const std::size_t at = path.rfind('/');
  return at == 0 ? "/" : path.substr(0, at);
}

const char* TypeClass(hid_t type) {
  switch (H5Tget_class(type)) {
    case H5T_FLOAT:
      return "float";
    case H5T_INTEGER:
      return "integer";
    case H5T_STRING:
      return "string";
    default:
      return "other";
  }
}

bool TypeOk(const std::string& want, const std::string& got) {
  return want == got || (want == "number" && (got == "float" || got == "integer"));
}

// Problems found by ValidateHdf5Record, each "<file>: <object>: <what>".
struct Problems {
  const std::string& path;
  std::vector<std::string> list;
  void Add(const std::string& obj, const std::string& what) {
    list.push_back(path + ": " + obj + ": " + what);
  }
};

// Every object below the root of `file`, by absolute path, with its kind ("group", "dataset",
// "other"); the root itself as "/".
std::map<std::string, std::string> Objects(hid_t file) {
  std::map<std::string, std::string> objects{{"/", "group"}};
  std::function<void(const std::string&)> walk = [&](const std::string& g) {
    Id grp(H5Gopen2(file, g.c_str(), H5P_DEFAULT), H5Gclose);
    if (!grp.valid()) return;
    for (const std::string& m : Members(grp)) {
      const std::string p = (g == "/" ? "" : g) + "/" + m;
      Id o(H5Oopen(file, p.c_str(), H5P_DEFAULT), H5Oclose);
      const H5I_type_t t = o.valid() ? H5Iget_type(o) : H5I_BADID;
      objects[p] = t == H5I_GROUP ? "group" : t == H5I_DATASET ? "dataset" : "other";
      if (t == H5I_GROUP) walk(p);
    }
  };
  walk("/");
  return objects;
}

// Dataset `obj` at `p` against its layout entry: "type", "rank", "chunked", "filters".
void CheckDataset(hid_t obj, const std::string& p, const nlohmann::json& spec, Problems& problems) {
  Id type(H5Dget_type(obj), H5Tclose);
  Id space(H5Dget_space(obj), H5Sclose);
  const std::string cls = TypeClass(type);
  if (spec.contains("type") && !TypeOk(spec["type"], cls))
    problems.Add(p, "dataset type " + cls + ", expected " + spec["type"].get<std::string>());
  const int rank = H5Sget_simple_extent_ndims(space);
  if (spec.contains("rank") && spec["rank"].get<int>() != rank)
    problems.Add(p, "rank " + std::to_string(rank) + ", expected " + spec["rank"].dump());
  if (!spec.value("chunked", false) && !spec.contains("filters")) return;
  Id dcpl(H5Dget_create_plist(obj), H5Pclose);
  if (spec.value("chunked", false) && H5Pget_layout(dcpl) != H5D_CHUNKED)
    problems.Add(p, "dataset is not chunked");
  const nlohmann::json filters = spec.value("filters", nlohmann::json::array());
  for (const auto& fname : filters) {
    const H5Z_filter_t want = fname == "deflate"   ? H5Z_FILTER_DEFLATE
                              : fname == "shuffle" ? H5Z_FILTER_SHUFFLE
                                                   : -1;
    bool found = false;
    for (int i = 0; i < H5Pget_nfilters(dcpl); ++i) {
      unsigned flags = 0;
      std::size_t nelem = 0;
      unsigned cd[8];
      char name[64];
      unsigned config = 0;
      if (H5Pget_filter2(dcpl, static_cast<unsigned>(i), &flags, &nelem, cd, sizeof name, name,
                         &config) == want)
        found = true;
    }
    if (!found) problems.Add(p, "dataset lacks the " + fname.get<std::string>() + " filter");
  }
}

// The attributes of `obj` at `p` against the layout entry's "attributes": presence when
// required, type, and for strings "const", "enum", "json", for numbers "const", "positive".
void CheckAttributes(hid_t obj, const std::string& p, const nlohmann::json& spec,
                     Problems& problems) {
  const nlohmann::json attr_specs = spec.value("attributes", nlohmann::json::object());
  for (const auto& [aname, aspec] : attr_specs.items()) {
    if (H5Aexists(obj, aname.c_str()) <= 0) {
      if (aspec.value("required", false)) problems.Add(p, "attribute " + aname + " missing");
      continue;
    }
    Id a(H5Aopen(obj, aname.c_str(), H5P_DEFAULT), H5Aclose);
    Id type(H5Aget_type(a), H5Tclose);
    const std::string cls = TypeClass(type);
    if (aspec.contains("type") && !TypeOk(aspec["type"], cls)) {
      problems.Add(p, "attribute " + aname + " has type " + cls + ", expected " +
                          aspec["type"].get<std::string>());
      continue;
    }
    if (cls == "string") {
      const std::string v = ReadString(a, true).value_or("");
      if (aspec.contains("const") && aspec["const"] != v)
        problems.Add(p,
                     "attribute " + aname + " = \"" + v + "\", expected " + aspec["const"].dump());
      if (aspec.contains("enum") &&
          std::find(aspec["enum"].begin(), aspec["enum"].end(), v) == aspec["enum"].end())
        problems.Add(
            p, "attribute " + aname + " = \"" + v + "\", expected one of " + aspec["enum"].dump());
      if (aspec.value("json", false)) {
        try {
          config::ParseJson(v, "attribute " + aname + " (JSON text)");
        } catch (const Error& e) {
          problems.Add(p, e.what());
        }
      }
    } else {
      const auto v = AttrNumber(obj, aname.c_str());
      if (v && aspec.contains("const") && aspec["const"].get<double>() != *v)
        problems.Add(p, "attribute " + aname + " = " + FormatShortest(*v) + ", expected " +
                            aspec["const"].dump());
      if (v && aspec.value("positive", false) && !(*v > 0))
        problems.Add(p, "attribute " + aname + " = " + FormatShortest(*v) + ", expected > 0");
    }
  }
}

// One layout entry: its objects present when required (and at least "min_count"), each of
// the "kind" it names, its datasets and attributes as described.
void CheckSpec(hid_t file, const nlohmann::json& spec,
               const std::map<std::string, std::string>& objects, Problems& problems) {
  const std::string pattern = spec.at("path");
  std::vector<std::string> hits;
  for (const auto& [p, kind] : objects)
    if (Match(pattern, p)) hits.push_back(p);
  const bool required = spec.value("required", false);
  if (required && hits.empty())
    problems.Add(pattern, "required " + spec.value("kind", std::string("object")) + " missing");
  if (spec.contains("min_count") && hits.size() < spec["min_count"].get<std::size_t>())
    problems.Add(pattern, "expected at least " + spec["min_count"].dump() + " of these, found " +
                              std::to_string(hits.size()));
  for (const std::string& p : hits) {
    const std::string kind = objects.at(p);
    if (spec.contains("kind") && spec["kind"] != kind) {
      problems.Add(p, "is a " + kind + ", expected a " + spec["kind"].get<std::string>());
      continue;
    }
    Id obj(H5Oopen(file, p.c_str(), H5P_DEFAULT), H5Oclose);
    if (!obj.valid()) {
      problems.Add(p, "cannot open");
      continue;
    }
    if (kind == "dataset") CheckDataset(obj, p, spec, problems);
    CheckAttributes(obj, p, spec, problems);
  }
}

// Closed groups: every member of a group the layout lists as "closed" must be described.
void CheckClosedGroups(const std::map<std::string, std::string>& objects,
                       const nlohmann::json& layout, Problems& problems) {
  const auto& specs = layout.at("objects");
  for (const auto& [p, kind] : objects) {
    if (p == "/") continue;
    bool parent_closed = false;
    const nlohmann::json closed = layout.value("closed", nlohmann::json::array());
    for (const auto& c : closed)
      if (Match(c.get<std::string>(), ParentGroup(p))) parent_closed = true;
    if (!parent_closed) continue;
    bool described = false;
    for (const auto& spec : specs)
      if (Match(spec.at("path").get<std::string>(), p)) described = true;
    if (!described)
      problems.Add(p, "unexpected " + kind + " (not in the record layout " +
                          layout.value("schema_version", std::string()) + ")");
  }
}

}  // namespace

std::vector<std::string> ValidateHdf5Record(const std::string& path, const nlohmann::json& layout) {
  Quiet();
  Problems problems{path, {}};
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    problems.list.push_back(path + ": not an HDF5 file (or unreadable)");
    return problems.list;
  }
  try {
    CheckHdf5BeforeReading(path);  // before libhdf5 trusts them
  } catch (const Error& e) {
    problems.list.push_back(e.what());
    return problems.list;
  }
  Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) {
    problems.list.push_back(path + ": cannot open HDF5 file (corrupt or truncated?)");
    return problems.list;
  }
  const std::map<std::string, std::string> objects = Objects(file);
  for (const auto& spec : layout.at("objects")) CheckSpec(file, spec, objects, problems);
  CheckClosedGroups(objects, layout, problems);
  if (problems.list.empty()) {
    try {
      Record r = ReadHdf5Record(path);
      r.source_file = path;
      CheckRecord(r);
    } catch (const Error& e) {
      problems.list.push_back(e.what());
    }
  }
  return problems.list;
}

const nlohmann::json& RecordLayout() {
  static const nlohmann::json layout = nlohmann::json::parse(kRecordLayoutJson);
  return layout;
}

// ---------------------------------------------------------------- registry entry

namespace {
int SniffHdf5(std::span<const std::uint8_t> head, std::string_view) {
  static const std::uint8_t magic[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  return head.size() >= 8 && std::memcmp(head.data(), magic, 8) == 0 ? 95 : 0;
}
std::unique_ptr<RecordSource> OpenHdf5(const std::string& path, const ImportOptions&) {
  Record r = ReadHdf5Record(path);
  if (r.source_file.empty()) r.source_file = path;  // written by a tool that left them empty
  if (r.source_format.empty()) r.source_format = "hdf5";
  return WholeRecordSource(std::move(r), "hdf5");
}
}  // namespace

FormatReader Hdf5Format() {
  return {"hdf5", {".h5", ".hdf5"}, RateUse::kUnused, SniffHdf5, OpenHdf5, nullptr};
}

}  // namespace roughvib::io
