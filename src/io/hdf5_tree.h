// A small HDF5 writer for result files (simulation runs, spectra, sweeps): groups, attributes
// with units, 1-D/2-D numeric datasets and string lists, addressed by absolute path. Layouts that
// use it are documented in data_schema/ (run.md, spectrum.md, sweep.md). No HDF5 header leaks out.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace roughvib::io {

class Hdf5Tree {
 public:
  enum class Mode { kCreate, kAppend };  // truncate/create, or add to an existing file
  // Throws roughvib::Error naming `path` if the file cannot be created or opened.
  Hdf5Tree(const std::string& path, Mode mode = Mode::kCreate);
  ~Hdf5Tree();
  Hdf5Tree(const Hdf5Tree&) = delete;
  Hdf5Tree& operator=(const Hdf5Tree&) = delete;

  // Creates group `path` (absolute, e.g. "/simulation/impacts"); parents must exist.
  void Group(const std::string& path);
  // Attributes on an existing group or dataset.
  void Attr(const std::string& object, const std::string& name, const std::string& value);
  void Attr(const std::string& object, const std::string& name, const char* value);
  void Attr(const std::string& object, const std::string& name, double value);
  void AttrInt(const std::string& object, const std::string& name, std::int64_t value);
  // Datasets. `units` (if not empty) goes into @units (NeXus). `dims` empty = 1-D of data.size();
  // else the row-major shape, whose product must equal data.size(). Datasets above 4096 elements
  // are chunked, shuffled and deflated (level 1).
  void Doubles(const std::string& path, const std::vector<double>& data,
               const std::string& units = "", const std::vector<std::uint64_t>& dims = {});
  void Ints(const std::string& path, const std::vector<std::int64_t>& data,
            const std::string& units = "", const std::vector<std::uint64_t>& dims = {});
  void Strings(const std::string& path, const std::vector<std::string>& data);
  void ScalarDouble(const std::string& path, double v, const std::string& units = "");
  void ScalarInt(const std::string& path, std::int64_t v, const std::string& units = "");
  void ScalarString(const std::string& path, const std::string& v);
  // Flushes and closes; also done by the destructor (which cannot report errors).
  void Close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reads samples [offset, offset + n) of a record channel's 1-D `data` dataset by hyperslab,
// applying NWB conversion/offset: lets analyses stream records larger than memory. (Decoding raw
// chunks on worker threads, as the writer encodes them, was tried: no faster on 2 shared cores.)
class Hdf5ChannelStream {
 public:
  // Opens /channels/* whose @name is `channel` in record `path`. Throws roughvib::Error naming
  // the file and the channels present when absent.
  Hdf5ChannelStream(const std::string& path, const std::string& channel);
  ~Hdf5ChannelStream();
  Hdf5ChannelStream(const Hdf5ChannelStream&) = delete;
  Hdf5ChannelStream& operator=(const Hdf5ChannelStream&) = delete;
  std::uint64_t size() const;  // samples in the channel
  double dt_s() const;
  double t0_s() const;
  const std::string& unit() const;
  std::size_t chunk_samples() const;  // the dataset's chunk length (1 if contiguous)
  // Reads n samples starting at `offset` into out[0..n). Throws naming file, channel and range.
  void Read(std::uint64_t offset, std::size_t n, double* out);

  // Names of the channels of record `path` (in file order), without reading any sample.
  static std::vector<std::string> ChannelNames(const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roughvib::io
