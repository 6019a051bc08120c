# Binary importers (TDMS, MDF, MAT, WAV): tests call each FormatReader's read/sniff directly.
roughvib_gtest(io_binary_tests tdms_test.cpp wav_test.cpp mat_test.cpp mdf_test.cpp)
target_link_libraries(io_binary_tests PRIVATE roughvib_io PkgConfig::MATIO)
target_include_directories(io_binary_tests PRIVATE ${PROJECT_SOURCE_DIR})
