#include "io/internal/hdf5_write.h"

#include <H5FDpublic.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

#include "common/errors.h"
#include "io/atomic_file.h"

namespace roughvib::io::internal {

namespace {

// What the file access property list hands the driver (copied by libhdf5: fapl_size).
struct DriverConfig {
  Hdf5WriteStatus* status;
};

// One open file. `pub` first: libhdf5 sees an H5FD_t*.
struct PosixFile {
  H5FD_t pub;
  int fd = -1;
  haddr_t eoa = 0, eof = 0;
  dev_t dev = 0;
  ino_t ino = 0;
  Hdf5WriteStatus* status = nullptr;
  // After the first failure, the writes libhdf5 still makes (until the writer's next Check(),
  // and the metadata flushed by the close): kept here, in order, so that a read of them (an
  // evicted metadata entry read back) returns what the library wrote and its state stays
  // consistent. Bounded by what the library writes between two checks: one dataset or chunk
  // and the metadata cache.
  std::vector<std::pair<haddr_t, std::vector<unsigned char>>> dropped;
};

PosixFile* VfdOf(H5FD_t* f) { return reinterpret_cast<PosixFile*>(f); }
const PosixFile* VfdOf(const H5FD_t* f) { return reinterpret_cast<const PosixFile*>(f); }

void VfdNoteFailure(PosixFile& f, int error, std::uint64_t offset, const char* operation) {
  if (f.status && f.status->error == 0) *f.status = Hdf5WriteStatus{error, offset, operation};
}

bool VfdFailed(const PosixFile& f) { return f.status && f.status->error != 0; }

H5FD_t* VfdOpen(const char* name, unsigned flags, hid_t fapl, haddr_t maxaddr) {
  const auto* cfg = static_cast<const DriverConfig*>(H5Pget_driver_info(fapl));
  int o = (flags & H5F_ACC_RDWR) ? O_RDWR : O_RDONLY;
  if (flags & H5F_ACC_TRUNC) o |= O_TRUNC;
  if (flags & H5F_ACC_CREAT) o |= O_CREAT;
  if (flags & H5F_ACC_EXCL) o |= O_EXCL;
  const int fd = ::open(name, o | O_CLOEXEC, 0666);
  if (fd < 0) {
    if (cfg && cfg->status) cfg->status->open_error = errno;
    return nullptr;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    return nullptr;
  }
  auto* f = new PosixFile{};
  f->fd = fd;
  f->eof = static_cast<haddr_t>(st.st_size);
  f->dev = st.st_dev;
  f->ino = st.st_ino;
  f->status = cfg ? cfg->status : nullptr;
  (void)maxaddr;
  return &f->pub;
}

herr_t VfdClose(H5FD_t* file) {
  PosixFile* f = VfdOf(file);
  if (::close(f->fd) != 0)
    VfdNoteFailure(*f, errno, 0, "close");  // (NFS reports a write's failure here)
  delete f;
  return 0;
}

int VfdCompare(const H5FD_t* a, const H5FD_t* b) {
  const PosixFile *x = VfdOf(a), *y = VfdOf(b);
  if (x->dev != y->dev) return x->dev < y->dev ? -1 : 1;
  if (x->ino != y->ino) return x->ino < y->ino ? -1 : 1;
  return 0;
}

herr_t VfdQuery(const H5FD_t*, unsigned long* flags) {
  // What libhdf5's sec2 driver declares, but for the POSIX-handle flag (the handle is ours).
  *flags = H5FD_FEAT_AGGREGATE_METADATA | H5FD_FEAT_ACCUMULATE_METADATA | H5FD_FEAT_DATA_SIEVE |
           H5FD_FEAT_AGGREGATE_SMALLDATA | H5FD_FEAT_DEFAULT_VFD_COMPATIBLE;
  return 0;
}

haddr_t VfdGetEoa(const H5FD_t* file, H5FD_mem_t) { return VfdOf(file)->eoa; }
herr_t VfdSetEoa(H5FD_t* file, H5FD_mem_t, haddr_t addr) {
  VfdOf(file)->eoa = addr;
  return 0;
}
haddr_t VfdGetEof(const H5FD_t* file, H5FD_mem_t) { return VfdOf(file)->eof; }

herr_t VfdGetHandle(H5FD_t* file, hid_t, void** handle) {
  *handle = &VfdOf(file)->fd;
  return 0;
}

herr_t VfdRead(H5FD_t* file, H5FD_mem_t, hid_t, haddr_t addr, size_t size, void* buf) {
  PosixFile& f = *VfdOf(file);
  auto* out = static_cast<unsigned char*>(buf);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t r = ::pread(f.fd, out + done, size - done, static_cast<off_t>(addr + done));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return -1;  // libhdf5 reports the read as failed
    if (r == 0) {          // past the end of the file: zeros, as the sec2 driver gives
      std::memset(out + done, 0, size - done);
      break;
    }
    done += static_cast<std::size_t>(r);
  }
  // The dropped writes over [addr, addr + size), later ones over earlier ones.
  for (const auto& [at, bytes] : f.dropped) {
    const haddr_t lo = std::max<haddr_t>(at, addr),
                  hi = std::min<haddr_t>(at + bytes.size(), addr + size);
    if (lo < hi) std::memcpy(out + (lo - addr), bytes.data() + (lo - at), hi - lo);
  }
  return 0;
}

herr_t VfdWrite(H5FD_t* file, H5FD_mem_t, hid_t, haddr_t addr, size_t size, const void* buf) {
  PosixFile& f = *VfdOf(file);
  const auto* in = static_cast<const unsigned char*>(buf);
  f.eof = std::max<haddr_t>(f.eof, addr + size);
  std::size_t done = 0;
  while (!VfdFailed(f) && done < size) {
    const ssize_t w = ::pwrite(f.fd, in + done, size - done, static_cast<off_t>(addr + done));
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0)
      VfdNoteFailure(f, w < 0 ? errno : EIO, addr + done, "write");
    else
      done += static_cast<std::size_t>(w);
  }
  if (done < size) f.dropped.emplace_back(addr, std::vector<unsigned char>(in, in + size));
  return 0;  // never a failure libhdf5 would have to recover from (see the header)
}

herr_t VfdFlush(H5FD_t*, hid_t, hbool_t) { return 0; }  // as sec2: pwrite is the write

herr_t VfdTruncate(H5FD_t* file, hid_t, hbool_t) {
  PosixFile& f = *VfdOf(file);
  if (f.eoa == f.eof) return 0;
  if (!VfdFailed(f) && ::ftruncate(f.fd, static_cast<off_t>(f.eoa)) != 0)
    VfdNoteFailure(f, errno, f.eoa, "truncate");
  f.eof = f.eoa;
  return 0;
}

const H5FD_class_t kVfdClass = {
    "roughvib-posix",
    static_cast<haddr_t>(std::numeric_limits<off_t>::max()),
    H5F_CLOSE_WEAK,
    nullptr,  // terminate
    nullptr,  // sb_size: no driver information in the superblock
    nullptr,
    nullptr,
    sizeof(DriverConfig),
    nullptr,  // fapl_get
    nullptr,  // fapl_copy: libhdf5 copies fapl_size bytes
    nullptr,  // fapl_free
    0,
    nullptr,
    nullptr,
    VfdOpen,
    VfdClose,
    VfdCompare,
    VfdQuery,
    nullptr,  // get_type_map: fl_map
    nullptr,  // alloc: the library allocates from the end of the address space
    nullptr,  // free
    VfdGetEoa,
    VfdSetEoa,
    VfdGetEof,
    VfdGetHandle,
    VfdRead,
    VfdWrite,
    VfdFlush,
    VfdTruncate,
    nullptr,  // lock: a temporary of our own is written, no one else opens it
    nullptr,
    H5FD_FLMAP_DICHOTOMY};

hid_t VfdDriver() {
  static const hid_t id = H5FDregister(&kVfdClass);
  return id;
}

}  // namespace

Hdf5WriteFile::Hdf5WriteFile(const std::string& path, Mode mode)
    : path_(path), status_(std::make_unique<Hdf5WriteStatus>()) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  const DriverConfig cfg{status_.get()};
  const bool ok = fapl >= 0 && VfdDriver() >= 0 && H5Pset_driver(fapl, VfdDriver(), &cfg) >= 0 &&
                  H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG) >= 0;
  if (ok)
    id_ = mode == Mode::kCreate ? H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl)
                                : H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl);
  if (fapl >= 0) H5Pclose(fapl);
  if (id_ < 0) {
    const std::string why =
        status_->open_error ? ": " + WriteFailureCause(status_->open_error) : "";
    throw Error(path +
                (mode == Mode::kCreate ? ": cannot create HDF5 file"
                                       : ": cannot open HDF5 file for writing") +
                why);
  }
}

Hdf5WriteFile::~Hdf5WriteFile() { Release(); }

Hdf5WriteFile::Hdf5WriteFile(Hdf5WriteFile&& o) noexcept
    : path_(std::move(o.path_)), id_(std::exchange(o.id_, -1)), status_(std::move(o.status_)) {}

Hdf5WriteFile& Hdf5WriteFile::operator=(Hdf5WriteFile&& o) noexcept {
  if (this != &o) {
    Release();
    path_ = std::move(o.path_);
    id_ = std::exchange(o.id_, -1);
    status_ = std::move(o.status_);
  }
  return *this;
}

void Hdf5WriteFile::Release() noexcept {
  if (id_ >= 0) H5Fclose(id_);  // cannot fail on a write: the driver never reports one
  id_ = -1;
}

void Hdf5WriteFile::Check() const {
  if (!status_ || status_->error == 0) return;
  const std::string op = status_->operation;
  const std::string where =
      op == "write"      ? " (a write at byte offset " + std::to_string(status_->offset) + ")"
      : op == "truncate" ? " (extending it to " + std::to_string(status_->offset) + " bytes)"
                         : " (at " + op + ")";
  throw Error(path_ + ": cannot write: " + WriteFailureCause(status_->error) + where);
}

void Hdf5WriteFile::Close() {
  if (id_ >= 0) {
    const herr_t e = H5Fclose(id_);
    id_ = -1;
    Check();
    if (e < 0) throw Error(path_ + ": cannot close HDF5 file");
  }
  Check();
}

}  // namespace roughvib::io::internal
