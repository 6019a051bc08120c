roughvib_gtest(signal_tests
  window_test.cpp
  spectrum_test.cpp
  welch_test.cpp
  spectrogram_test.cpp
  average_test.cpp
  peaks_test.cpp
  spectral_peaks_test.cpp
  orders_test.cpp
  record_peaks_test.cpp
)
target_link_libraries(signal_tests PRIVATE roughvib_signal)

# Welch streamed from HDF5 by hyperslabs (bounded memory) against the in-memory Welch.
roughvib_gtest(signal_hdf5_tests welch_hdf5_test.cpp)
target_link_libraries(signal_hdf5_tests PRIVATE roughvib_signal roughvib_io)
