#include "io/internal/hdf5_util.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>
#include <vector>

#include "common/errors.h"
#include "common/format.h"
#include "io/internal/text.h"

namespace roughvib::io::internal {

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
    const herr_t e =
        is_attr ? H5Aread(obj, mem, &p) : H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p);
    if (e < 0) return std::nullopt;
    std::string s =
        SanitizeUtf8(p ? p : "");  // a damaged or foreign file's bytes reach JSON outputs
    if (p) H5free_memory(p);
    return s;
  }
  // A fixed-length string of n bytes (NULLPAD or SPACEPAD, as h5py and MATLAB write them, may
  // fill all n): read into n + 1 bytes, null-terminated, or its last character is lost.
  const std::size_t n = H5Tget_size(type);
  std::string s(n + 1, '\0');
  Hdf5Id mem(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mem, n + 1);
  const herr_t e = is_attr ? H5Aread(obj, mem, s.data())
                           : H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data());
  if (e < 0) return std::nullopt;
  s.resize(std::strlen(s.c_str()));
  return SanitizeUtf8(s);
}

std::optional<std::string> AttrString(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return std::nullopt;
  Hdf5Id a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) return std::nullopt;
  return ReadString(a, true);
}

namespace {

// [offset, offset + size) of every allocated piece of raw data of a dataset whose type holds
// no variable-length part (those hold references, which must not be excused).
std::vector<std::pair<std::uint64_t, std::uint64_t>> FixedSizeRawData(hid_t file) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> out;
  H5Ovisit2(
      file, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t obj, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        if (info->type != H5O_TYPE_DATASET) return 0;
        auto& v = *static_cast<std::vector<std::pair<std::uint64_t, std::uint64_t>>*>(data);
        Hdf5Id d(H5Dopen2(obj, name, H5P_DEFAULT), H5Dclose);
        if (!d.valid()) return 0;
        Hdf5Id type(H5Dget_type(d), H5Tclose);
        if (!type.valid() || H5Tdetect_class(type, H5T_VLEN) != 0 || H5Tis_variable_str(type) != 0)
          return 0;
        Hdf5Id dcpl(H5Dget_create_plist(d), H5Pclose);
        const H5D_layout_t layout = dcpl.valid() ? H5Pget_layout(dcpl) : H5D_LAYOUT_ERROR;
        if (layout == H5D_CONTIGUOUS) {
          const haddr_t at = H5Dget_offset(d);
          if (at != HADDR_UNDEF) v.emplace_back(at, H5Dget_storage_size(d));
        } else if (layout == H5D_CHUNKED) {
          hsize_t n = 0;
          if (H5Dget_num_chunks(d, H5S_ALL, &n) < 0) return 0;
          for (hsize_t k = 0; k < n; ++k) {
            hsize_t offset[H5S_MAX_RANK];
            unsigned mask = 0;
            haddr_t at = HADDR_UNDEF;
            hsize_t size = 0;
            if (H5Dget_chunk_info(d, H5S_ALL, k, offset, &mask, &at, &size) >= 0 &&
                at != HADDR_UNDEF)
              v.emplace_back(at, size);
          }
        }
        return 0;
      },
      &out, H5O_INFO_BASIC);
  return out;
}

void SettleSuspects(const std::vector<Hdf5HeapSuspect>& suspects, const std::string& path) {
  if (suspects.empty()) return;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Hdf5Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) throw Error(suspects.front().message);
  const auto raw = FixedSizeRawData(file);
  for (const auto& s : suspects) {
    bool in_data = false;
    for (const auto& [at, size] : raw)
      in_data = in_data || (s.offset >= at && s.offset - at < size);
    if (!in_data) throw Error(s.message);
  }
}

// The probe beside the running executable (build/bin/, or wherever roughvib is installed).
std::string DefaultProbe() {
  if (const char* env = std::getenv("ROUGHVIB_HDF5_PROBE"); env && *env) return env;
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const auto probe = self.parent_path() / "roughvib-hdf5-probe";
  return std::filesystem::exists(probe, ec) ? probe.string() : "";
}

// The probe once per file while it is unchanged.
void ProbeOnce(const std::string& path) {
  static SoundFiles sound;
  struct stat st {};
  const bool known = ::stat(path.c_str(), &st) == 0;
  if (known && sound.Contains(st)) return;
  ProbeHdf5Structure(path);
  if (known) sound.Add(st);
}

}  // namespace

void ProbeHdf5Structure(const std::string& path, std::string probe, double timeout_s) {
  if (probe.empty()) probe = DefaultProbe();
  if (probe.empty()) return;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  std::vector<char*> argv = {probe.data(), const_cast<char*>(path.c_str()), nullptr};
  pid_t pid = -1;
  const int rc = ::posix_spawn(&pid, probe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return;  // no probe to run: the library reads the file unprobed, as before
  // Poll for its end: 0.1 ms at first, growing to 1 ms (a sound record takes 3-8 ms; a longer
  // step would add its own length to every file read).
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0;
  for (std::chrono::microseconds wait{100};;
       wait = std::min(wait * 2, std::chrono::microseconds{1000})) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) return;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_s) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      throw Error(path + ": the HDF5 library did not finish reading this file's structure within " +
                  FormatNumber(timeout_s, 3) +
                  " s (a loop in damaged metadata): the file is damaged; nothing was read from it");
    }
    std::this_thread::sleep_for(wait);
  }
  if (WIFEXITED(status) && (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 3)) return;
  const std::string how =
      WIFSIGNALED(status)
          ? "crashed (signal " + std::to_string(WTERMSIG(status)) + ")"
          : "failed (probe exit status " + std::to_string(WEXITSTATUS(status)) + ")";
  throw Error(path + ": the HDF5 library " + how +
              " reading this file's structure: the file is damaged; nothing was read from it");
}

void CheckHdf5BeforeReading(const std::string& path) {
  const auto suspects = ScanHdf5GlobalHeaps(path);
  ProbeOnce(path);
  SettleSuspects(suspects, path);
}

void CheckHdf5BeforeReading(const unsigned char* data, std::size_t size, const std::string& path) {
  const auto suspects = ScanHdf5GlobalHeaps(data, size, path);
  ProbeOnce(path);
  SettleSuspects(suspects, path);
}

void CheckDeclaredExtent(hid_t dataset, std::uint64_t n, const std::string& where) {
  if (n == 0) return;
  Hdf5Id type(H5Dget_type(dataset), H5Tclose);
  const std::uint64_t element = type.valid() ? std::max<std::size_t>(1, H5Tget_size(type)) : 1;
  const std::uint64_t stored = H5Dget_storage_size(dataset);
  // Overflow-safe form of n * element > 1032 * stored + 1 MiB.
  constexpr std::uint64_t kRatio = 1032, kSlack = 1 << 20;
  const std::uint64_t room =
      stored > (UINT64_MAX - kSlack) / kRatio ? UINT64_MAX : kRatio * stored + kSlack;
  if (n > room / element)
    throw Error(where + ": the dataset declares " + std::to_string(n) + " elements of " +
                std::to_string(element) + " bytes but the file stores " + std::to_string(stored) +
                " bytes for it (damaged dataspace; deflate packs at most 1032:1)");
}

std::vector<std::string> Members(hid_t group) {
  std::vector<std::string> names;
  H5Literate(
      group, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->push_back(name);
        return 0;
      },
      &names);
  return names;
}

}  // namespace roughvib::io::internal
