# Spectral analysis: windows, amplitude spectra, Welch PSD, spectrograms, peaks, spindle orders.
# FFTW3 ships no CMake config on Debian 12, so it is found through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_library(FFTW3_THREADS_LIBRARY NAMES fftw3_threads HINTS ${FFTW3_LIBRARY_DIRS} REQUIRED)
find_package(Threads REQUIRED)

add_library(roughvib_signal
  window.cpp
  fft_plan.cpp
  checks.cpp
  spectrum.cpp
  welch.cpp
  spectrogram.cpp
  average.cpp
  peaks.cpp
  dtft.cpp
  spectral_peaks.cpp
  line_scatter.cpp
  orders.cpp
  leakage.cpp
  tacho.cpp
)
target_include_directories(roughvib_signal PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(roughvib_signal
  PUBLIC roughvib_common
  PRIVATE ${FFTW3_THREADS_LIBRARY} PkgConfig::FFTW3 Threads::Threads Eigen3::Eigen)  # Eigen: igamma (chi-square bounds)

# Welch streamed from HDF5 records by hyperslabs (bounded memory).
target_sources(roughvib_signal PRIVATE welch_hdf5.cpp)
target_link_libraries(roughvib_signal PUBLIC roughvib_io)

# The one per-record peak analysis (`peaks`, `analyze`, `simulate`): speed, peaks, labels, main peak.
target_sources(roughvib_signal PRIVATE record_peaks.cpp)
roughvib_unity(roughvib_signal 8)  # top-level CMakeLists.txt says why
