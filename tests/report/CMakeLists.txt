roughvib_gtest(report_tests sim_spectra_test.cpp)
target_link_libraries(report_tests PRIVATE roughvib_report)

# Section 4.4's ensembles and Eq. (39)'s wear.
roughvib_gtest(report_rough_tests rough_ensemble_test.cpp)
target_link_libraries(report_rough_tests PRIVATE roughvib_report)
