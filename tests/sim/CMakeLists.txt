roughvib_gtest(sim_tests engine_test.cpp extreme_test.cpp)
target_link_libraries(sim_tests PRIVATE roughvib_sim)
