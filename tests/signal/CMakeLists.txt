roughvib_gtest(signal_tests
  window_test.cpp
  dtft_test.cpp
  spectrum_test.cpp
  welch_test.cpp
  spectrogram_test.cpp
  average_test.cpp
  peaks_test.cpp
  spectral_peaks_test.cpp
  orders_test.cpp
  record_peaks_test.cpp
  tacho_test.cpp
)
target_link_libraries(signal_tests PRIVATE roughvib_signal)

# Welch streamed from HDF5 by hyperslabs (bounded memory) against the in-memory Welch.
roughvib_gtest(signal_hdf5_tests welch_hdf5_test.cpp)
target_link_libraries(signal_hdf5_tests PRIVATE roughvib_signal roughvib_io)

# Peak uncertainty calibrated on the real recordings (split halves; needs numpy/scipy).
if(EXISTS /usr/bin/python3)
  add_test(NAME signal.real_split_half
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/real_split_half_test.py $<TARGET_FILE:roughvib>
                   ${ROUGHVIB_SHARED_DIR})
  set_tests_properties(signal.real_split_half PROPERTIES SKIP_RETURN_CODE 77)
endif()
add_test(NAME signal.snr_threshold
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/snr_threshold_test.py $<TARGET_FILE:roughvib>
                 ${PROJECT_SOURCE_DIR} ${ROUGHVIB_SHARED_DIR})

# A lab's tachometer (rpm column, pulse train stored first) found and used by peaks and analyze.
if(EXISTS /usr/bin/python3)
  foreach(check csv-rpm mat-pulses)
    add_test(NAME cli.signal.tach_${check}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tach_cli_test.py $<TARGET_FILE:roughvib> ${check})
  endforeach()
endif()
