// roughvib-hdf5-probe FILE: reads the whole structure of an HDF5 file through libhdf5 in a
// process of its own, so that the library's crash or endless loop on damaged metadata ends here
// and not in roughvib (internal::ProbeHdf5Structure in hdf5_util.h spawns it; issue 17). Every
// object header is visited, and of each object every attribute (type, dataspace and value) and,
// for datasets, the type, dataspace, creation properties and filter pipeline. Raw data is not
// read. Exit status: 0 read through; 3 the library reported an error (roughvib's own reading
// then names what is wrong); 2 usage. Links only libhdf5.
#include <hdf5.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>

#include <cstdint>
#include <vector>

namespace {

constexpr hsize_t kMaxAttributeBytes = hsize_t{64} << 20;  // larger values are not read (none is)

struct State {
  bool error = false;
};

herr_t ReadAttribute(hid_t loc, const char* name, const H5A_info_t*, void* data) {
  auto& st = *static_cast<State*>(data);
  const hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) return st.error = true, 0;
  const hid_t type = H5Aget_type(a), space = H5Aget_space(a);
  const hssize_t n = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
  const std::size_t size = type >= 0 ? H5Tget_size(type) : 0;
  if (type < 0 || space < 0 || n < 0 || size == 0) {
    st.error = true;
  } else if (static_cast<hsize_t>(n) * size <= kMaxAttributeBytes) {
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(n) * size + 1);
    if (H5Aread(a, type, buf.data()) < 0)
      st.error = true;
    else if (H5Tdetect_class(type, H5T_VLEN) > 0 || H5Tis_variable_str(type) > 0)
      H5Dvlen_reclaim(type, space, H5P_DEFAULT, buf.data());
  }
  if (space >= 0) H5Sclose(space);
  if (type >= 0) H5Tclose(type);
  H5Aclose(a);
  return 0;
}

herr_t VisitObject(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  auto& st = *static_cast<State*>(data);
  const hid_t o = H5Oopen(root, name, H5P_DEFAULT);
  if (o < 0) return st.error = true, 0;
  hsize_t at = 0;
  if (H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_NATIVE, &at, ReadAttribute, &st) < 0) st.error = true;
  if (info->type == H5O_TYPE_DATASET) {
    const hid_t type = H5Dget_type(o), space = H5Dget_space(o), dcpl = H5Dget_create_plist(o);
    if (type < 0 || space < 0 || dcpl < 0 || H5Sget_simple_extent_npoints(space) < 0)
      st.error = true;
    if (dcpl >= 0) {
      const int filters = H5Pget_nfilters(dcpl);
      for (int k = 0; k < filters; ++k) {
        unsigned flags = 0, config = 0;
        std::size_t nvalues = 8;
        unsigned values[8];
        char fname[64];
        if (H5Pget_filter2(dcpl, static_cast<unsigned>(k), &flags, &nvalues, values, sizeof fname,
                           fname, &config) < 0)
          st.error = true;
      }
      if (H5Pget_layout(dcpl) == H5D_CHUNKED) {
        hsize_t chunk[H5S_MAX_RANK];
        if (H5Pget_chunk(dcpl, H5S_MAX_RANK, chunk) < 0) st.error = true;
      }
      H5Pclose(dcpl);
    }
    if (space >= 0) H5Sclose(space);
    if (type >= 0) H5Tclose(type);
  }
  H5Oclose(o);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  // Never outlive roughvib (killed by a time limit, a user's ^C or SIGKILL, it cannot kill us):
  // the kernel sends SIGKILL when the parent ends; if it ended before this line, stop now. And
  // a CPU limit of 60 s as a backstop (the caller waits 5 s).
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() == 1) return 2;
  const rlimit cpu{60, 60};
  ::setrlimit(RLIMIT_CPU, &cpu);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(argv[1], H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return 3;
  State st;
  if (H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_NATIVE, VisitObject, &st, H5O_INFO_ALL) < 0)
    st.error = true;
  H5Fclose(f);
  return st.error ? 3 : 0;
}
