roughvib_gtest(fit_tests frequency_model_test.cpp series_test.cpp spec_test.cpp fit_test.cpp
               coverage_test.cpp)
target_link_libraries(fit_tests PRIVATE roughvib_fit roughvib_model)
target_compile_definitions(fit_tests PRIVATE
  ROUGHVIB_FIT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

# Issue 16: AIC/BIC under both conventions and standard errors under both sigma conventions,
# against lmfit on the same fit (skips without python3-lmfit).
add_test(NAME fit.lmfit_conventions
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/lmfit_conventions_test.py $<TARGET_FILE:roughvib>
                 ${PROJECT_SOURCE_DIR}/examples/series/synthetic-50-points.json)
set_tests_properties(fit.lmfit_conventions PROPERTIES SKIP_RETURN_CODE 77)
