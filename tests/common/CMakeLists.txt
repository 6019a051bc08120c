roughvib_gtest(common_tests config_test.cpp format_test.cpp output_test.cpp parallel_test.cpp root_finding_test.cpp statistics_test.cpp
               text_test.cpp)
target_link_libraries(common_tests PRIVATE roughvib_common)
