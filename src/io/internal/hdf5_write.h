// The one way roughvib opens an HDF5 file for writing (the record writer, hdf5_record.cpp, and
// the result-file tree, hdf5_tree.cpp, which results.h5, spectra, runs and sweeps use).
//
// Why: libhdf5 1.10 cannot survive a failed write. A full disk or a file-size limit makes
// H5Fclose fail, and a failed H5Fclose leaves a freed file in libhdf5's table of identifiers,
// which H5_term_library closes again at exit: SIGSEGV after roughvib's error message (issue 34).
// So libhdf5 never sees a failed write: the file goes through a POSIX file driver of our own
// (H5FD "roughvib-posix": pread/pwrite on one descriptor, what libhdf5's sec2 driver does) that
// records the first failed write, truncate or close (its errno and byte offset) and reports
// success to the library, dropping that write and every later one. The library's state stays
// consistent and every close succeeds; Check() and Close() turn the recorded failure into a
// roughvib::Error naming the file and the cause, and the caller's atomic write removes the
// (now meaningless) temporary. Files written this way are plain HDF5 (the driver stores no
// driver information in the superblock), read by any HDF5 reader.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <memory>
#include <string>

namespace roughvib::io::internal {

// The first failed operation of a file being written; error 0: none.
struct Hdf5WriteStatus {
  int error = 0;             // errno of the failed write / truncate / close
  std::uint64_t offset = 0;  // byte offset of the failed write (the size asked of a truncate)
  const char* operation = "";
  int open_error = 0;  // errno of the last failed open (libhdf5 tries several: not a failure)
};

// An HDF5 file open for writing through the driver above; closes on destruction (libhdf5 then
// cannot fail, so the destructor needs no error path). Objects opened in it must be closed
// before Close() (their own RAII owners, Hdf5Id, destroyed first); a file-close degree of
// "strong" closes any left open, so nothing is written after Close() returns.
class Hdf5WriteFile {
 public:
  enum class Mode { kCreate, kAppend };  // create/truncate, or open an existing file read-write
  Hdf5WriteFile() = default;
  // Throws roughvib::Error naming `path` (and the cause) when it cannot be created or opened.
  Hdf5WriteFile(const std::string& path, Mode mode);
  ~Hdf5WriteFile();
  Hdf5WriteFile(Hdf5WriteFile&&) noexcept;
  Hdf5WriteFile& operator=(Hdf5WriteFile&&) noexcept;
  Hdf5WriteFile(const Hdf5WriteFile&) = delete;
  Hdf5WriteFile& operator=(const Hdf5WriteFile&) = delete;

  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }
  // Throws roughvib::Error "PATH: cannot write: CAUSE (at byte offset N)" once a write failed.
  // Writers call it after each large write, so a full disk ends a long write early.
  void Check() const;
  // Flushes and closes the file, then Check(). Idempotent.
  void Close();

 private:
  void Release() noexcept;  // H5Fclose without the check
  std::string path_;
  hid_t id_ = -1;
  std::unique_ptr<Hdf5WriteStatus> status_;
};

}  // namespace roughvib::io::internal
