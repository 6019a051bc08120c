#include "io/internal/hdf5_precheck.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <tuple>
#include <utility>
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

// "Size of Offsets" and "Size of Lengths" from the superblock (at 0, 512, 1024, ... : spec
// II.A); 8 and 8 when not found.
struct Sizes {
  int offsets = 8, lengths = 8;
};
Sizes SuperblockSizes(const Bytes& b) {
  static const unsigned char kSig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  auto valid = [](int v) { return v == 2 || v == 4 || v == 8; };
  unsigned char h[16];
  for (std::size_t at = 0; at + 16 <= b.n; at = at == 0 ? 512 : 2 * at) {
    if (!b.Read(at, 16, h) || std::memcmp(h, kSig, 8) != 0) continue;
    const int off = h[8] >= 2 ? h[9] : h[13], len = h[8] >= 2 ? h[10] : h[14];
    return Sizes{valid(off) ? off : 8, valid(len) ? len : 8};
  }
  return Sizes{};
}

// Calls found(k, offset) for every occurrence of patterns[k] (each m <= 16 bytes) in the file,
// reading it once, a piece at a time (pieces overlap so that no occurrence is cut).
template <typename Found>
void FindAll(const Bytes& b, const std::vector<std::vector<unsigned char>>& patterns, std::size_t m,
             Found&& found) {
  constexpr std::size_t kPiece = 1 << 20;
  std::vector<unsigned char> piece(b.mem ? 0 : kPiece);
  for (std::size_t start = 0; start < b.n;) {
    const std::size_t len = std::min(kPiece, b.n - start);
    const unsigned char* p = b.mem ? b.mem + start : piece.data();
    if (!b.mem && !b.Read(start, len, piece.data())) return;  // the library's read reports it
    for (std::size_t k = 0; k < patterns.size(); ++k) {
      for (const unsigned char* q = p;
           const void* hit =
               memmem(q, static_cast<std::size_t>(p + len - q), patterns[k].data(), m);) {
        const auto* g = static_cast<const unsigned char*>(hit);
        found(k, start + static_cast<std::size_t>(g - p));
        q = g + 1;
      }
    }
    if (start + len >= b.n) break;
    start += len - (m - 1);
  }
}

void CheckGlobalHeaps(const Bytes& b, const std::string& name,
                      std::vector<Hdf5HeapSuspect>* suspects) {
  const Sizes sizes = SuperblockSizes(b);
  const int L = sizes.lengths, O = sizes.offsets;
  static const unsigned char kGcol[8] = {'G', 'C', 'O', 'L',
                                         1,   0,   0,   0};  // signature, version 1, reserved
  // kind: "collection" or "reference".
  auto fail = [&](std::size_t at, const char* kind, const std::string& what) {
    throw Error(name + ": damaged HDF5 file: global heap " + kind + " at byte " +
                std::to_string(at) + ": " + what +
                " (the file is truncated or corrupt; it was not read)");
  };
  // The live objects of each collection: index -> size in bytes.
  std::vector<std::pair<std::size_t, std::map<std::uint32_t, std::uint64_t>>> collections;
  // One collection at byte `at`: inside the file, and each object inside it.
  auto collection = [&](std::size_t at) {
    unsigned char h[16];
    if (at + 8 + L > b.n || !b.Read(at, 8 + L, h))
      fail(at, "collection",
           "header runs past the end of the file (" + std::to_string(b.n) + " bytes)");
    const std::uint64_t size = LittleEndian(h + 8, L);
    if (size < 8 + static_cast<std::uint64_t>(L) || size > b.n - at)
      fail(at, "collection",
           "size " + std::to_string(size) + " runs past the end of the file (" +
               std::to_string(b.n) + " bytes)");
    // Objects: index (2), reference count (2), reserved (4), size (L), data padded to 8 bytes;
    // index 0 is the free space that ends the collection.
    std::map<std::uint32_t, std::uint64_t> objects;
    const std::size_t end = at + static_cast<std::size_t>(size);
    std::size_t off = at + 8 + L;
    while (off + 8 + L <= end) {
      if (!b.Read(off, 8 + L, h)) fail(off, "collection", "unreadable object header");
      const std::uint64_t index = LittleEndian(h, 2), osize = LittleEndian(h + 8, L);
      if (index == 0) break;
      const std::size_t room = end - off - 8 - L;
      if (osize > room)
        fail(off, "collection",
             "object " + std::to_string(index) + ": size " + std::to_string(osize) +
                 " exceeds the " + std::to_string(room) + " bytes left in its collection");
      objects[static_cast<std::uint32_t>(index)] = osize;
      off += 8 + L + ((static_cast<std::size_t>(osize) + 7) / 8) * 8;
    }
    collections.emplace_back(at, std::move(objects));
  };
  FindAll(b, {std::vector<unsigned char>(kGcol, kGcol + 8)}, 8,
          [&](std::size_t, std::size_t at) { collection(at); });

  // References into each collection: a variable-length datum on disk is its length in elements
  // (4 bytes), the collection's address (O bytes) and the object's index (4 bytes) (spec III.E,
  // IV.A.2.k). libhdf5 1.10 indexes its object table with that index unchecked (H5HG_read), so
  // one naming an object the collection does not hold is a SIGSEGV (issue 17: mutant 28 of
  // rec-10-lifted.h5, index 11 turned into 27147; index 0, the free space, reads harmlessly).
  // The file is searched for each collection's address; an occurrence whose 4 bytes before it
  // are a length some object has (elements of 1, 2, 4 or 8 bytes) and whose index names no
  // object is a suspect. Without the length test an object header's small fields followed by
  // zero padding pass for references (results.h5: 17 such occurrences); with it, integer data
  // near zero still can (an int16 record: "2048, 0, 0, 0" after a small sample), so suspects are
  // returned, not thrown: hdf5_util.h's check clears those inside datasets' raw data.
  std::vector<std::set<std::uint64_t>> lengths(collections.size());
  std::vector<std::vector<unsigned char>> patterns(collections.size());
  for (std::size_t c = 0; c < collections.size(); ++c) {
    for (const auto& [index, osize] : collections[c].second) lengths[c].insert(osize);
    for (int i = 0; i < O; ++i)
      patterns[c].push_back(static_cast<unsigned char>((collections[c].first >> (8 * i)) & 0xff));
  }
  if (collections.empty()) return;
  FindAll(b, patterns, static_cast<std::size_t>(O), [&](std::size_t c, std::size_t at) {
    const auto& [address, objects] = collections[c];
    unsigned char r[16];
    if (at < 4 || at + O + 4 > b.n || !b.Read(at - 4, 4 + O + 4, r)) return;
    const std::uint64_t length = LittleEndian(r, 4);
    const auto index = static_cast<std::uint32_t>(LittleEndian(r + 4 + O, 4));
    bool is_length = false;  // some object holds `length` elements of 1, 2, 4 or 8 bytes
    for (const std::uint64_t k : {1, 2, 4, 8})
      is_length = is_length || lengths[c].count(length * k) > 0;
    if (length == 0 || index == 0 || !is_length || objects.count(index)) return;
    if (suspects->size() < 64)
      suspects->push_back(
          {at - 4, name + ": damaged HDF5 file: global heap reference at byte " +
                       std::to_string(at - 4) + ": object " + std::to_string(index) +
                       " of the collection at byte " + std::to_string(address) +
                       ", which holds no such object (the file is corrupt; it was not read)"});
  });
}

}  // namespace

std::vector<Hdf5HeapSuspect> ScanHdf5GlobalHeaps(const unsigned char* d, std::size_t n,
                                                 const std::string& name) {
  Bytes b;
  b.mem = d;
  b.n = n;
  std::vector<Hdf5HeapSuspect> suspects;
  CheckGlobalHeaps(b, name, &suspects);
  return suspects;
}

std::vector<Hdf5HeapSuspect> ScanHdf5GlobalHeaps(const std::string& path) {
  std::vector<Hdf5HeapSuspect> suspects;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return suspects;  // the library's open reports it
  struct Close {
    int fd;
    ~Close() { ::close(fd); }
  } close_fd{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size == 0) return suspects;
  // A file found sound once is not read again while it is unchanged (the scan reads all of it).
  static SoundFiles sound;
  if (sound.Contains(st)) return suspects;
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
  Bytes b;
  b.fd = fd;
  b.n = static_cast<std::size_t>(st.st_size);
  CheckGlobalHeaps(b, path, &suspects);
  if (!suspects.empty()) return suspects;  // looked at again each time: rare
  sound.Add(st);
  return suspects;
}

SoundFiles::Key SoundFiles::KeyOf(const struct stat& st) {
  return {st.st_dev, st.st_ino, st.st_size, st.st_mtim.tv_sec, st.st_mtim.tv_nsec};
}

bool SoundFiles::Contains(const struct stat& st) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sound_.count(KeyOf(st)) > 0;
}

void SoundFiles::Add(const struct stat& st) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (sound_.size() >= 4096) sound_.clear();  // bounded: a campaign of thousands of records
  sound_.insert(KeyOf(st));
}

}  // namespace roughvib::io::internal
