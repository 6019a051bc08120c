#include "io/hdf5_tree.h"

#include <hdf5.h>

#include <algorithm>
#include <cstring>

#include "common/errors.h"
#include "io/internal/hdf5_id.h"
#include "io/internal/hdf5_util.h"
#include "io/internal/hdf5_write.h"

namespace roughvib::io {

namespace {

using Id = internal::Hdf5Id;

}  // namespace

struct Hdf5Tree::Impl {
  std::string path;
  internal::Hdf5WriteFile file;  // writes that cannot leave libhdf5 inconsistent (issue 34)

  [[noreturn]] void Fail(const std::string& what) const { throw Error(path + ": " + what); }
  Id Open(const std::string& object) const {
    Id o(H5Oopen(file, object.c_str(), H5P_DEFAULT), H5Oclose);
    if (!o.valid()) Fail(object + ": cannot open object");
    return o;
  }
  void WriteAttr(const std::string& object, const std::string& name, hid_t file_type,
                 hid_t mem_type, const void* value) {
    Id o = Open(object);
    if (H5Aexists(o, name.c_str()) > 0) H5Adelete(o, name.c_str());
    Id space(H5Screate(H5S_SCALAR), H5Sclose);
    Id a(H5Acreate2(o, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!a.valid() || H5Awrite(a, mem_type, value) < 0)
      Fail(object + ": cannot write attribute " + name);
    file.Check();
  }
  void Dataset(const std::string& where, hid_t file_type, hid_t mem_type, const void* data,
               std::uint64_t count, const std::vector<std::uint64_t>& dims_in,
               const std::string& units) {
    std::vector<hsize_t> dims(dims_in.empty() ? 1 : dims_in.size(), count);
    std::copy(dims_in.begin(), dims_in.end(), dims.begin());
    std::uint64_t product = 1;
    for (auto d : dims) product *= d;
    if (product != count) Fail(where + ": internal: shape does not match the data");
    Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
    Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    if (count > 4096) {
      // Chunks of about 64 Ki elements along the first axis, whole rows.
      std::vector<hsize_t> chunk = dims;
      hsize_t row = 1;
      for (std::size_t k = 1; k < dims.size(); ++k) row *= dims[k];
      chunk[0] =
          std::max<hsize_t>(1, std::min<hsize_t>(dims[0], (1u << 16) / std::max<hsize_t>(1, row)));
      H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
      H5Pset_shuffle(dcpl);
      H5Pset_deflate(dcpl, 1);
    }
    Id d(H5Dcreate2(file, where.c_str(), file_type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
         H5Dclose);
    if (!d.valid()) Fail(where + ": cannot create dataset");
    if (count > 0 && H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
      Fail(where + ": cannot write dataset");
    d.Reset();
    file.Check();  // a full disk ends the write here, named with its cause
    if (!units.empty()) {
      Id t = internal::Utf8StringType();
      const char* p = units.c_str();
      WriteAttr(where, "units", t, t, &p);
    }
  }
  // A scalar dataset `where` of `file_type` holding *value (of `mem_type`). Throws naming it.
  void Scalar(const std::string& where, hid_t file_type, hid_t mem_type, const void* value) {
    Id space(H5Screate(H5S_SCALAR), H5Sclose);
    Id d(H5Dcreate2(file, where.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
         H5Dclose);
    if (!d.valid() || H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, value) < 0)
      Fail(where + ": cannot write dataset");
  }
};

Hdf5Tree::Hdf5Tree(const std::string& path, Mode mode) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->file =
      internal::Hdf5WriteFile(path, mode == Mode::kCreate ? internal::Hdf5WriteFile::Mode::kCreate
                                                          : internal::Hdf5WriteFile::Mode::kAppend);
}

Hdf5Tree::~Hdf5Tree() = default;

void Hdf5Tree::Close() { impl_->file.Close(); }

void Hdf5Tree::Group(const std::string& path) {
  Id g(H5Gcreate2(impl_->file, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) impl_->Fail(path + ": cannot create group");
}

void Hdf5Tree::Attr(const std::string& object, const std::string& name, const std::string& value) {
  Id t = internal::Utf8StringType();
  const char* p = value.c_str();
  impl_->WriteAttr(object, name, t, t, &p);
}
void Hdf5Tree::Attr(const std::string& object, const std::string& name, const char* value) {
  Attr(object, name, std::string(value));
}
void Hdf5Tree::Attr(const std::string& object, const std::string& name, double value) {
  impl_->WriteAttr(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}
void Hdf5Tree::AttrInt(const std::string& object, const std::string& name, std::int64_t value) {
  impl_->WriteAttr(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}

void Hdf5Tree::Doubles(const std::string& path, const std::vector<double>& data,
                       const std::string& units, const std::vector<std::uint64_t>& dims) {
  impl_->Dataset(path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data.data(), data.size(), dims, units);
}
void Hdf5Tree::Ints(const std::string& path, const std::vector<std::int64_t>& data,
                    const std::string& units, const std::vector<std::uint64_t>& dims) {
  impl_->Dataset(path, H5T_STD_I64LE, H5T_NATIVE_INT64, data.data(), data.size(), dims, units);
}
void Hdf5Tree::Strings(const std::string& path, const std::vector<std::string>& data) {
  std::vector<const char*> p;
  for (const auto& s : data) p.push_back(s.c_str());
  Id t = internal::Utf8StringType();
  impl_->Dataset(path, t, t, p.data(), p.size(), {}, "");
}
void Hdf5Tree::ScalarDouble(const std::string& path, double v, const std::string& units) {
  impl_->Scalar(path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v);
  if (!units.empty()) Attr(path, "units", units);
}
void Hdf5Tree::ScalarInt(const std::string& path, std::int64_t v, const std::string& units) {
  impl_->Scalar(path, H5T_STD_I64LE, H5T_NATIVE_INT64, &v);
  if (!units.empty()) Attr(path, "units", units);
}
void Hdf5Tree::ScalarString(const std::string& path, const std::string& v) {
  Id t = internal::Utf8StringType();
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id d(H5Dcreate2(impl_->file, path.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
       H5Dclose);
  const char* p = v.c_str();
  if (!d.valid() || H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p) < 0)
    impl_->Fail(path + ": cannot write dataset");
}

// ---------------------------------------------------------------- channel stream

namespace {

std::string ReadStringAttr(hid_t obj, const char* name) {
  return internal::AttrString(obj, name).value_or("");
}

bool ReadNumberAttr(hid_t obj, const char* name, double* v) {
  if (H5Aexists(obj, name) <= 0) return false;
  Id a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  return H5Aread(a, H5T_NATIVE_DOUBLE, v) >= 0;
}

Id OpenHdf5File(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (H5Fis_hdf5(path.c_str()) <= 0) throw Error(path + ": not an HDF5 file (or unreadable)");
  internal::CheckHdf5BeforeReading(path);  // before libhdf5 trusts them
  Id f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) throw Error(path + ": cannot open HDF5 file");
  if (H5Lexists(f, "/channels", H5P_DEFAULT) <= 0)
    throw Error(path + ": /channels: group missing (not a roughvib record)");
  return f;
}

}  // namespace

struct Hdf5ChannelStream::Impl {
  std::string path, channel, group, unit;
  Id file, data, space;
  std::uint64_t n = 0;
  double dt = 0, t0 = 0, conversion = 1, offset = 0;
  std::size_t chunk = 1;
};

std::vector<std::string> Hdf5ChannelStream::ChannelNames(const std::string& path) {
  Id f = OpenHdf5File(path);
  Id chans(H5Gopen2(f, "/channels", H5P_DEFAULT), H5Gclose);
  std::vector<std::string> names;
  for (const auto& g : internal::Members(chans)) {
    Id grp(H5Gopen2(chans, g.c_str(), H5P_DEFAULT), H5Gclose);
    if (!grp.valid()) continue;
    const std::string name = ReadStringAttr(grp, "name");
    names.push_back(name.empty() ? g : name);
  }
  return names;
}

Hdf5ChannelStream::Hdf5ChannelStream(const std::string& path, const std::string& channel)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.path = path;
  m.channel = channel;
  m.file = OpenHdf5File(path);
  Id chans(H5Gopen2(m.file, "/channels", H5P_DEFAULT), H5Gclose);
  std::string names;
  for (const auto& g : internal::Members(chans)) {
    Id grp(H5Gopen2(chans, g.c_str(), H5P_DEFAULT), H5Gclose);
    if (!grp.valid()) continue;
    std::string name = ReadStringAttr(grp, "name");
    if (name.empty()) name = g;
    names += (names.empty() ? "\"" : ", \"") + name + "\"";
    if (name != channel) continue;
    m.group = "/channels/" + g;
    m.unit = ReadStringAttr(grp, "unit");
    m.data = Id(H5Dopen2(grp, "data", H5P_DEFAULT), H5Dclose);
    if (!m.data.valid()) throw Error(path + ": " + m.group + "/data: cannot open");
    m.space = Id(H5Dget_space(m.data), H5Sclose);
    if (H5Sget_simple_extent_ndims(m.space) != 1)
      throw Error(path + ": " + m.group + "/data: expected a 1-D dataset");
    hsize_t dims[1] = {0};
    H5Sget_simple_extent_dims(m.space, dims, nullptr);
    m.n = dims[0];
    internal::CheckDeclaredExtent(m.data, m.n, path + ": " + m.group + "/data");
    ReadNumberAttr(m.data, "conversion", &m.conversion);
    ReadNumberAttr(m.data, "offset", &m.offset);
    Id dcpl(H5Dget_create_plist(m.data), H5Pclose);
    if (H5Pget_layout(dcpl) == H5D_CHUNKED) {
      hsize_t c[1] = {1};
      H5Pget_chunk(dcpl, 1, c);
      m.chunk = static_cast<std::size_t>(c[0]);
    }
    Id st(H5Dopen2(grp, "starting_time", H5P_DEFAULT), H5Dclose);
    if (!st.valid()) throw Error(path + ": " + m.group + ": dataset starting_time missing");
    H5Dread(st, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &m.t0);
    double rate = 0;
    if (!ReadNumberAttr(st, "dt_s", &m.dt) && ReadNumberAttr(st, "rate", &rate) && rate > 0)
      m.dt = 1.0 / rate;
    if (!(m.dt > 0))
      throw Error(path + ": " + m.group +
                  "/starting_time: attribute dt_s (or rate) missing or not > 0");
    return;
  }
  throw Error(path + ": no channel \"" + channel + "\" (channels: " + names + ")");
}

Hdf5ChannelStream::~Hdf5ChannelStream() = default;
std::uint64_t Hdf5ChannelStream::size() const { return impl_->n; }
double Hdf5ChannelStream::dt_s() const { return impl_->dt; }
double Hdf5ChannelStream::t0_s() const { return impl_->t0; }
const std::string& Hdf5ChannelStream::unit() const { return impl_->unit; }
std::size_t Hdf5ChannelStream::chunk_samples() const { return impl_->chunk; }

void Hdf5ChannelStream::Read(std::uint64_t offset, std::size_t n, double* out) {
  Impl& m = *impl_;
  if (offset + n > m.n)
    throw Error(m.path + ": channel \"" + m.channel + "\": samples [" + std::to_string(offset) +
                ", " + std::to_string(offset + n) + ") beyond its " + std::to_string(m.n) +
                " samples");
  if (n == 0) return;
  hsize_t start[1] = {offset}, count[1] = {n};
  H5Sselect_hyperslab(m.space, H5S_SELECT_SET, start, nullptr, count, nullptr);
  Id mem(H5Screate_simple(1, count, nullptr), H5Sclose);
  // H5Dread converts integer ADC counts to double; conversion/offset applied below (NWB).
  if (H5Dread(m.data, H5T_NATIVE_DOUBLE, mem, m.space, H5P_DEFAULT, out) < 0)
    throw Error(m.path + ": " + m.group + "/data: read of samples [" + std::to_string(offset) +
                ", " + std::to_string(offset + n) + ") failed (corrupt or truncated file?)");
  if (m.conversion != 1.0 || m.offset != 0.0)
    for (std::size_t k = 0; k < n; ++k) out[k] = out[k] * m.conversion + m.offset;
}

}  // namespace roughvib::io
