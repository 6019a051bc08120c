#pragma once
// Byte-level structure checks of HDF5 files made before libhdf5 reads them (issue 17): the
// library trusts sizes and indices in a file and can die on a damaged one. No libhdf5 here.

#include <sys/stat.h>

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace roughvib::io::internal {

// Files a check found sound, remembered while unchanged (device, inode, size and mtime of the
// stat given), so that a file opened twice (a streamed record: its channel names, then the
// stream) is checked once. Thread-safe; bounded (forgets all at 4,096 files).
class SoundFiles {
 public:
  bool Contains(const struct stat& st) const;
  void Add(const struct stat& st);

 private:
  using Key = std::tuple<dev_t, ino_t, off_t, std::int64_t, std::int64_t>;
  static Key KeyOf(const struct stat& st);
  mutable std::mutex mutex_;
  std::set<Key> sound_;
};

// A place that looks like a damaged global heap reference (hdf5_precheck.cpp says why it may
// be data instead): its byte offset and the error to give if it is one.
struct Hdf5HeapSuspect {
  std::uint64_t offset = 0;
  std::string message;
};

// Structural pre-check of the HDF5 file at `path` before the library reads it: every global
// heap collection (the "GCOL" blocks that hold variable-length strings, HDF5 file format spec
// III.E) lies inside the file and each object in it inside its collection. libhdf5 1.10 trusts
// these sizes and dies with SIGSEGV on a damaged one (issue 17's repro
// hdf5-record-gcol-segv.h5: one object size's upper bytes set to 0xff): throws roughvib::Error
// naming the file, the byte offset, the field and its value. Returns the places that look like
// references to an object no collection holds (H5HG_read indexes its table unchecked); the
// caller decides with the library whether they are (internal::CheckHdf5BeforeReading in
// hdf5_util.h). Reads the file a megabyte at a time (pread), twice, so it never holds the
// file; a file found sound is not read again while unchanged (device, inode, size, mtime).
std::vector<Hdf5HeapSuspect> ScanHdf5GlobalHeaps(const std::string& path);
// The same on bytes already in memory (MAT v7.3 files; `name` is used in messages).
std::vector<Hdf5HeapSuspect> ScanHdf5GlobalHeaps(const unsigned char* data, std::size_t size,
                                                 const std::string& name);

}  // namespace roughvib::io::internal
