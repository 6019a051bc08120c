roughvib_gtest(io_tests format_test.cpp csv_test.cpp lvm_test.cpp uff58_test.cpp hdf5_record_test.cpp fuzz_regression_test.cpp)
target_link_libraries(io_tests PRIVATE roughvib_io)
