roughvib_gtest(io_tests format_test.cpp csv_test.cpp lvm_test.cpp uff58_test.cpp units_test.cpp hdf5_record_test.cpp
  fuzz_regression_test.cpp)
target_link_libraries(io_tests PRIVATE roughvib_io)

# Binary importers (TDMS, MDF, MAT, WAV): tests call each FormatReader's read/sniff directly.
roughvib_gtest(io_binary_tests tdms_test.cpp wav_test.cpp mat_test.cpp mdf_test.cpp)
target_link_libraries(io_binary_tests PRIVATE roughvib_io PkgConfig::MATIO)
target_include_directories(io_binary_tests PRIVATE ${PROJECT_SOURCE_DIR})

# The libFuzzer entry points (tests/io/fuzz/, built with clang by scripts/fuzz-binary.sh) are
# also compiled into the unit tests under other names, which replay every committed crash
# input in tests/io/fuzz_regressions/<format>/.
target_sources(io_binary_tests PRIVATE fuzz/tdms_fuzz.cpp fuzz/mdf_fuzz.cpp)
set_source_files_properties(fuzz/tdms_fuzz.cpp PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=TdmsFuzzOneInput)
set_source_files_properties(fuzz/mdf_fuzz.cpp PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=MdfFuzzOneInput)
target_compile_definitions(io_binary_tests PRIVATE
  ROUGHVIB_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz_regressions")
