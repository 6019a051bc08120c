roughvib_gtest(model_tests closed_form_test.cpp parameters_test.cpp)
target_link_libraries(model_tests PRIVATE roughvib_model Eigen3::Eigen)
