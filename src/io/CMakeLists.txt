# FindHDF5 probes the C compiler wrapper, so C must be enabled for it.
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(ZLIB REQUIRED)     # chunks are deflated on worker threads (hdf5_record.cpp)
find_package(Threads REQUIRED)

# The record layout description is compiled in, so `roughvib validate` needs no data files.
set(RECORD_LAYOUT ${PROJECT_SOURCE_DIR}/data_schema/record.layout.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${RECORD_LAYOUT})
file(READ ${RECORD_LAYOUT} RECORD_LAYOUT_JSON)
configure_file(record_layout.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/io/record_layout.h @ONLY)

add_library(roughvib_io
  atomic_file.cpp
  record.cpp
  format.cpp
  options.cpp
  source.cpp
  metadata.cpp
  units.cpp
  hdf5_record.cpp
  profile.cpp
  import.cpp
  internal/text.cpp
  internal/timebase.cpp
  internal/time_names.cpp
  internal/hdf5_precheck.cpp
  internal/hdf5_util.cpp
  internal/hdf5_write.cpp
  formats/registry.cpp
  formats/csv.cpp
  formats/lvm.cpp
  formats/uff58.cpp
)
target_include_directories(roughvib_io PUBLIC ${PROJECT_SOURCE_DIR}/src
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${HDF5_INCLUDE_DIRS})
target_compile_definitions(roughvib_io PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(roughvib_io PUBLIC roughvib_common nlohmann_json::nlohmann_json PRIVATE ${HDF5_C_LIBRARIES} ZLIB::ZLIB Threads::Threads)

# Binary formats (TDMS, MDF, MAT, WAV): libmatio and libsndfile through pkg-config, zlib for
# MDF ##DZ blocks.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
target_sources(roughvib_io PRIVATE
  formats/binary_common.cpp
  formats/tdms.cpp
  formats/wav.cpp
  formats/wav_check.cpp
  formats/mat.cpp
  formats/mat_check.cpp
  formats/mdf.cpp
  writers/lab_files.cpp
)
target_link_libraries(roughvib_io PRIVATE PkgConfig::MATIO PkgConfig::SNDFILE ZLIB::ZLIB)

# Result files (runs, spectra, sweeps) and hyperslab streaming of records: data_schema/run.md.
target_sources(roughvib_io PRIVATE hdf5_tree.cpp)

roughvib_unity(roughvib_io 14)  # top-level CMakeLists.txt says why

# The child of internal::ProbeHdf5Structure (hdf5_util.h): libhdf5 reads a file's whole structure
# in a process of its own, so that the library's crash or loop on damaged metadata cannot take
# roughvib with it. Links only libhdf5; built with roughvib_io, into bin/ beside roughvib.
# libhdf5.a (libhdf5-dev ships it) where found: the probe starts in 3 ms instead of 12 ms, as
# the shared library's 38 dependencies (libcurl, libcrypto, gnutls, krb5, ...) are not loaded
# (measured on a 2-core machine, best of 30; it runs once per HDF5 file read).
add_executable(roughvib-hdf5-probe probe/hdf5_probe.cpp)
target_include_directories(roughvib-hdf5-probe PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(roughvib-hdf5-probe PRIVATE ${HDF5_DEFINITIONS})
get_filename_component(ROUGHVIB_HDF5_LIBDIR "${HDF5_C_LIBRARY_hdf5}" DIRECTORY)
find_library(ROUGHVIB_HDF5_STATIC NAMES libhdf5.a libhdf5_serial.a HINTS ${ROUGHVIB_HDF5_LIBDIR} NO_DEFAULT_PATH)
if(ROUGHVIB_HDF5_STATIC)
  find_library(ROUGHVIB_SZ NAMES sz)
  target_link_libraries(roughvib-hdf5-probe PRIVATE ${ROUGHVIB_HDF5_STATIC} $<$<BOOL:${ROUGHVIB_SZ}>:${ROUGHVIB_SZ}>
                        ZLIB::ZLIB ${CMAKE_DL_LIBS} m)
else()
  target_link_libraries(roughvib-hdf5-probe PRIVATE ${HDF5_C_LIBRARIES})
endif()
add_dependencies(roughvib_io roughvib-hdf5-probe)
