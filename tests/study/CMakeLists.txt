# Studies: simulated spectra over phases (Fig. 6), rough-surface ensembles with Eq. (39) wear.
roughvib_gtest(study_tests sim_spectra_test.cpp rough_ensemble_test.cpp)
target_link_libraries(study_tests PRIVATE roughvib_study)
