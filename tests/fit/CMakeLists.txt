roughvib_gtest(fit_tests frequency_model_test.cpp series_test.cpp spec_test.cpp fit_test.cpp
               coverage_test.cpp)
target_link_libraries(fit_tests PRIVATE roughvib_fit roughvib_model)
target_compile_definitions(fit_tests PRIVATE
  ROUGHVIB_FIT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
