#include "io/internal/hdf5_util.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <set>
#include <tuple>
#include <vector>

#include "common/errors.h"

namespace roughvib::io::internal {

namespace {

std::uint64_t LittleEndian(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// Bytes of a file or of memory, read at offsets: the check never holds a whole file (a record's
// pages would count in the import's peak RSS: cli.spectrum.h5_streamed_bounded_memory).
struct Bytes {
  const unsigned char* mem = nullptr;  // memory, or
  int fd = -1;                         // a file read with pread
  std::size_t n = 0;
  // Reads [off, off + len) into out (len <= n - off); false on a read error.
  bool Read(std::size_t off, std::size_t len, unsigned char* out) const {
    if (mem) {
      std::memcpy(out, mem + off, len);
      return true;
    }
    while (len > 0) {
      const ssize_t got = ::pread(fd, out, len, static_cast<off_t>(off));
      if (got <= 0) return false;
      out += got;
      off += static_cast<std::size_t>(got);
      len -= static_cast<std::size_t>(got);
    }
    return true;
  }
};

// "Size of Lengths" from the superblock (at 0, 512, 1024, ... : spec II.A); 8 when not found.
int LengthSize(const Bytes& b) {
  static const unsigned char kSig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  unsigned char h[16];
  for (std::size_t at = 0; at + 16 <= b.n; at = at == 0 ? 512 : 2 * at) {
    if (!b.Read(at, 16, h) || std::memcmp(h, kSig, 8) != 0) continue;
    const int len = h[8] >= 2 ? h[10] : h[14];
    return (len == 2 || len == 4 || len == 8) ? len : 8;
  }
  return 8;
}

void CheckGlobalHeaps(const Bytes& b, const std::string& name) {
  const int L = LengthSize(b);
  static const unsigned char kGcol[8] = {'G', 'C', 'O', 'L', 1, 0, 0, 0};  // signature, version 1, reserved
  auto fail = [&](std::size_t at, const std::string& what) {
    throw Error(name + ": damaged HDF5 file: global heap collection at byte " + std::to_string(at) + ": " + what +
                " (the file is truncated or corrupt; it was not read)");
  };
  // One collection at byte `at`: inside the file, and each object inside it.
  auto collection = [&](std::size_t at) {
    unsigned char h[16];
    if (at + 8 + L > b.n || !b.Read(at, 8 + L, h))
      fail(at, "header runs past the end of the file (" + std::to_string(b.n) + " bytes)");
    const std::uint64_t size = LittleEndian(h + 8, L);
    if (size < 8 + static_cast<std::uint64_t>(L) || size > b.n - at)
      fail(at, "collection size " + std::to_string(size) + " runs past the end of the file (" + std::to_string(b.n) +
                   " bytes)");
    // Objects: index (2), reference count (2), reserved (4), size (L), data padded to 8 bytes;
    // index 0 is the free space that ends the collection.
    const std::size_t end = at + static_cast<std::size_t>(size);
    std::size_t off = at + 8 + L;
    while (off + 8 + L <= end) {
      if (!b.Read(off, 8 + L, h)) fail(off, "unreadable object header");
      const std::uint64_t index = LittleEndian(h, 2), osize = LittleEndian(h + 8, L);
      if (index == 0) break;
      const std::size_t room = end - off - 8 - L;
      if (osize > room)
        fail(off, "object " + std::to_string(index) + ": size " + std::to_string(osize) + " exceeds the " +
                      std::to_string(room) + " bytes left in its collection");
      off += 8 + L + ((static_cast<std::size_t>(osize) + 7) / 8) * 8;
    }
  };
  // Find the signatures a piece at a time (pieces overlap by 7 bytes so none is cut).
  constexpr std::size_t kPiece = 1 << 20;
  std::vector<unsigned char> piece(b.mem ? 0 : kPiece);
  for (std::size_t start = 0; start < b.n;) {
    const std::size_t len = std::min(kPiece, b.n - start);
    const unsigned char* p = b.mem ? b.mem + start : piece.data();
    if (!b.mem && !b.Read(start, len, piece.data())) return;  // the library's read reports it
    for (const unsigned char* q = p; const void* hit = memmem(q, static_cast<std::size_t>(p + len - q), kGcol, 8);) {
      const auto* g = static_cast<const unsigned char*>(hit);
      collection(start + static_cast<std::size_t>(g - p));
      q = g + 1;
    }
    if (start + len >= b.n) break;
    start += len - 7;
  }
}

}  // namespace

void CheckHdf5GlobalHeaps(const unsigned char* d, std::size_t n, const std::string& name) {
  Bytes b;
  b.mem = d;
  b.n = n;
  CheckGlobalHeaps(b, name);
}

void CheckHdf5GlobalHeaps(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // the library's open reports it
  struct Close {
    int fd;
    ~Close() { ::close(fd); }
  } close_fd{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size == 0) return;
  // A file found sound once is not read again while it is unchanged: a streamed record is
  // opened twice (its channel names, then the stream), and the scan reads all of it.
  using Key = std::tuple<dev_t, ino_t, off_t, std::int64_t, std::int64_t>;
  const Key key{st.st_dev, st.st_ino, st.st_size, st.st_mtim.tv_sec, st.st_mtim.tv_nsec};
  static std::mutex mutex;
  static std::set<Key> sound;
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (sound.count(key)) return;
  }
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
  Bytes b;
  b.fd = fd;
  b.n = static_cast<std::size_t>(st.st_size);
  CheckGlobalHeaps(b, path);
  std::lock_guard<std::mutex> lock(mutex);
  if (sound.size() >= 4096) sound.clear();  // bounded: a campaign of thousands of records
  sound.insert(key);
}

Hdf5Id Utf8StringType() {
  Hdf5Id t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

std::optional<std::string> ReadString(hid_t obj, bool is_attr) {
  Hdf5Id type(is_attr ? H5Aget_type(obj) : H5Dget_type(obj), H5Tclose);
  if (!type.valid() || H5Tget_class(type) != H5T_STRING) return std::nullopt;
  if (H5Tis_variable_str(type) > 0) {
    Hdf5Id mem = Utf8StringType();
    char* p = nullptr;
    const herr_t e = is_attr ? H5Aread(obj, mem, &p) : H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p);
    if (e < 0) return std::nullopt;
    std::string s = p ? p : "";
    if (p) H5free_memory(p);
    return s;
  }
  const std::size_t n = H5Tget_size(type);
  std::string s(n, '\0');
  Hdf5Id mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem, n);
  const herr_t e = is_attr ? H5Aread(obj, mem, s.data()) : H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data());
  if (e < 0) return std::nullopt;
  s.resize(std::strlen(s.c_str()));
  return s;
}

std::optional<std::string> AttrString(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return std::nullopt;
  Hdf5Id a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) return std::nullopt;
  return ReadString(a, true);
}

std::vector<std::string> Members(hid_t group) {
  std::vector<std::string> names;
  H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr,
             [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
               static_cast<std::vector<std::string>*>(data)->push_back(name);
               return 0;
             },
             &names);
  return names;
}

}  // namespace roughvib::io::internal
